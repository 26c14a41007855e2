# physics: the scene description (data) and the backends that compile and step it.

# The Bullet backend, built twice: against Bullet's float64 build here, and its float build as the
# bullet-f32 plugin below. The world's parts compile as one translation unit, as when they were one
# file: GCC inlines per unit, and under -march=native what it inlines decides which products and
# sums it fuses, so separate units would round differently.
set(BULLET_WORLD_PARTS
  bullet/bullet_world.cpp
  bullet/bullet_shapes.cpp
  bullet/bullet_filter.cpp
  bullet/bullet_build.cpp
  bullet/bullet_step.cpp
  bullet/bullet_state.cpp)
set_source_files_properties(${BULLET_WORLD_PARTS} PROPERTIES UNITY_GROUP bullet_world)
set(BULLET_WORLD_SOURCES
  ${BULLET_WORLD_PARTS}
  bullet/drive_constraints.cpp
  bullet/contact_solver.cpp
  bullet/contact_solver_sweeps.cpp
  bullet/contact_solver_soft.cpp
  bullet/tree_dynamics.cpp)
add_library(goalbench_physics
  src/scene.cpp
  src/world.cpp
  ${BULLET_WORLD_SOURCES}
  bullet/bullet_collision.cpp
  mujoco/mjcf.cpp
  mujoco/mujoco_world.cpp)
target_include_directories(goalbench_physics PUBLIC include PRIVATE bullet mujoco)
set_target_properties(goalbench_physics PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
# The contact solver keeps Bullet's arithmetic, product then sum, no fused multiply-adds (Debian
# builds Bullet for plain x86-64): its sweeps give the very sums of Bullet's own.
set_source_files_properties(bullet/contact_solver_sweeps.cpp bullet/contact_solver.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(goalbench_physics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(goalbench_physics PUBLIC Eigen3::Eigen PRIVATE PkgConfig::BULLET ${MUJOCO_LIBRARY} ${CMAKE_DL_LIBS})

# "bullet-f32": the same Bullet backend built against Debian's float build of Bullet, as a plugin
# that goalbench_physics loads into its own symbol scope (the float and float64 Bullets share names).
# AddressSanitizer refuses to load a plugin into its own symbol scope (RTLD_DEEPBIND), so a sanitized
# build has no bullet-f32; its code is the float64 backend's, which the sanitized tests do run.
pkg_check_modules(BULLET_F32 IMPORTED_TARGET bullet)
if(BULLET_F32_FOUND AND NOT GOALBENCH_SANITIZE)
  add_library(goalbench_bullet_f32 MODULE src/scene.cpp ${BULLET_WORLD_SOURCES})
  target_include_directories(goalbench_bullet_f32 PRIVATE include bullet)
  target_compile_definitions(goalbench_bullet_f32 PRIVATE GOALBENCH_BULLET_F32)
  target_link_libraries(goalbench_bullet_f32 PRIVATE Eigen3::Eigen PkgConfig::BULLET_F32)
  set_target_properties(goalbench_bullet_f32 PROPERTIES CXX_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON
    UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  target_sources(goalbench_physics PRIVATE src/plugin_world.cpp)
  add_dependencies(goalbench_physics goalbench_bullet_f32)
  target_compile_definitions(goalbench_physics PRIVATE GOALBENCH_HAS_BULLET_F32
    GOALBENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:goalbench_bullet_f32>")
endif()

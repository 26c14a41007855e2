# physics: the scene description (data) and the backends that compile and step it.
add_library(goalbench_physics
  src/scene.cpp
  src/world.cpp
  bullet/bullet_world.cpp
  bullet/drive_constraints.cpp
  mujoco/mjcf.cpp
  mujoco/mujoco_world.cpp)
target_include_directories(goalbench_physics PUBLIC include PRIVATE bullet mujoco)
target_include_directories(goalbench_physics SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(goalbench_physics PUBLIC Eigen3::Eigen PRIVATE PkgConfig::BULLET ${MUJOCO_LIBRARY})

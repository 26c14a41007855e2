# URDF robots and meshes -> physics scene descriptions.
# tinyxml is the XML parser urdfdom itself uses; we read it directly for the extension elements
# urdfdom drops (<goalbench armature>, pybullet's <contact>) and for the joints' document order.
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

add_library(goalbench_robots
  src/urdf.cpp
  src/mesh.cpp
  src/kinematics.cpp
  src/asset_dir.cpp)
target_include_directories(goalbench_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(goalbench_robots
  PUBLIC goalbench_physics
  PRIVATE urdfdom::urdfdom_model assimp::assimp PkgConfig::TINYXML)
target_compile_definitions(goalbench_robots PRIVATE GOALBENCH_ASSET_DIR="${GOALBENCH_ASSET_DIR}")

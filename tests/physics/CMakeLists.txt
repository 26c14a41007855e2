goalbench_test(physics_tests SOURCES physics_tests.cpp mujoco_tests.cpp collision_world_tests.cpp tree_dynamics_tests.cpp
  contact_solver_tests.cpp
  LIBS goalbench_physics ${MUJOCO_LIBRARY} PkgConfig::BULLET)
# mujoco_tests.cpp reads the generated MJCF (physics/mujoco/mjcf.hpp) and loads it with MuJoCo itself;
# tree_dynamics_tests.cpp and contact_solver_tests.cpp check the Bullet backend's tree dynamics
# and contact solver against Bullet itself.
target_include_directories(physics_tests PRIVATE ${PROJECT_SOURCE_DIR}/physics/mujoco ${PROJECT_SOURCE_DIR}/physics/bullet)
target_include_directories(physics_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})

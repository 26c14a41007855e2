goalbench_test(physics_tests SOURCES physics_tests.cpp mujoco_tests.cpp collision_world_tests.cpp LIBS goalbench_physics ${MUJOCO_LIBRARY})
# mujoco_tests.cpp reads the generated MJCF (physics/mujoco/mjcf.hpp) and loads it with MuJoCo itself.
target_include_directories(physics_tests PRIVATE ${PROJECT_SOURCE_DIR}/physics/mujoco)
target_include_directories(physics_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})

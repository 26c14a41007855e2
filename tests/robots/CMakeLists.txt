goalbench_test(robots_tests
  SOURCES urdf_test.cpp fetch_test.cpp panda_test.cpp
  LIBS goalbench_robots GTest::gmock ${MUJOCO_LIBRARY})
# MuJoCo loads the reference Fetch MJCF so the Fetch URDF's kinematics are checked against it.
target_include_directories(robots_tests PRIVATE ${MUJOCO_INCLUDE_DIR})

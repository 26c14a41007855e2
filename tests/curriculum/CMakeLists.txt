goalbench_test(curriculum_tests
  SOURCES curriculum_tests.cpp
  LIBS goalbench_curriculum goalbench_learner goalbench_tasks)

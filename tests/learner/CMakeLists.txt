goalbench_test(learner_tests
  SOURCES learner_tests.cpp options_tests.cpp trainer_tests.cpp
  LIBS goalbench_learner goalbench_tasks)

goalbench_test(tasks_tests
  SOURCES env_contract_tests.cpp fetch_tests.cpp
  LIBS goalbench_tasks goalbench_reference)

goalbench_test(reference_tests
  SOURCES fetch_reference_test.cpp hand_reference_test.cpp
  LIBS goalbench_reference)

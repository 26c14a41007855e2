goalbench_test(io_tests
  SOURCES atomic_file_tests.cpp
  LIBS goalbench_io)

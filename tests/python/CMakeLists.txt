# The Python package's tests (pytest, Debian's python3-pytest), one CTest test per file, against the
# package the build assembled in <build>/python.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE goalbench_python_test_deps
                OUTPUT_QUIET ERROR_QUIET)
if(NOT goalbench_python_test_deps EQUAL 0)
  message(STATUS "Python tests not added: ${Python_EXECUTABLE} lacks numpy or pytest (python3-numpy, python3-pytest)")
  return()
endif()
set(goalbench_python_test_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
if(GOALBENCH_SANITIZE)
  # The interpreter is not sanitized, so the sanitizers' runtimes must be loaded before anything
  # else ("ASan runtime does not come first"); CPython keeps its objects alive to the end of the
  # process by design, so leak detection is off for these tests (the C++ tests keep it on).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE goalbench_libasan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE goalbench_libubsan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND goalbench_python_test_env "LD_PRELOAD=${goalbench_libasan} ${goalbench_libubsan}"
       "ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:print_stacktrace=1")
endif()
set(files test_contract test_check_env test_her test_errors test_vector test_train test_docs test_reference test_gymnasium
          test_replay_energy)
foreach(file ${files})
  add_test(NAME python.${file}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py)
  set_tests_properties(python.${file} PROPERTIES
    ENVIRONMENT "${goalbench_python_test_env}"
    TIMEOUT 1800)
endforeach()
# Without gymnasium the whole file is skipped and pytest, having collected nothing, exits with 5:
# CTest then lists the test as skipped.
set_tests_properties(python.test_gymnasium PROPERTIES SKIP_RETURN_CODE 5)

goalbench_test(apps_tests SOURCES cli_tests.cpp compare_tests.cpp LIBS goalbench_cli nlohmann_json::nlohmann_json)

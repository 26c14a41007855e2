goalbench_test(apps_tests SOURCES cli_tests.cpp compare_tests.cpp train_tests.cpp LIBS goalbench_cli nlohmann_json::nlohmann_json)
goalbench_test(apps_render_tests SOURCES render_cli_tests.cpp LIBS goalbench_cli nlohmann_json::nlohmann_json)

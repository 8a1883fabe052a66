pipegrasp_add_test(cli_tests SOURCES validate_test.cpp run_test.cpp export_test.cpp bench_paper_test.cpp LIBS pipegrasp_core nlohmann_json::nlohmann_json)
add_dependencies(cli_tests pipegrasp)

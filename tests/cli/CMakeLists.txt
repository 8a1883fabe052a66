pipegrasp_add_test(cli_tests SOURCES validate_test.cpp run_test.cpp export_test.cpp bench_paper_test.cpp LIBS pipegrasp_core pipegrasp_export nlohmann_json::nlohmann_json)
add_dependencies(cli_tests pipegrasp)
# The version the programs' headers name.
target_compile_definitions(cli_tests PRIVATE PIPEGRASP_TEST_VERSION="${PROJECT_VERSION}")

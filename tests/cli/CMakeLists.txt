pipegrasp_add_test(cli_tests SOURCES validate_test.cpp LIBS pipegrasp_core)
add_dependencies(cli_tests pipegrasp)

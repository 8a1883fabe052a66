pipegrasp_add_test(parse_tests SOURCES ahp_test.cpp order_test.cpp LIBS pipegrasp_parse)

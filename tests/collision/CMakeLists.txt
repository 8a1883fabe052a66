pipegrasp_add_test(collision_tests SOURCES collision_test.cpp cell_test.cpp closed_form_test.cpp LIBS pipegrasp_collision fcl)

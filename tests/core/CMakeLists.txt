pipegrasp_add_test(core_tests SOURCES document_test.cpp pose_test.cpp safe_path_test.cpp
                   LIBS pipegrasp_core)

pipegrasp_add_test(evaluate_tests SOURCES layered_path_test.cpp evaluator_test.cpp approach_test.cpp
                   evaluation_record_test.cpp objectives_test.cpp blocking_test.cpp LIBS pipegrasp_evaluate yaml-cpp)
pipegrasp_add_test(wrapped_path_tests SOURCES wrapped_path_test.cpp wrapped_evaluation_test.cpp LIBS pipegrasp_evaluate)

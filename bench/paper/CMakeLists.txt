# `pipegrasp bench paper`: the paper's benchmark protocol, in the executable pipegrasp-bench
# beside pipegrasp (pipeline/main.cpp runs it), the one that links pagmo2.
add_executable(pipegrasp-bench ${PROJECT_SOURCE_DIR}/pipeline/main.cpp cmd_bench.cpp paper_bench.cpp protocol.cpp
               report.cpp svg.cpp)
target_compile_definitions(pipegrasp-bench PRIVATE PIPEGRASP_BENCH_BINARY)
target_include_directories(pipegrasp-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipegrasp-bench PRIVATE pipegrasp_pipeline pipegrasp_peers)
set_target_properties(pipegrasp-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

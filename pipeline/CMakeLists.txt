file(GLOB PIPEGRASP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
list(REMOVE_ITEM PIPEGRASP_COMMAND_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_bench.cpp)
# The commands' shared code, compiled once for both executables.
add_library(pipegrasp_pipeline OBJECT order_context.cpp result_json.cpp cache_keys.cpp order_run.cpp order_outputs.cpp)
target_include_directories(pipegrasp_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipegrasp_pipeline PUBLIC pipegrasp_parse CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp
                      pipegrasp_cache pipegrasp_warnings)
foreach(stage kinematics collision fea evaluate optimise export)
  if(TARGET pipegrasp_${stage})
    target_link_libraries(pipegrasp_pipeline PUBLIC pipegrasp_${stage})
  endif()
endforeach()

add_executable(pipegrasp main.cpp ${PIPEGRASP_COMMAND_SOURCES})
target_link_libraries(pipegrasp PRIVATE pipegrasp_pipeline)
# `pipegrasp bench` runs this one (see main.cpp): it alone links pagmo2.
add_executable(pipegrasp-bench main.cpp cmd_bench.cpp bench_paper.cpp bench_paper_report.cpp bench_paper_svg.cpp)
target_compile_definitions(pipegrasp-bench PRIVATE PIPEGRASP_BENCH_BINARY)
target_link_libraries(pipegrasp-bench PRIVATE pipegrasp_pipeline pipegrasp_peers)
# Both sit at the top of the build tree: build/pipegrasp, build/pipegrasp-bench.
set_target_properties(pipegrasp pipegrasp-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

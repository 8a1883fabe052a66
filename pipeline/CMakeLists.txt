file(GLOB PIPEGRASP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(pipegrasp main.cpp order_context.cpp result_json.cpp cache_keys.cpp order_run.cpp order_outputs.cpp
               bench_paper.cpp bench_paper_report.cpp bench_paper_svg.cpp ${PIPEGRASP_COMMAND_SOURCES})
target_include_directories(pipegrasp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipegrasp PRIVATE pipegrasp_parse CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp
                      pipegrasp_cache pipegrasp_warnings)
foreach(stage kinematics collision fea evaluate optimise export)
  if(TARGET pipegrasp_${stage})
    target_link_libraries(pipegrasp PRIVATE pipegrasp_${stage})
  endif()
endforeach()
# The binary sits at the top of the build tree: build/pipegrasp.
set_target_properties(pipegrasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

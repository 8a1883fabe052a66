file(GLOB PIPEGRASP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The commands' shared code, compiled once for both executables.
add_library(pipegrasp_pipeline OBJECT order_context.cpp result_json.cpp cache_keys.cpp order_run.cpp order_outputs.cpp
  progress.cpp)
target_include_directories(pipegrasp_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The version every program and report states (project(... VERSION) in the top CMakeLists.txt).
target_compile_definitions(pipegrasp_pipeline PUBLIC PIPEGRASP_VERSION="${PROJECT_VERSION}")
# Debian's libjs-three: report.html inlines three.js and its OrbitControls for the 3D view.
set(PIPEGRASP_THREE_JS_DIR "/usr/share/javascript/three" CACHE PATH "where libjs-three installs three.js")
target_compile_definitions(pipegrasp_pipeline PRIVATE PIPEGRASP_THREE_JS_DIR="${PIPEGRASP_THREE_JS_DIR}")
target_link_libraries(pipegrasp_pipeline PUBLIC pipegrasp_parse CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp
                      pipegrasp_cache pipegrasp_warnings)
foreach(stage kinematics collision fea evaluate optimise export)
  if(TARGET pipegrasp_${stage})
    target_link_libraries(pipegrasp_pipeline PUBLIC pipegrasp_${stage})
  endif()
endforeach()

add_executable(pipegrasp main.cpp ${PIPEGRASP_COMMAND_SOURCES})
target_link_libraries(pipegrasp PRIVATE pipegrasp_pipeline)
# At the top of the build tree: build/pipegrasp (and build/pipegrasp-bench, bench/paper/).
set_target_properties(pipegrasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

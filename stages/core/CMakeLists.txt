add_library(pipegrasp_core STATIC input_error.cpp document.cpp safe_path.cpp pose.cpp)
target_include_directories(pipegrasp_core PUBLIC ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(pipegrasp_core
  PUBLIC yaml-cpp Eigen3::Eigen
  PRIVATE pipegrasp_schemas nlohmann_json::nlohmann_json pipegrasp_warnings)

add_library(pipegrasp_evaluate STATIC approach.cpp blocking.cpp evaluator.cpp evaluation_record.cpp layered_path.cpp objectives.cpp parallel.cpp
  problem_settings.cpp wrapped_path.cpp)
target_link_libraries(pipegrasp_evaluate
  PUBLIC pipegrasp_parse pipegrasp_collision pipegrasp_fea pipegrasp_kinematics pipegrasp_frame
  PRIVATE pipegrasp_warnings)
find_package(Threads REQUIRED)
target_link_libraries(pipegrasp_evaluate PUBLIC Threads::Threads)

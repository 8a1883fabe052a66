find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
add_library(pipegrasp_collision STATIC cell.cpp closed_form.cpp collision_model.cpp)
target_link_libraries(pipegrasp_collision
  PUBLIC pipegrasp_kinematics pipegrasp_frame pipegrasp_core
  PRIVATE fcl assimp::assimp pipegrasp_warnings)

# Export stage: the whole job as a Motion (moves, gripper events, time stamps) and the robot
# programs written from it (URScript, KRL, RAPID, ROS JointTrajectory YAML, CSV).
add_library(pipegrasp_export STATIC motion.cpp program.cpp report.cpp writers.cpp urscript.cpp
  krl.cpp rapid.cpp ros.cpp)
target_include_directories(pipegrasp_export PUBLIC ${PROJECT_SOURCE_DIR}/stages)
target_link_libraries(pipegrasp_export PUBLIC pipegrasp_kinematics PRIVATE pipegrasp_warnings)

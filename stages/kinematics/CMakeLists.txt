# Kinematics stage: robot models from URDF (urdfdom), analytic multi-solution IK (OPW and the
# UR closed form), FK, geometric Jacobians and a damped-least-squares single IK.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)

add_library(pipegrasp_kinematics STATIC analytic.cpp robot.cpp ik.cpp)
target_include_directories(pipegrasp_kinematics PUBLIC ${PROJECT_SOURCE_DIR}/stages)
# urdfdom is private: no urdfdom type appears in the public headers.
target_link_libraries(pipegrasp_kinematics
  PUBLIC pipegrasp_core Eigen3::Eigen
  PRIVATE PkgConfig::URDFDOM PkgConfig::CONSOLE_BRIDGE pipegrasp_warnings)

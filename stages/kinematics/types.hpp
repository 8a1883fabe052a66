#pragma once
// Value types shared by the kinematics stage. All quantities are SI: metres, radians, seconds.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace pipegrasp::kinematics {

/// Every robot pipegrasp handles is a serial 6-axis arm.
inline constexpr int kDof = 6;

/// A robot configuration: the six joint values of the URDF chain, base to tip, in radians.
/// These are the URDF's (= ROS-Industrial's) joint values; the analytic models and the robot
/// controllers each have their own convention, converted by sign and offset where they are used.
using Joints = std::array<double, kDof>;

/// Geometric Jacobian at the TCP in the world frame: rows 0–2 are the linear velocity of the TCP
/// point (m/s per rad/s), rows 3–5 the angular velocity (rad/s per rad/s), column i joint i.
using Jacobian = Eigen::Matrix<double, 6, kDof>;

/// Limits of one joint, from the URDF.
struct JointLimit {
  double lower = 0.0;         ///< rad
  double upper = 0.0;         ///< rad, > lower
  double max_velocity = 0.0;  ///< rad/s, > 0
};

/// One collision primitive rigidly attached to a frame (a URDF link or the flange).
struct CollisionPrimitive {
  enum class Shape { box, cylinder, sphere };
  std::string name;  ///< unique within the robot, e.g. "link_4", "link_4#1", "finger_left"
  Shape shape = Shape::box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< box edge lengths (m), centred on pose
  double radius = 0.0;                                 ///< cylinder or sphere radius (m)
  double length = 0.0;  ///< cylinder length along the pose's z axis, centred on pose (m)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< in the owning frame
};

/// A link of the base→tip chain with its URDF collision geometry.
struct LinkInfo {
  std::string name;
  std::vector<CollisionPrimitive> collision;  ///< poses in this link's frame; may be empty
  int joint = -1;  ///< index (0–5) of the last moving joint at or before this link; −1 for links
                   ///< that do not move with any joint (the base and anything fixed to it)
};

/// A moving joint of the chain.
struct JointInfo {
  std::string name;  ///< URDF joint name
  JointLimit limit;
};

/// How the robot controller numbers its joints, for the exporters only:
/// controller_angle_i = sign_i · q_i + offset_i (radians; exporters convert units).
struct ControllerConvention {
  enum class Vendor { abb, kuka, ur };
  Vendor vendor = Vendor::abb;
  std::array<double, kDof> sign{1, 1, 1, 1, 1, 1};  ///< each +1 or −1
  std::array<double, kDof> offset{};                ///< rad
  int gripper_output = 0;  ///< controller digital output that closes the gripper
};

}  // namespace pipegrasp::kinematics

#pragma once
// Value types shared by the kinematics stage. All quantities are SI: metres, radians, seconds.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace pipegrasp::kinematics {

/// Every analytic family pipegrasp handles is a serial 6-axis arm: joints 0–5 of a robot are
/// its arm. A robot may carry more joints after them (external axes such as a rail), so the
/// number of joints is the robot's (Robot::joint_count()), never this constant.
inline constexpr std::size_t kArmJoints = 6;

/// The arm's six joint values, base to tip (rad): what the closed forms solve for.
using ArmJoints = std::array<double, kArmJoints>;

/// A robot configuration: one value per joint of the robot, the arm's six first (indices 0–5,
/// the URDF chain's revolute joints base to tip, rad), then its external axes. These are the
/// URDF's (= ROS-Industrial's) joint values; the analytic models and the robot controllers each
/// have their own convention, converted by sign and offset where they are used.
///
/// The capacity is fixed so that IK buffers and the search's layers never allocate; size() is
/// the robot's joint count. Values past size() are never read.
class Joints {
 public:
  static constexpr std::size_t kCapacity = 8;

  /// No joints.
  constexpr Joints() noexcept = default;
  /// `count` joints, all 0.
  constexpr explicit Joints(std::size_t count) noexcept : count_(count) { assert(count <= kCapacity); }
  /// The values given, in order.
  constexpr Joints(std::initializer_list<double> values) noexcept : count_(values.size()) {
    assert(values.size() <= kCapacity);
    std::copy(values.begin(), values.end(), value_.begin());
  }
  /// The arm's values, and `count` − 6 external axes at 0.
  static Joints of_arm(const ArmJoints& arm, std::size_t count = kArmJoints) noexcept {
    Joints q(count);
    std::copy(arm.begin(), arm.end(), q.value_.begin());
    return q;
  }

  constexpr std::size_t size() const noexcept { return count_; }
  constexpr bool empty() const noexcept { return count_ == 0; }
  constexpr double& operator[](std::size_t i) noexcept {
    assert(i < count_);
    return value_[i];
  }
  constexpr double operator[](std::size_t i) const noexcept {
    assert(i < count_);
    return value_[i];
  }
  constexpr double* data() noexcept { return value_.data(); }
  constexpr const double* data() const noexcept { return value_.data(); }
  constexpr double* begin() noexcept { return value_.data(); }
  constexpr double* end() noexcept { return value_.data() + count_; }
  constexpr const double* begin() const noexcept { return value_.data(); }
  constexpr const double* end() const noexcept { return value_.data() + count_; }
  /// The arm's six values (size() ≥ 6).
  ArmJoints arm() const noexcept {
    assert(count_ >= kArmJoints);
    ArmJoints a;
    std::copy(value_.begin(), value_.begin() + kArmJoints, a.begin());
    return a;
  }

  friend constexpr bool operator==(const Joints& a, const Joints& b) noexcept {
    return a.count_ == b.count_ && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  std::array<double, kCapacity> value_{};
  std::size_t count_ = 0;
};

/// `arm_pose` with its external axes (joints 6 …, a rail's carriage) taken from `beside`: the arm
/// in that pose where `beside` has the carriage, as a robot on a rail travels folded at home.
/// Expects the same size.
inline Joints with_external_axes_of(const Joints& arm_pose, const Joints& beside) noexcept {
  assert(arm_pose.size() == beside.size());
  Joints q = arm_pose;
  for (std::size_t j = kArmJoints; j < q.size(); ++j) q[j] = beside[j];
  return q;
}

/// Σ_j (a_j − b_j)², joint by joint in index order (a.size() == b.size()).
inline double squared_distance(const Joints& a, const Joints& b) noexcept {
  assert(a.size() == b.size());
  double sum = 0;
  for (std::size_t j = 0; j < a.size(); ++j) sum += (a[j] - b[j]) * (a[j] - b[j]);
  return sum;
}

/// Geometric Jacobian of the arm at the TCP in the world frame: rows 0–2 are the linear
/// velocity of the TCP point (m/s per rad/s), rows 3–5 the angular velocity (rad/s per rad/s),
/// column i arm joint i.
using Jacobian = Eigen::Matrix<double, 6, static_cast<int>(kArmJoints)>;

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
  int joint = -1;  ///< index of the last moving joint at or before this link; −1 for links
                   ///< that do not move with any joint (the base and anything fixed to it)
};

/// A moving joint of the chain.
struct JointInfo {
  std::string name;  ///< URDF joint name
  JointLimit limit;
};

/// How the robot controller numbers the arm's joints, for the exporters only:
/// controller_angle_i = sign_i · q_i + offset_i (radians; exporters convert units).
struct ControllerConvention {
  enum class Vendor { abb, kuka, ur };
  Vendor vendor = Vendor::abb;
  std::array<double, kArmJoints> sign{1, 1, 1, 1, 1, 1};  ///< each +1 or −1
  std::array<double, kArmJoints> offset{};                ///< rad
  int gripper_output = 0;  ///< controller digital output that closes the gripper
  /// The output's name in the controller's I/O configuration (RAPID addresses signals by name).
  std::string gripper_signal;
};

}  // namespace pipegrasp::kinematics

#pragma once
// The robot model: a serial 6-axis chain read from a robot file (schemas/robot.schema.yaml) and
// the URDF it names, with its mounting in the cell, the gripper's TCP and collision shapes, and
// the analytic IK model that reproduces the chain.
//
// A Robot is immutable once loaded and holds no scratch state, so one instance serves any number
// of threads (Pinocchio's Model without a Data: every query writes only into caller storage).
// None of the query functions allocate or throw.
//
// Frames. world: the cell's world frame, z up. mount: the cell's robot mount plate (identity
// unless given at load). base: the URDF base link; world_T_base = world_T_mount · mounting.
// flange: the URDF tip link, z out of the flange. tcp: flange_T_tcp from the robot file, the
// point midway between the closed fingers; z is the approach, y the direction the fingers close.

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kinematics/analytic.hpp"
#include "kinematics/types.hpp"

namespace pipegrasp::kinematics {

struct RobotLoadOptions {
  /// Directory tree the URDF reference may point into; empty: allowed_root_for(robot file).
  std::filesystem::path allowed_root;
  /// Pose of the cell's robot mount in the world (a cell file's robot_mount).
  Eigen::Isometry3d world_T_mount = Eigen::Isometry3d::Identity();
  /// Random configurations (fixed seed) on which the analytic model must reproduce the URDF
  /// chain; at least 200.
  int consistency_samples = 256;
};

/// A linear external axis carrying the robot's mount (a rail's carriage): at position s (m) the
/// mount stands s further along `direction` (world) than at 0.
struct LinearAxis {
  std::string name = "rail";  ///< joint name (ROS)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit, world
  JointLimit limit;  ///< travel (m) and top speed (m/s)
  double max_acceleration_m_s2 = 0;
};

class Robot {
 public:
  /// Loads a robot file and its URDF. Throws InputError (naming the file, field and problem)
  /// when: the file breaks its schema; the URDF is missing, unreadable or malformed; base_link or
  /// tip_link is not a link of it; the tip is not below the base (no serial chain between them);
  /// the chain does not have exactly six revolute joints (fixed joints in between are fine;
  /// continuous, prismatic, planar, floating or mimic joints are not); a joint's limits are
  /// missing, empty or reversed (lower ≥ upper), wider than 6π, or its velocity limit is not
  /// positive; a chain link's collision geometry is a mesh; the analytic model is degenerate; or
  /// the analytic model's TCP differs from the URDF chain's by more than 1e-9 m or 1e-9 rad on
  /// any of the sampled configurations — the message then names the first joint whose axis
  /// disagrees.
  static Robot load(const std::filesystem::path& file, const RobotLoadOptions& options = {});

  /// The same robot on another mount: world_T_base becomes world_T_mount · mounting.
  Robot placed_at(const Eigen::Isometry3d& world_T_mount) const;
  /// The same robot with its mount on a linear axis: a seventh joint (index 6, metres), the
  /// carriage position, which translates the mount, and everything on it, by
  /// axis.direction · q[6]. world_T_mount() and world_T_base() are the poses at position 0. The
  /// home pose, when there is one, gets the carriage at the position within the travel nearest 0.
  /// Expects a robot without external axes and a unit direction.
  Robot on_rail(const LinearAxis& axis) const;
  /// The linear axis the mount travels on (joint 6), when on_rail made this robot.
  const std::optional<LinearAxis>& rail() const noexcept { return rail_; }

  const std::string& name() const noexcept { return name_; }
  const std::filesystem::path& file() const noexcept { return file_; }
  const std::filesystem::path& urdf_file() const noexcept { return urdf_file_; }

  /// The number of joints of a configuration (Joints::size()): the arm's six, then any
  /// external axes.
  std::size_t joint_count() const noexcept { return joints_.size(); }
  /// Every joint in configuration order, with names and limits: the arm's six moving joints
  /// base to tip, from the URDF, then any external axes.
  const std::vector<JointInfo>& joints() const noexcept { return joints_; }
  /// The configuration with every joint at 0 (not necessarily within the limits).
  Joints zero_configuration() const noexcept { return Joints(joints_.size()); }
  /// The links of the base→tip chain in order: links().front() is the base link,
  /// links().back() the tip (flange) link. Includes links joined by fixed joints.
  const std::vector<LinkInfo>& links() const noexcept { return links_; }
  /// The gripper's collision shapes, poses in the flange (tip link) frame.
  const std::vector<CollisionPrimitive>& gripper_collision() const noexcept { return gripper_; }
  /// The outer diameters (m) the fingers can close on, when the robot file gives them.
  struct PipeRange {
    double min_od_m = 0, max_od_m = 0;
    bool holds(double od_m) const noexcept { return od_m >= min_od_m && od_m <= max_od_m; }
  };
  const std::optional<PipeRange>& gripper_pipe_range() const noexcept { return gripper_range_; }
  /// A pair of robot bodies never checked against each other, and why (robot file
  /// self_collision.disabled). A name is a chain link, a gripper part, or "gripper" for all of
  /// the gripper's parts.
  struct DisabledPair {
    std::string first, second, reason;
  };
  /// The robot file's disabled self-collision pairs; nothing when the file does not list them
  /// (the collision model then applies its default rule, see collision_model.hpp).
  const std::optional<std::vector<DisabledPair>>& self_collision_disabled() const noexcept {
    return self_collision_disabled_;
  }
  /// The home pose (robot file's home_deg), within the joint limits, when the file gives one.
  const std::optional<Joints>& home() const noexcept { return home_; }
  /// The gripper's mass and centre of gravity, for the controllers' tool load data.
  struct GripperLoad {
    double mass_kg = 0;
    Eigen::Vector3d cog_flange_m = Eigen::Vector3d::Zero();  ///< in the tip link (flange) frame
  };
  const GripperLoad& gripper_load() const noexcept { return gripper_load_; }

  const Eigen::Isometry3d& world_T_mount() const noexcept { return world_T_mount_; }
  const Eigen::Isometry3d& mounting() const noexcept { return mounting_; }  ///< mount_T_base
  const Eigen::Isometry3d& world_T_base() const noexcept { return world_T_base_; }
  const Eigen::Isometry3d& flange_T_tcp() const noexcept { return flange_T_tcp_; }
  /// world_T_base().inverse() and flange_T_tcp().inverse(), computed once for the IK.
  const Eigen::Isometry3d& base_T_world() const noexcept { return base_T_world_; }
  const Eigen::Isometry3d& tcp_T_flange() const noexcept { return tcp_T_flange_; }
  const AnalyticModel& analytic_model() const noexcept { return model_; }
  const ControllerConvention& controller() const noexcept { return controller_; }

  /// True when every joint value lies within its URDF limits (inclusive, exact). Expects
  /// q.size() == joint_count(), as every query below does.
  bool within_limits(const Joints& q) const noexcept;

  /// world_T_tcp for configuration q (any finite q; limits are not checked).
  Eigen::Isometry3d tcp_pose(const Joints& q) const noexcept;
  /// world_T_flange (the tip link) for configuration q.
  Eigen::Isometry3d flange_pose(const Joints& q) const noexcept;
  /// base_T_flange from the URDF chain alone (no mounting, no TCP): what the analytic model
  /// must reproduce.
  Eigen::Isometry3d chain_pose(const Joints& q) const noexcept;

  /// A bound on the TCP's distance from the first joint's origin (world_T_joint0), over every
  /// configuration: the lengths of the chain's fixed translations from there to the TCP
  /// summed. A pose farther away than this from every carriage position is out of reach.
  double reach_bound_m() const noexcept { return reach_bound_m_; }
  /// The first joint's origin in the world with the carriage at `carriage_m` (0 without a rail).
  Eigen::Vector3d joint0_origin(double carriage_m = 0) const noexcept {
    return rail_ ? Eigen::Vector3d(world_T_joint0_.translation() + rail_->direction * carriage_m)
                 : Eigen::Vector3d(world_T_joint0_.translation());
  }

  /// Geometric Jacobian of the arm's six joints at the TCP point in the world frame (see
  /// Jacobian in types.hpp). A rail's column is (direction, 0): it translates the TCP.
  void jacobian(const Joints& q, Jacobian& out) const noexcept;
  /// tcp_pose and jacobian in one pass (cheaper than both).
  Eigen::Isometry3d tcp_pose_and_jacobian(const Joints& q, Jacobian& out) const noexcept;

  /// World poses of all chain links for q, in the order of links(). Expects
  /// out.size() == links().size(); writes min(out.size(), links().size()) poses.
  void link_poses(const Joints& q, std::span<Eigen::Isometry3d> out) const noexcept;


 private:
  // One joint of the URDF chain (fixed or moving).
  struct Step {
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent link → joint frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, joint frame
    int joint = -1;                                            ///< moving joint index or −1
    int axis_code = 0;              ///< ±1, ±2, ±3 for ±x, ±y, ±z; 0 for any other direction
    bool pure_translation = false;  ///< origin has an identity rotation
  };
  // r ← r · Rot(axis, angle), cheap for coordinate axes: only two columns change.
  static void rotate_columns(Eigen::Matrix3d& r, const Step& step, double angle) noexcept;
  // (r, p) ← (r, p) · step.origin.
  static void compose(Eigen::Matrix3d& r, Eigen::Vector3d& p, const Step& step) noexcept;

  Robot() = default;
  void rebuild_fast_path();
  // world_T_joint0_ moved with the carriage at q's rail position.
  Eigen::Isometry3d world_T_joint0(const Joints& q) const noexcept;
  template <bool kWithJacobian>
  Eigen::Isometry3d evaluate(const Joints& q, const Eigen::Isometry3d& start_T_joint0,
                             const Eigen::Isometry3d& last_T_end,
                             Jacobian* jacobian) const noexcept;

  std::string name_;
  std::filesystem::path file_, urdf_file_;
  std::vector<JointInfo> joints_;
  std::vector<LinkInfo> links_;
  std::vector<Step> steps_;  ///< steps_[k] leads from links_[k] to links_[k + 1]
  std::vector<CollisionPrimitive> gripper_;
  std::optional<PipeRange> gripper_range_;
  std::optional<std::vector<DisabledPair>> self_collision_disabled_;
  GripperLoad gripper_load_;
  std::optional<Joints> home_;
  std::optional<LinearAxis> rail_;
  double reach_bound_m_ = 0;
  Eigen::Isometry3d world_T_mount_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d mounting_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_T_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d flange_T_tcp_ = Eigen::Isometry3d::Identity();
  AnalyticModel model_;
  ControllerConvention controller_;

  // Fast path: the chain folded into one fixed transform before each moving joint.
  std::array<Step, kArmJoints> moving_;  ///< origin: previous joint frame → this one (unused for 0)
  Eigen::Isometry3d base_T_joint0_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_T_joint0_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_T_flange_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_T_tcp_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_world_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tcp_T_flange_ = Eigen::Isometry3d::Identity();
};

}  // namespace pipegrasp::kinematics

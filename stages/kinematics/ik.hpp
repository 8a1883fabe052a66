#pragma once
// Inverse kinematics of a Robot at its TCP, in the world frame.
//
// solve_ik returns every configuration that reaches a pose within the joint limits — the IK
// layer of one waypoint in the paper's §4.3 graph. numeric_ik is the single-solution
// alternative the paper compares against in §6.2.4: it follows one branch from a seed (the
// previous waypoint's configuration).
//
// Both are thread-safe on a shared Robot, write only into caller storage, and do not allocate.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>

#include "kinematics/robot.hpp"

namespace pipegrasp::kinematics {

/// At most this many values 2π apart fit one joint: load refuses ranges wider than 6π.
inline constexpr int kMaxTurnVariants = 4;

/// Which solution of solve_ik a configuration is: the geometrically distinct configuration
/// (analytic branch) it belongs to and, per arm joint, which of that branch's values 2π apart
/// it takes. Turn variants of one branch are the same robot pose: they differ only in how many
/// turns a joint has made.
struct SolutionTurns {
  std::uint16_t branch = 0;                     ///< 0, 1, 2, … in the order of the solutions
  std::array<std::uint8_t, kArmJoints> turn{};  ///< per arm joint, 0 = the lowest value
};

/// All IK solutions of one pose. Fixed capacity so that one buffer per worker thread serves
/// every call. 512 holds the generic worst case of the shipped robots (UR10e: 8 branches × 2⁵
/// turn variants = 256); the flag reports the degenerate cases beyond it.
struct IkSolutions {
  static constexpr int kCapacity = 512;
  std::array<Joints, kCapacity> q;
  std::array<SolutionTurns, kCapacity> turns;  ///< what solution k is, entry k
  int count = 0;
  bool truncated = false;  ///< true when more solutions existed than kCapacity
};

/// solve_ik's solutions before they are listed one by one: per distinct analytic branch, each arm
/// joint's values 2π apart. Expanding every branch as the product of its joints' values, the last
/// joint fastest, gives solve_ik's solutions bit for bit, in its order. For a caller that needs a
/// branch's variants only as that product (the wrapped IK graph's lower bound) it saves writing
/// them out. Left uninitialised: solve_ik_branches writes what it reports.
struct IkBranch {
  std::array<int, kArmJoints> turns;  ///< n_j, the values of joint j
  /// Joint j's value at turn t (rad), t < turns[j], increasing.
  std::array<std::array<double, kMaxTurnVariants>, kArmJoints> value;
  /// Variants solve_ik lists: the whole product, or the prefix that fitted its capacity.
  int count;
};

struct IkBranches {
  static constexpr int kCapacity = AnalyticSolutions::kCapacity;
  std::array<IkBranch, kCapacity> branch;
  int count = 0;
  int solutions = 0;        ///< Σ branch[b].count, at most IkSolutions::kCapacity
  bool truncated = false;   ///< as IkSolutions::truncated
  bool on_rail = false;     ///< the solutions carry the carriage as joint 6
  double carriage_m = 0;
};

/// Angular tolerance (rad, per joint, modulo 2π) under which two branches count as one.
/// Singular poses make branches coincide only to about √ε ≈ 1.5e-8 rad, hence not tighter.
inline constexpr double kDuplicateTolerance = 1e-6;

/// Every configuration q within the joint limits with tcp_pose(q) = world_T_tcp.
/// Expects a rigid world_T_tcp. Guarantees: each joint of each solution lies within its limits;
/// every value 2πk apart that fits a joint's range is a separate solution (joints whose range
/// exceeds 2π get several); branches that agree to kDuplicateTolerance are reported once;
/// unreachable poses give count 0; no NaN. Order: analytic branch order, then the turn variants
/// in increasing joint values (last joint fastest): the variants of a branch are consecutive
/// and, with n_j values for joint j, the variant with turns (t_0 … t_5) is the branch's entry
/// Σ_j t_j · Π_{l>j} n_l (`turns` says which is which). The same input gives the same output.
/// Accuracy: each solution reproduces the pose to about 1e-12 m / 1e-12 rad away from
/// singularities and never worse than the analytic model's agreement with the URDF (1e-9).
/// On a rail (Robot::on_rail) the arm is solved with the carriage at `carriage_m` (within the
/// travel), which every solution carries as joint 6; without one `carriage_m` is ignored.
void solve_ik(const Robot& robot, const Eigen::Isometry3d& world_T_tcp, IkSolutions& out,
              double carriage_m = 0) noexcept;

/// solve_ik's solutions as branches (see IkBranch); the same guarantees.
void solve_ik_branches(const Robot& robot, const Eigen::Isometry3d& world_T_tcp, IkBranches& out,
                       double carriage_m = 0) noexcept;

/// Why solve_ik finds no configuration for a pose, and by how much.
struct ReachShortfall {
  /// analytic_reach_excess of the pose: > 0 when the arm cannot reach it at all.
  double beyond_reach_m = 0;
  /// When it can (beyond_reach_m = 0) but no branch fits the joint limits: the branch nearest
  /// to fitting, as the least over the branches of the largest angle by which one of its
  /// joints lies outside its range (whole turns allowed), and that joint's index. −1 and 0
  /// when some branch fits (the pose has an IK solution).
  int joint = -1;
  double beyond_limit_rad = 0;
};
/// The shortfall of world_T_tcp (a rigid transform), computed in closed form as solve_ik is.
ReachShortfall reach_shortfall(const Robot& robot, const Eigen::Isometry3d& world_T_tcp) noexcept;

struct NumericIkOptions {
  int max_iterations = 200;
  double position_tolerance = 1e-10;     ///< m, at the TCP
  double orientation_tolerance = 1e-10;  ///< rad
};

/// One configuration reaching world_T_tcp, found by Levenberg–Marquardt damped least squares
/// from `seed`, each step projected onto the joint limits. Returns std::nullopt when it does not
/// converge to the tolerances within max_iterations (unreachable pose, a pose reachable only
/// outside the limits, or a seed on the wrong side of a singularity). The solution lies within
/// the limits and is usually on the seed's branch, but that is not guaranteed.
std::optional<Joints> numeric_ik(const Robot& robot, const Eigen::Isometry3d& world_T_tcp,
                                 const Joints& seed, const NumericIkOptions& options = {}) noexcept;

}  // namespace pipegrasp::kinematics

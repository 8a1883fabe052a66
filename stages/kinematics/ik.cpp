#include "kinematics/ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/pose.hpp"

namespace pipegrasp::kinematics {
namespace {

// Solutions this close outside a limit are rounding at the limit and are clamped onto it.
constexpr double kLimitTolerance = 1e-12;

double angular_distance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, kTwoPi - d);  // a, b in (−π, π]
}

bool same_branch(const ArmJoints& a, const ArmJoints& b) {
  // Joint 3 first: it tells the two wrist branches of an arm configuration apart (they are π
  // apart there, and alike on joints 0–2), and almost any two others.
  if (angular_distance(a[3], b[3]) > kDuplicateTolerance) return false;
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    if (angular_distance(a[i], b[i]) > kDuplicateTolerance) return false;
  }
  return true;
}

// Whether a and b agree bit for bit on their first `count` values.
bool same_bits(const ArmJoints& a, const ArmJoints& b, std::size_t count) {
  return std::memcmp(a.data(), b.data(), count * sizeof(double)) == 0;
}

// Whether some branch of `raw` agrees to kDuplicateTolerance with one it left unfinished, on
// the joints computed for that one. A branch is reported unless an earlier one agrees with it
// (even one outside the limits), so only then can leaving branches unfinished change the result.
bool near_skipped(const AnalyticSolutions& raw) {
  for (int s = 0; s < raw.count; ++s) {
    for (int u = 0; u < raw.skipped_count; ++u) {
      const ArmJoints& skipped = raw.skipped[static_cast<std::size_t>(u)];
      bool near = true;
      for (std::size_t i = 0; i < LeadingJointRanges::kJoints && near; ++i) {
        near = std::isnan(skipped[i]) ||
               angular_distance(raw.q[static_cast<std::size_t>(s)][i], skipped[i]) <= kDuplicateTolerance;
      }
      if (near) return true;
    }
  }
  return false;
}

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& actual) {
  Vector6d e;
  e.head<3>() = target.translation() - actual.translation();
  const Eigen::AngleAxisd rotation(target.linear() * actual.linear().transpose());
  e.tail<3>() = rotation.angle() * rotation.axis();
  return e;
}

Joints clamp_to_limits(const Robot& robot, Joints q) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    const JointLimit& lim = robot.joints()[i].limit;
    q[i] = std::clamp(q[i], lim.lower, lim.upper);
  }
  return q;
}

// Each distinct branch of the pose with a value of every joint within the limits, in the
// closed form's order: emit(values, counts) with joint j's values 2π apart values[j][0 …
// counts[j]), increasing; it returns false to stop.
template <typename Emit>
[[gnu::always_inline]] inline void for_each_branch(const Robot& robot, const Eigen::Isometry3d& world_T_tcp,
                                                   double carriage_m, Emit&& emit) noexcept {
  Eigen::Isometry3d mount_relative_tcp = world_T_tcp;  // the TCP as seen with the carriage at 0
  if (robot.rail()) mount_relative_tcp.translation() -= robot.rail()->direction * carriage_m;
  const Eigen::Isometry3d base_T_flange = robot.base_T_world() * mount_relative_tcp * robot.tcp_T_flange();
  // Per joint: the window a value may lie in, and the limits it is clamped onto.
  double window_lower[kArmJoints], window_upper[kArmJoints], lower[kArmJoints], upper[kArmJoints];
  for (std::size_t j = 0; j < kArmJoints; ++j) {
    const JointLimit& lim = robot.joints()[j].limit;
    lower[j] = lim.lower;
    upper[j] = lim.upper;
    window_lower[j] = lim.lower - kLimitTolerance;
    window_upper[j] = lim.upper + kLimitTolerance;
  }

  // Branches whose joint 0, 1 or 2 fits no value within its limits, or whose joint 4 does in
  // neither wrist branch, are left unfinished; the rare pose where one might have hidden
  // another as its duplicate is solved again in full.
  LeadingJointRanges usable;
  std::copy(window_lower, window_lower + LeadingJointRanges::kJoints, usable.lower.begin());
  std::copy(window_upper, window_upper + LeadingJointRanges::kJoints, usable.upper.begin());
  usable.bend_lower = window_lower[4];
  usable.bend_upper = window_upper[4];
  AnalyticSolutions raw;
  analytic_inverse(robot.analytic_model(), base_T_flange, usable, raw);
  if (near_skipped(raw)) analytic_inverse(robot.analytic_model(), base_T_flange, raw);

  double variants[kArmJoints][kMaxTurnVariants];
  int variant_count[kArmJoints];
  const ArmJoints* arm_variants_of = nullptr;  // the branch whose joints 0–2 `variants` holds
  ArmJoints distinct[AnalyticSolutions::kCapacity];
  int distinct_count = 0;
  for (int s = 0; s < raw.count; ++s) {
    const ArmJoints& branch = raw.q[static_cast<std::size_t>(s)];
    bool duplicate = false;
    for (int d = 0; d < distinct_count && !duplicate; ++d)
      duplicate = same_branch(branch, distinct[d]);
    if (duplicate) continue;
    distinct[distinct_count++] = branch;

    // Values of each joint that are this branch's angle plus a whole number of turns and lie
    // within the limits (Descartes #193: dropping them loses reachable configurations). The
    // two wrist branches of an arm configuration come in a row and share joints 0–2.
    const bool same_arm = arm_variants_of && same_bits(*arm_variants_of, branch, LeadingJointRanges::kJoints);
    const std::size_t first_joint = same_arm ? LeadingJointRanges::kJoints : 0;
    // The joints' lowest values first, as independent computations the processor overlaps.
    double lowest[kArmJoints];
    for (std::size_t j = first_joint; j < kArmJoints; ++j) lowest[j] = lowest_turn_from(branch[j], window_lower[j]);
    bool reachable = true;
    arm_variants_of = nullptr;
    for (std::size_t j = first_joint; j < kArmJoints; ++j) {
      if (j == LeadingJointRanges::kJoints) arm_variants_of = &branch;
      double value = lowest[j];
      if (!(value <= window_upper[j])) {
        reachable = false;
        break;
      }
      int n = 0;
      do {
        variants[j][n++] = std::clamp(value, lower[j], upper[j]);
        value += kTwoPi;
      } while (n < kMaxTurnVariants && value <= window_upper[j]);
      variant_count[j] = n;
    }
    if (!reachable) continue;
    if (!emit(variants, variant_count)) return;
  }
}

// Lists the variants of joints J … 5 after `values`, the first J joints' (with their turns),
// into out.q and out.turns from entry `count` on: one loop per joint rather than an odometer,
// since most joints have a single value, with the values in registers until each solution is
// written. False when the list is full.
template <std::size_t J, typename... Values>
[[gnu::always_inline]] inline bool list_variants(const double (&variants)[kArmJoints][kMaxTurnVariants],
                                                 const int (&variant_count)[kArmJoints], const Joints& prototype,
                                                 IkSolutions& out, int& count, SolutionTurns turns,
                                                 Values... values) noexcept {
  if constexpr (J == kArmJoints) {
    if (count == IkSolutions::kCapacity) {
      out.truncated = true;
      return false;
    }
    Joints& q = out.q[static_cast<std::size_t>(count)];
    q = prototype;
    std::size_t j = 0;
    ((q[j++] = values), ...);
    out.turns[static_cast<std::size_t>(count++)] = turns;
    return true;
  } else {
    const int n = variant_count[J];
    for (int t = 0; t < n; ++t) {
      turns.turn[J] = static_cast<std::uint8_t>(t);
      if (!list_variants<J + 1>(variants, variant_count, prototype, out, count, turns, values..., variants[J][t]))
        return false;
    }
    return true;
  }
}

}  // namespace

void solve_ik_branches(const Robot& robot, const Eigen::Isometry3d& world_T_tcp, IkBranches& out,
                       double carriage_m) noexcept {
  out.count = 0;
  out.solutions = 0;
  out.truncated = false;
  out.on_rail = robot.rail().has_value();
  out.carriage_m = carriage_m;
  for_each_branch(robot, world_T_tcp, carriage_m,
                  [&](const double (&variants)[kArmJoints][kMaxTurnVariants], const int (&variant_count)[kArmJoints]) {
                    if (out.solutions == IkSolutions::kCapacity) {
                      out.truncated = true;
                      return false;
                    }
                    IkBranch& branch = out.branch[static_cast<std::size_t>(out.count++)];
                    int product = 1;
                    for (std::size_t j = 0; j < kArmJoints; ++j) {
                      branch.turns[j] = variant_count[j];
                      std::copy_n(variants[j], variant_count[j], branch.value[j].begin());
                      product *= variant_count[j];
                    }
                    branch.count = std::min(product, IkSolutions::kCapacity - out.solutions);
                    out.solutions += branch.count;
                    out.truncated = branch.count < product;
                    return !out.truncated;
                  });
}

void solve_ik(const Robot& robot, const Eigen::Isometry3d& world_T_tcp, IkSolutions& out,
              double carriage_m) noexcept {
  out.count = 0;
  out.truncated = false;
  Joints prototype(robot.joint_count());
  if (robot.rail()) prototype[kArmJoints] = carriage_m;
  std::uint16_t branch_number = 0;
  for_each_branch(robot, world_T_tcp, carriage_m,
                  [&](const double (&variants)[kArmJoints][kMaxTurnVariants], const int (&variant_count)[kArmJoints]) {
                    int count = out.count;
                    const bool listed = list_variants<0>(variants, variant_count, prototype, out, count,
                                                         SolutionTurns{branch_number++, {}});
                    out.count = count;
                    return listed;
                  });
}

ReachShortfall reach_shortfall(const Robot& robot, const Eigen::Isometry3d& world_T_tcp) noexcept {
  ReachShortfall shortfall;
  const Eigen::Isometry3d base_T_flange = robot.base_T_world() * world_T_tcp * robot.tcp_T_flange();
  shortfall.beyond_reach_m = analytic_reach_excess(robot.analytic_model(), base_T_flange);
  if (shortfall.beyond_reach_m > 0) return shortfall;
  AnalyticSolutions raw;
  analytic_inverse(robot.analytic_model(), base_T_flange, raw);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < raw.count; ++s) {
    double worst = 0;
    int worst_joint = 0;
    for (std::size_t j = 0; j < kArmJoints; ++j) {
      const JointLimit& lim = robot.joints()[j].limit;
      const double a = raw.q[static_cast<std::size_t>(s)][j];
      // The first value a + 2πk at or above the lower limit, and the one a turn below it.
      const double above = a + kTwoPi * std::ceil((lim.lower - a) / kTwoPi);
      const double outside = above <= lim.upper ? 0.0 : std::min(above - lim.upper, lim.lower - (above - kTwoPi));
      if (outside > worst) {
        worst = outside;
        worst_joint = static_cast<int>(j);
      }
    }
    if (worst < best) {
      best = worst;
      shortfall.joint = worst_joint;
    }
  }
  if (!(best > kLimitTolerance)) return ReachShortfall{};
  shortfall.beyond_limit_rad = best;
  return shortfall;
}

std::optional<Joints> numeric_ik(const Robot& robot, const Eigen::Isometry3d& world_T_tcp,
                                 const Joints& seed, const NumericIkOptions& options) noexcept {
  if (seed.size() != robot.joint_count()) return std::nullopt;
  for (const double v : seed) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  Joints q = clamp_to_limits(robot, seed);
  Jacobian jac;
  Vector6d error = pose_error(world_T_tcp, robot.tcp_pose_and_jacobian(q, jac));
  double cost = error.squaredNorm();
  // Levenberg–Marquardt: the damping falls while steps succeed (towards Gauss–Newton, which
  // converges quadratically near a regular solution) and rises when a step fails, which keeps
  // steps bounded near singularities and at the joint limits.
  double damping = 1e-4;
  Jacobian trial_jac;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (error.head<3>().norm() <= options.position_tolerance &&
        error.tail<3>().norm() <= options.orientation_tolerance) {
      return q;
    }
    constexpr int kArm = static_cast<int>(kArmJoints);
    const Eigen::Matrix<double, kArm, kArm> normal =
        jac.transpose() * jac + damping * Eigen::Matrix<double, kArm, kArm>::Identity();
    const Eigen::Matrix<double, kArm, 1> step = normal.ldlt().solve(jac.transpose() * error);
    Joints trial = q;
    for (std::size_t i = 0; i < kArmJoints; ++i) trial[i] += step[static_cast<Eigen::Index>(i)];
    trial = clamp_to_limits(robot, trial);
    const Vector6d trial_error =
        pose_error(world_T_tcp, robot.tcp_pose_and_jacobian(trial, trial_jac));
    const double trial_cost = trial_error.squaredNorm();
    if (trial_cost < cost) {
      q = trial;
      jac = trial_jac;
      error = trial_error;
      cost = trial_cost;
      damping = std::max(damping * 0.1, 1e-12);
    } else {
      damping *= 10.0;
      if (damping > 1e8) break;  // no descent direction left: stuck at a limit or a minimum
    }
  }
  if (error.head<3>().norm() <= options.position_tolerance &&
      error.tail<3>().norm() <= options.orientation_tolerance) {
    return q;
  }
  return std::nullopt;
}

}  // namespace pipegrasp::kinematics

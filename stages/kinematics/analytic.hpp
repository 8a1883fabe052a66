#pragma once
// Closed-form kinematics of the two arm families pipegrasp ships: ortho-parallel arms with a
// spherical wrist (OPW: Brandstötter, Angerer, Hofbaur 2014 — ABB, KUKA, Fanuc, …) and the
// Universal Robots arms (DH chain with three parallel axes and no spherical wrist, Hawkins
// 2013). The model is a plain parameter struct; forward and inverse are pure functions that
// neither allocate nor throw, so one model can be shared by any number of threads.
//
// Frames: the model's base frame is the URDF base link, its end frame the URDF tip link (the
// flange, z out of it). Joint values passed in and returned are the robot's (URDF) joint values
// q; the model's own angles are θ_i = sign_i · q_i − offset_i (the opw_kinematics convention).

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include "kinematics/types.hpp"

namespace pipegrasp::kinematics {

/// OPW geometry in metres. At θ = 0 the arm points straight up: axis 1 is the base z axis,
/// axes 2 and 3 are parallel to y, axis 2 sits at (a1, b, c1), axis 3 c2 above it, the wrist
/// centre a2 along x and c3 along z from axis 3, and the flange c4 beyond the wrist centre.
struct OpwParameters {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
};

/// UR standard DH lengths in metres (a1 = d2 = d3 = 0; α = π/2, 0, 0, π/2, −π/2, 0).
struct UrParameters {
  double d1 = 0, a2 = 0, a3 = 0, d4 = 0, d5 = 0, d6 = 0;
};

/// One analytic family: its geometry and the map θ_i = sign_i · q_i − offset_i between the
/// robot's joint values q and the model's angles θ.
template <typename Geometry>
struct ArmModel {
  Geometry geometry;
  std::array<double, kArmJoints> sign{1, 1, 1, 1, 1, 1};  ///< each +1 or −1
  std::array<double, kArmJoints> offset{};                ///< rad
};
using OpwModel = ArmModel<OpwParameters>;
using UrModel = ArmModel<UrParameters>;

/// The closed form of a robot: one alternative per family. A new family is one more
/// alternative; std::visit makes the compiler list every place that must handle it.
using AnalyticModel = std::variant<OpwModel, UrModel>;

/// "opw" or "ur", as robot files name the families.
const char* family_name(const AnalyticModel& model) noexcept;

/// The sign and offset of whichever family `model` holds.
const std::array<double, kArmJoints>& model_signs(const AnalyticModel& model) noexcept;
const std::array<double, kArmJoints>& model_offsets(const AnalyticModel& model) noexcept;

/// Pose of the end frame (flange) in the model's base frame for joint values q. Any q is valid.
Eigen::Isometry3d analytic_forward(const AnalyticModel& model, const ArmJoints& q) noexcept;

/// The branches of one closed-form solve, before joint limits: at most 8 (4 arm × 2 wrist).
/// Entries past the counts are unspecified.
struct AnalyticSolutions {
  static constexpr int kCapacity = 8;
  std::array<ArmJoints, kCapacity> q;
  int count = 0;
  /// Solving within LeadingJointRanges: the arm configurations left unfinished because joint 0,
  /// 1 or 2 lies outside them, or joint 4 in both wrist branches, each with the joint values
  /// computed before it was left and NaN for the others (always the wrist's). One entry stands
  /// for all the branches it would have given (the two wrist branches, or the whole shoulder
  /// branch when joint 0 is outside).
  std::array<ArmJoints, kCapacity> skipped;
  int skipped_count = 0;
};

/// The values of the arm's joints 0–2 and 4 (rad) a caller can use, so that a solve leaves a
/// branch unfinished as soon as one of them is known to be unusable: joint j's value q is usable
/// when some q + 2πk (k integer) lies in [lower[j], upper[j]], that is when
/// lowest_turn_from(q, lower[j]) <= upper[j]; joint 4 (the wrist's bend) likewise by
/// bend_lower and bend_upper, by default any value.
struct LeadingJointRanges {
  static constexpr std::size_t kJoints = 3;
  std::array<double, kJoints> lower, upper;
  double bend_lower = -std::numeric_limits<double>::infinity();
  double bend_upper = std::numeric_limits<double>::infinity();
};

/// atan2(y, x) from glibc's atan, which takes about half the time of its atan2 (10 against 21
/// ns a call; the closed forms spend most of their time on arc tangents): atan(y / x), turned by
/// π when x is negative (or −0), and where |y| > |x| the complement ±π/2 − atan(x / y), so that
/// atan's argument stays within [−1, 1], where it takes one path (over mixed magnitudes 18
/// against 15 ns a value). Within an ulp of std::atan2, with its quadrants and signed zeros; where y / x is
/// NaN (both zero, both infinite, a NaN) it is std::atan2.
inline double arc_tangent(double y, double x) noexcept {
  if (std::fabs(y) > std::fabs(x)) return std::copysign(std::numbers::pi / 2, y) - std::atan(x / y);
  const double ratio = y / x;
  if (std::isnan(ratio)) return std::atan2(y, x);
  const double angle = std::atan(ratio);
  return std::signbit(x) ? angle + std::copysign(std::numbers::pi, y) : angle;
}

/// q + 2πk for the least integer k that puts it at or above `lower` (up to rounding; callers
/// compare its result with their bound, so both must use this one function).
inline double lowest_turn_from(double q, double lower) noexcept {
  constexpr double kTurn = 2.0 * std::numbers::pi;
  // Within a turn of `lower` the answer needs no division, bit for bit: with lower − q in
  // [−1, 0) turns (or −0) the ceiling is −0 and q stays; in [−2, −1) turns it is −1, and
  // q + kTurn · (−1) is q − kTurn; in (0, 1] turns it is 1. The margins keep the quotient's
  // rounding away from the integers.
  const double above = q - lower;
  if (above > 0.0 && above <= kTurn * (1.0 - 1e-12)) return q;
  if (above > kTurn * (1.0 + 1e-12) && above <= kTurn * (2.0 - 1e-12)) return q - kTurn;
  if (above <= -kTurn * 1e-12 && above >= -kTurn * (1.0 - 1e-12)) return q + kTurn;
  return q + kTurn * std::ceil((lower - q) / kTurn);
}

/// Every branch of the closed form for the end-frame pose `base_T_flange` (a rigid transform).
/// Guarantees: each returned q has finite values wrapped to (−π, π] and reproduces the pose up to
/// rounding; branches whose pose is out of reach are dropped (an unreachable pose gives count 0);
/// at a wrist singularity (θ5 = 0, or s5 = 0 for UR) the free wrist angle is set to 0 and the
/// other absorbs the rotation, so no NaN arises. Branches are not deduplicated: at the shoulder
/// and elbow singularities two branches may coincide. Joint limits are not applied.
void analytic_inverse(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange,
                      AnalyticSolutions& out) noexcept;

/// analytic_inverse's branches, in its order and bit for bit the same, less those whose joint
/// 0, 1 or 2 is unusable by `usable`, and the pairs of wrist branches whose joint 4 is unusable
/// in both: these are listed in out.skipped instead, which saves the trigonometry of their
/// remaining joints. OPW only; for UR every branch is computed (no skips).
void analytic_inverse(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange,
                      const LeadingJointRanges& usable, AnalyticSolutions& out) noexcept;

/// How far the end-frame pose `base_T_flange` is out of the arm's reach (m): 0 when the closed
/// form has a branch for it (analytic_inverse's count > 0), else the least distance, over the
/// branches it drops, by which the point the shoulder and elbow must place misses the annulus
/// they reach in the arm's plane. OPW: the wrist centre (c4 behind the flange) against radii
/// |c2 − k| and c2 + k about axis 2, k = √(a2² + c3²), for the arm facing it and reaching over
/// backwards. UR: first axis 5's origin (d6 behind the flange), at least |d4| from axis 1; then
/// the wrist-1 point against radii ||a2| − |a3|| and |a2| + |a3| about axis 2. For OPW with
/// b = 0 this is exactly the wrist centre's distance from the set the arm reaches (the annulus
/// revolved about axis 1), so the flange, its orientation kept, must move that far; for UR a
/// per-branch measure at the branch's axis-1 angle. Infinity only if every branch failed for
/// another reason.
double analytic_reach_excess(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange) noexcept;

/// Wraps an angle into (−π, π]. Meant for angles within a few turns of 0 (loop-based).
double wrap_to_pi(double angle) noexcept;

}  // namespace pipegrasp::kinematics

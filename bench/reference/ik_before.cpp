// A verbatim copy of stages/kinematics/analytic.cpp (OPW) and ik.cpp (solve_ik) as they were
// before the closed form shared its trigonometry between branches; see ik_before.hpp.

#include "reference/ik_before.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "core/pose.hpp"

namespace pipegrasp::reference {
namespace {

using namespace pipegrasp::kinematics;

// Arguments of acos/sqrt that overshoot their domain by less than this (relative) are rounding
// at the reach boundary and are clamped; larger overshoots mean the pose is out of reach.
constexpr double kDomainTolerance = 1e-12;
// Below this the wrist axes 4 and 6 are aligned to machine precision; the split of the rotation
// between them is then arbitrary and θ4 = 0 makes the result deterministic.
constexpr double kWristSingular = 1e-12;

// Clamps x into [−1, 1] when it overshoots by rounding only; returns false when out of domain.
bool clamp_unit(double& x) {
  if (!(std::fabs(x) <= 1.0 + kDomainTolerance)) return false;  // also rejects NaN
  if (x > 1.0) x = 1.0;
  if (x < -1.0) x = -1.0;
  return true;
}

template <typename Model>
void emit(const Model& m, const double (&theta)[kArmJoints], AnalyticSolutions& out) {
  ArmJoints q;
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    q[i] = wrap_to_pi((theta[i] + m.offset[i]) * m.sign[i]);
    if (!std::isfinite(q[i])) return;
  }
  if (out.count < AnalyticSolutions::kCapacity) out.q[out.count++] = q;
}

// Spherical wrist: R_ce = Rz(θ4) Ry(θ5) Rz(θ6) with R_ce = R_0cᵀ R and R_0c = Rz(θ1) Ry(θ2+θ3).
void opw_wrist(const OpwModel& m, double t1, double t2, double t3, const Eigen::Matrix3d& r,
               AnalyticSolutions& out) {
  const double c1 = std::cos(t1), s1 = std::sin(t1);
  const double c23 = std::cos(t2 + t3), s23 = std::sin(t2 + t3);
  Eigen::Matrix3d r0c;
  r0c << c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0.0, c23;
  const Eigen::Matrix3d w = r0c.transpose() * r;
  const double s5 = std::sqrt(w(0, 2) * w(0, 2) + w(1, 2) * w(1, 2));
  const double t5 = std::atan2(s5, w(2, 2));
  const double t4 = s5 > kWristSingular ? std::atan2(w(1, 2), w(0, 2)) : 0.0;
  // θ6 from the residual Rz(θ6) = Ry(−θ5) Rz(−θ4) R_ce rather than from w(2,0), w(2,1): near the
  // singularity θ4 is ill-conditioned, and the residual makes θ6 absorb its error exactly.
  const double c4 = std::cos(t4), s4 = std::sin(t4);
  const double norm5 = std::sqrt(s5 * s5 + w(2, 2) * w(2, 2));
  const double c5 = w(2, 2) / norm5, sn5 = s5 / norm5;
  const double t6 =
      std::atan2(-s4 * w(0, 0) + c4 * w(1, 0), c5 * (c4 * w(0, 0) + s4 * w(1, 0)) - sn5 * w(2, 0));
  const double a[kArmJoints] = {t1, t2, t3, t4, t5, t6};
  emit(m, a, out);
  // The flipped wrist: Rz(θ4+π) Ry(−θ5) Rz(θ6+π) is the same rotation.
  const double b[kArmJoints] = {t1, t2, t3, t4 + kPi, -t5, t6 + kPi};
  emit(m, b, out);
}

void inverse(const OpwModel& m, const Eigen::Isometry3d& pose, AnalyticSolutions& out) {
  out.count = 0;
  const OpwParameters& p = m.geometry;
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d c = pose.translation() - p.c4 * r.col(2);  // wrist centre
  double n2 = c.x() * c.x() + c.y() * c.y() - p.b * p.b;
  if (n2 < 0.0) {
    if (n2 < -kDomainTolerance * std::max(1.0, p.b * p.b)) return;
    n2 = 0.0;
  }
  const double n = std::sqrt(n2);
  const double phi = std::atan2(c.y(), c.x());
  // Branch i: the arm plane faces the wrist centre; branch ii: it reaches over backwards.
  const double theta1[2] = {phi - std::atan2(p.b, n), phi - std::atan2(p.b, -n)};
  const double ux[2] = {n - p.a1, -n - p.a1};
  const double uz = c.z() - p.c1;
  const double k2 = p.a2 * p.a2 + p.c3 * p.c3;
  const double k = std::sqrt(k2);
  const double psi3 = std::atan2(p.a2, p.c3);
  for (int i = 0; i < 2; ++i) {
    const double s2 = ux[i] * ux[i] + uz * uz;
    double cos_delta = (s2 - p.c2 * p.c2 - k2) / (2.0 * p.c2 * k);
    if (!clamp_unit(cos_delta)) continue;
    const double d = std::acos(cos_delta);
    const double reach_angle = std::atan2(ux[i], uz);
    for (const double delta : {d, -d}) {
      const double t3 = delta - psi3;
      const double t2 = reach_angle - std::atan2(k * std::sin(delta), p.c2 + k * std::cos(delta));
      opw_wrist(m, theta1[i], t2, t3, r, out);
    }
  }
}

// Solutions this close outside a limit are rounding at the limit and are clamped onto it.
constexpr double kLimitTolerance = 1e-12;
// At most this many values 2π apart fit one joint: load refuses ranges wider than 6π.
constexpr int kMaxTurnVariants = 4;

double angular_distance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, kTwoPi - d);  // a, b in (−π, π]
}

bool same_branch(const ArmJoints& a, const ArmJoints& b) {
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    if (angular_distance(a[i], b[i]) > kDuplicateTolerance) return false;
  }
  return true;
}

}  // namespace

void opw_inverse_before(const OpwModel& model, const Eigen::Isometry3d& base_T_flange,
                        AnalyticSolutions& out) noexcept {
  inverse(model, base_T_flange, out);
}

void solve_ik_before(const Robot& robot, const Eigen::Isometry3d& world_T_tcp, IkSolutions& out) noexcept {
  out.count = 0;
  out.truncated = false;
  const Eigen::Isometry3d base_T_flange = robot.world_T_base().inverse(Eigen::Isometry) *
                                          world_T_tcp *
                                          robot.flange_T_tcp().inverse(Eigen::Isometry);
  AnalyticSolutions raw;
  if (const auto* opw = std::get_if<OpwModel>(&robot.analytic_model())) {
    opw_inverse_before(*opw, base_T_flange, raw);
  } else {  // the UR closed form did not change
    analytic_inverse(robot.analytic_model(), base_T_flange, raw);
  }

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
    // within the limits (Descartes #193: dropping them loses reachable configurations).
    double variants[kArmJoints][kMaxTurnVariants];
    int variant_count[kArmJoints];
    bool reachable = true;
    for (std::size_t j = 0; j < kArmJoints && reachable; ++j) {
      const JointLimit& lim = robot.joints()[j].limit;
      double value =
          branch[j] + kTwoPi * std::ceil((lim.lower - kLimitTolerance - branch[j]) / kTwoPi);
      int n = 0;
      for (; value <= lim.upper + kLimitTolerance && n < kMaxTurnVariants; value += kTwoPi) {
        variants[j][n++] = std::clamp(value, lim.lower, lim.upper);
      }
      variant_count[j] = n;
      reachable = n > 0;
    }
    if (!reachable) continue;

    int index[kArmJoints] = {0, 0, 0, 0, 0, 0};
    for (;;) {
      if (out.count == IkSolutions::kCapacity) {
        out.truncated = true;
        return;
      }
      Joints& q = out.q[static_cast<std::size_t>(out.count++)];
      q = Joints(robot.joint_count());
      for (std::size_t j = 0; j < kArmJoints; ++j) q[j] = variants[j][index[j]];
      int j = static_cast<int>(kArmJoints) - 1;
      while (j >= 0 && ++index[j] == variant_count[j]) index[j--] = 0;
      if (j < 0) break;
    }
  }
}

}  // namespace pipegrasp::reference

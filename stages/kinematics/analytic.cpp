#include "kinematics/analytic.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include "core/pose.hpp"

namespace pipegrasp::kinematics {
namespace {

// Arguments of acos/sqrt that overshoot their domain by less than this (relative) are rounding
// at the reach boundary and are clamped; larger overshoots mean the pose is out of reach.
constexpr double kDomainTolerance = 1e-12;
// Below this the wrist axes 4 and 6 are aligned to machine precision; the split of the rotation
// between them is then arbitrary and θ4 = 0 makes the result deterministic.
constexpr double kWristSingular = 1e-12;

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

// Clamps x into [−1, 1] when it overshoots by rounding only; returns false when out of domain.
bool clamp_unit(double& x) {
  if (!(std::fabs(x) <= 1.0 + kDomainTolerance)) return false;  // also rejects NaN
  if (x > 1.0) x = 1.0;
  if (x < -1.0) x = -1.0;
  return true;
}

// The robot's joint value of the model's angle θ_j.
template <typename Model>
double joint_value(const Model& m, std::size_t j, double theta) {
  return wrap_to_pi((theta + m.offset[j]) * m.sign[j]);
}

template <typename Model>
void emit(const Model& m, const double (&theta)[kArmJoints], AnalyticSolutions& out) {
  ArmJoints q;
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    q[i] = joint_value(m, i, theta[i]);
    if (!std::isfinite(q[i])) return;
  }
  if (out.count < AnalyticSolutions::kCapacity) out.q[out.count++] = q;
}

// As emit, for a branch whose joints 0–2 (finite) and 4 are known and θ4, θ6 are given.
void emit_wrist(const OpwModel& m, const double (&arm_q)[LeadingJointRanges::kJoints], double t4, double q4, double t6,
                AnalyticSolutions& out) {
  const ArmJoints q = {arm_q[0], arm_q[1], arm_q[2], joint_value(m, 3, t4), q4, joint_value(m, 5, t6)};
  if (!(std::isfinite(q[3]) && std::isfinite(q[4]) && std::isfinite(q[5]))) return;
  if (out.count < AnalyticSolutions::kCapacity) out.q[out.count++] = q;
}

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// Records an unfinished branch by its joints 0–2 (kUnknown where not computed).
void skip(const double (&q)[LeadingJointRanges::kJoints], AnalyticSolutions& out) {
  out.skipped[static_cast<std::size_t>(out.skipped_count++)] = {q[0], q[1], q[2], kUnknown, kUnknown, kUnknown};
}

// Whether a branch may go on with θ_j, which gives joint value q: true without ranges.
bool usable(const LeadingJointRanges* ranges, std::size_t j, double q) {
  return !ranges || lowest_turn_from(q, ranges->lower[j]) <= ranges->upper[j];
}

// ----- OPW ----------------------------------------------------------------------------------

Eigen::Isometry3d forward(const OpwParameters& p, const double (&t)[kArmJoints]) {
  const Eigen::Vector3d u =
      rot_y(t[1]) * (Eigen::Vector3d(0, 0, p.c2) + rot_y(t[2]) * Eigen::Vector3d(p.a2, 0, p.c3));
  const Eigen::Vector3d wrist = rot_z(t[0]) * (Eigen::Vector3d(p.a1, p.b, p.c1) + u);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rot_z(t[0]) * rot_y(t[1] + t[2]) * rot_z(t[3]) * rot_y(t[4]) * rot_z(t[5]);
  pose.translation() = wrist + p.c4 * pose.linear().col(2);
  return pose;
}

// A unit direction (cos, sin) of an angle.
struct Direction {
  double c, s;
};

// (x, y) / |(x, y)|: the cosine and sine of atan2(y, x) without calling them; where the length
// underflows, of atan2(y, x) itself (0 or ±π for a zero vector, as atan2 gives).
Direction direction_of(double x, double y) {
  const double length2 = x * x + y * y;
  if (!(length2 > 1e-280)) {
    const double angle = std::atan2(y, x);
    return {std::cos(angle), std::sin(angle)};
  }
  const double inverse_length = 1.0 / std::sqrt(length2);
  return {x * inverse_length, y * inverse_length};
}

// cos and sin of a + b and of a − b.
Direction sum(const Direction& a, const Direction& b) { return {a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s}; }
Direction difference(const Direction& a, const Direction& b) { return {a.c * b.c + a.s * b.s, a.s * b.c - a.c * b.s}; }

// Spherical wrist: R_ce = Rz(θ4) Ry(θ5) Rz(θ6) with R_ce = R_0cᵀ R and R_0c = Rz(θ1) Ry(θ2+θ3).
// `shoulder` and `arm` are the directions of θ1 and θ2 + θ3, from the closed form's own
// vectors rather than from the angles (which it reports as well): sines and cosines by
// products and square roots instead of calls, the wrist's solution the same up to rounding.
// arm_q holds the joint values of θ1, θ2, θ3, which both wrist branches share.
void opw_wrist(const OpwModel& m, const double (&arm_q)[LeadingJointRanges::kJoints], const Direction& shoulder,
               const Direction& arm, const Eigen::Matrix3d& r, const LeadingJointRanges* ranges,
               AnalyticSolutions& out) {
  if (!(std::isfinite(arm_q[0]) && std::isfinite(arm_q[1]) && std::isfinite(arm_q[2]))) return;
  // Columns 0 and 2 of w = R_0cᵀ R (the others are not needed): Rz(θ1)ᵀ, then Ry(θ2+θ3)ᵀ.
  const auto wrist_frame = [&](const Eigen::Vector3d& v) {
    const double x = shoulder.c * v.x() + shoulder.s * v.y(), y = shoulder.c * v.y() - shoulder.s * v.x();
    return Eigen::Vector3d(arm.c * x - arm.s * v.z(), y, arm.s * x + arm.c * v.z());
  };
  const Eigen::Vector3d w0 = wrist_frame(r.col(0)), w2 = wrist_frame(r.col(2));
  const double s5_squared = w2.x() * w2.x() + w2.y() * w2.y(), s5 = std::sqrt(s5_squared);
  const double t5 = arc_tangent(s5, w2.z());
  const double q4[2] = {joint_value(m, 4, t5), joint_value(m, 4, -t5)};  // of both wrist branches
  if (ranges) {
    const auto bend_usable = [&](double q) { return lowest_turn_from(q, ranges->bend_lower) <= ranges->bend_upper; };
    if (!bend_usable(q4[0]) && !bend_usable(q4[1])) {
      skip(arm_q, out);
      return;
    }
  }
  const bool regular = s5 > kWristSingular;
  const double t4 = regular ? arc_tangent(w2.y(), w2.x()) : 0.0;
  // θ6 from the residual Rz(θ6) = Ry(−θ5) Rz(−θ4) R_ce rather than from w(2,0), w(2,1): near the
  // singularity θ4 is ill-conditioned, and the residual makes θ6 absorb its error exactly. With
  // cos θ4, sin θ4 as (w02, w12) / s5 and cos θ5, sin θ5 as (w22, s5) (a unit vector up to
  // rounding), both of atan2's arguments scaled by s5 > 0, which leaves the angle and saves the
  // divisions; at the singularity θ4 = 0.
  const double t6 = regular ? arc_tangent(w2.x() * w0.y() - w2.y() * w0.x(),
                                         w2.z() * (w2.x() * w0.x() + w2.y() * w0.y()) - s5_squared * w0.z())
                            : arc_tangent(w0.y(), w2.z() * w0.x() - s5 * w0.z());
  emit_wrist(m, arm_q, t4, q4[0], t6, out);
  // The flipped wrist: Rz(θ4+π) Ry(−θ5) Rz(θ6+π) is the same rotation.
  emit_wrist(m, arm_q, t4 + kPi, q4[1], t6 + kPi, out);
}

// The branches share what they can: the shoulder's and the elbow's angles and directions per
// shoulder branch; the elbow's two branches use that sin(−δ) = −sin δ, cos(−δ) = cos δ and
// atan2(−y, x) = −atan2(y, x) exactly in IEEE arithmetic; and for b = 0 the shoulder offsets
// atan2(0, ±n) are exactly 0 and π.
// The reach excess analytic_reach_excess reports: the least over the branches a solve drops.
struct ReachExcess {
  double metres = std::numeric_limits<double>::infinity();
  void add(double excess) { metres = std::min(metres, std::max(0.0, excess)); }
};

// The forearm's length k from axis 3 to the wrist centre and its angle ψ3 to the arm's axis:
// constants of the model, remembered per thread for the model solved last (solves of one
// robot come in long runs), so that ψ3's arc tangent is not paid per pose.
struct ElbowConstants {
  std::uint64_t a2_bits = 0, c3_bits = 0;
  bool valid = false;
  double k2 = 0, k = 0, psi3 = 0;
  Direction psi3_direction{1, 0};
};

const ElbowConstants& elbow_constants_of(const OpwParameters& p) {
  thread_local ElbowConstants memo;
  const auto a2_bits = std::bit_cast<std::uint64_t>(p.a2), c3_bits = std::bit_cast<std::uint64_t>(p.c3);
  if (!memo.valid || memo.a2_bits != a2_bits || memo.c3_bits != c3_bits) {
    const double k2 = p.a2 * p.a2 + p.c3 * p.c3, psi3 = std::atan2(p.a2, p.c3);
    memo = {a2_bits, c3_bits, true, k2, std::sqrt(k2), psi3, direction_of(p.c3, p.a2)};
  }
  return memo;
}

void inverse(const OpwModel& m, const Eigen::Isometry3d& pose, AnalyticSolutions& out, ReachExcess* excess,
             const LeadingJointRanges* ranges) {
  const OpwParameters& p = m.geometry;
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d c = pose.translation() - p.c4 * r.col(2);  // wrist centre
  double n2 = c.x() * c.x() + c.y() * c.y() - p.b * p.b;
  if (n2 < 0.0) {
    if (n2 < -kDomainTolerance * std::max(1.0, p.b * p.b)) {
      if (excess) excess->add(std::fabs(p.b) - std::hypot(c.x(), c.y()));
      return;
    }
    n2 = 0.0;
  }
  const double n = std::sqrt(n2);
  const double phi = arc_tangent(c.y(), c.x());
  // Branch i: the arm plane faces the wrist centre; branch ii: it reaches over backwards.
  const bool no_lateral_offset = p.b == 0.0 && !std::signbit(p.b);
  const double theta1[2] = {no_lateral_offset ? phi : phi - arc_tangent(p.b, n),
                            no_lateral_offset ? phi - kPi : phi - arc_tangent(p.b, -n)};
  const double ux[2] = {n - p.a1, -n - p.a1};
  const double uz = c.z() - p.c1;
  const ElbowConstants& elbow_constants = elbow_constants_of(p);
  const double k2 = elbow_constants.k2, k = elbow_constants.k, psi3 = elbow_constants.psi3;
  for (int i = 0; i < 2; ++i) {
    const double s2 = ux[i] * ux[i] + uz * uz;
    double cos_delta = (s2 - p.c2 * p.c2 - k2) / (2.0 * p.c2 * k);
    if (!clamp_unit(cos_delta)) {
      // The wrist centre lies outside the annulus of radii |c2 − k| and c2 + k about axis 2.
      if (excess) excess->add(std::max(std::fabs(p.c2 - k) - std::sqrt(s2), std::sqrt(s2) - (p.c2 + k)));
      continue;
    }
    // Joint values as far as known, per elbow branch: joint 0, then 2 (from δ alone), then 1.
    double q[2][LeadingJointRanges::kJoints] = {{kUnknown, kUnknown, kUnknown}, {kUnknown, kUnknown, kUnknown}};
    q[0][0] = q[1][0] = joint_value(m, 0, theta1[i]);
    if (!usable(ranges, 0, q[0][0])) {
      skip(q[0], out);
      continue;
    }
    const double d = std::acos(cos_delta);
    const double theta3[2] = {d - psi3, -d - psi3};
    bool elbow_usable[2];
    for (int e = 0; e < 2; ++e) {
      q[e][2] = joint_value(m, 2, theta3[e]);
      elbow_usable[e] = usable(ranges, 2, q[e][2]);
      if (!elbow_usable[e]) skip(q[e], out);
    }
    if (!elbow_usable[0] && !elbow_usable[1]) continue;
    // sin δ from cos δ; (1 − x)(1 + x) keeps its digits where δ is small.
    const Direction delta{cos_delta, std::sqrt((1.0 - cos_delta) * (1.0 + cos_delta))};
    const double reach_angle = arc_tangent(ux[i], uz);
    const double elbow_x = p.c2 + k * delta.c, elbow_y = k * delta.s;
    const double elbow = arc_tangent(elbow_y, elbow_x);
    const double theta2[2] = {reach_angle - elbow, reach_angle + elbow};
    Direction shoulder{0, 0}, arm[2] = {{0, 0}, {0, 0}};  // of θ1 and of θ2 + θ3 per elbow branch
    bool directions_known = false;
    for (int e = 0; e < 2; ++e) {
      if (!elbow_usable[e]) continue;
      q[e][1] = joint_value(m, 1, theta2[e]);
      if (!usable(ranges, 1, q[e][1])) {
        skip(q[e], out);
        continue;
      }
      if (!directions_known) {
        const Direction toward = direction_of(c.x(), c.y());
        if (no_lateral_offset) {
          shoulder = i == 0 ? toward : Direction{-toward.c, -toward.s};
        } else {
          shoulder = difference(toward, direction_of(i == 0 ? n : -n, p.b));
        }
        // θ2 + θ3 = (R − ψ3) ± (δ − E).
        const Direction reach = difference(direction_of(uz, ux[i]), elbow_constants.psi3_direction);
        const Direction bend = difference(delta, direction_of(elbow_x, elbow_y));
        arm[0] = sum(reach, bend);
        arm[1] = difference(reach, bend);
        directions_known = true;
      }
      opw_wrist(m, q[e], shoulder, arm[e], r, ranges, out);
    }
  }
}

// ----- UR -----------------------------------------------------------------------------------

// Standard DH: Rz(θ) Tz(d) Tx(a) Rx(α), with cos α and sin α given exactly.
Eigen::Isometry3d dh(double theta, double d, double a, double cos_alpha, double sin_alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << ct, -st * cos_alpha, st * sin_alpha, st, ct * cos_alpha, -ct * sin_alpha, 0.0,
      sin_alpha, cos_alpha;
  t.translation() << a * ct, a * st, d;
  return t;
}

struct UrLink {
  double d, a, cos_alpha, sin_alpha;
};

std::array<UrLink, kArmJoints> ur_links(const UrParameters& p) {
  return {{{p.d1, 0.0, 0.0, 1.0},
           {0.0, p.a2, 1.0, 0.0},
           {0.0, p.a3, 1.0, 0.0},
           {p.d4, 0.0, 0.0, 1.0},
           {p.d5, 0.0, 0.0, -1.0},
           {p.d6, 0.0, 1.0, 0.0}}};
}

Eigen::Isometry3d forward(const UrParameters& p, const double (&t)[kArmJoints]) {
  const auto links = ur_links(p);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    const UrLink& l = links[i];
    pose = pose * dh(t[i], l.d, l.a, l.cos_alpha, l.sin_alpha);
  }
  return pose;
}

// At the UR wrist singularity (s5 = 0) axis 6 is parallel to axes 2–4, so θ6 is free but,
// unlike in a spherical wrist, it moves the wrist-1 point: o4 = o5 − d5·z4 with
// z4 = −s6·X − c6·Y. Pick θ6 so that o4 lands as near the middle of the 2R arm's reachable
// annulus as the circle of radius d5 around o5 allows: a solution whenever one exists.
double ur_singular_wrist(const UrParameters& p, double s1, double c1, const Eigen::Vector3d& p5,
                         const Eigen::Matrix3d& r) {
  const Eigen::Vector3d z1(s1, -c1, 0.0);
  const Eigen::Vector3d w = p5 - Eigen::Vector3d(0.0, 0.0, p.d1) - p.d4 * z1;  // in the arm plane
  const double reach_min = std::fabs(std::fabs(p.a2) - std::fabs(p.a3));
  const double reach_max = std::fabs(p.a2) + std::fabs(p.a3);
  const double distance = w.norm();
  Eigen::Vector3d towards =
      distance > 1e-12 ? Eigen::Vector3d(w / distance) : Eigen::Vector3d(-c1, -s1, 0.0);
  const Eigen::Vector3d across = z1.cross(towards);
  const double wanted =
      std::clamp(0.5 * (reach_min + reach_max), std::fabs(distance - p.d5), distance + p.d5);
  double cos_beta = distance > 1e-12 ? (distance * distance + p.d5 * p.d5 - wanted * wanted) /
                                           (2.0 * distance * p.d5)
                                     : 1.0;
  cos_beta = std::clamp(cos_beta, -1.0, 1.0);
  const double sin_beta = std::sqrt(1.0 - cos_beta * cos_beta);
  const Eigen::Vector3d z4 = cos_beta * towards + sin_beta * across;
  return std::atan2(-z4.dot(r.col(0)), -z4.dot(r.col(1)));
}

void inverse(const UrModel& m, const Eigen::Isometry3d& pose, AnalyticSolutions& out, ReachExcess* excess,
             const LeadingJointRanges* /*ranges: every branch is computed*/) {
  const UrParameters& p = m.geometry;
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d& pos = pose.translation();
  // Origin of frame 5 lies d4 along axis 2 (z1 = (sin θ1, −cos θ1, 0)) from the base z axis.
  const Eigen::Vector3d p5 = pos - p.d6 * r.col(2);
  const double radius = std::sqrt(p5.x() * p5.x() + p5.y() * p5.y());
  double ratio = radius > 0.0 ? p.d4 / radius : 2.0;
  if (!clamp_unit(ratio)) {
    // Axis 5's origin is nearer axis 1 than the shoulder offset d4 allows.
    if (excess) excess->add(std::fabs(p.d4) - radius);
    return;
  }
  const double phi = std::atan2(p5.y(), p5.x());
  const double psi = std::acos(ratio);
  for (const double t1 : {phi + psi + 0.5 * kPi, phi - psi + 0.5 * kPi}) {
    const double c1 = std::cos(t1), s1 = std::sin(t1);
    // z1 expressed in frame 6 is (s5 c6, −s5 s6, c5). Reading θ5 from all three components with
    // atan2 keeps it accurate at the wrist singularity, where acos(c5) would lose half the digits.
    // (θ1 already satisfies z1 · TCP = d4 + d6 c5, so this c5 is the one the position needs.)
    const double xz1 = r(0, 0) * s1 - r(1, 0) * c1;
    const double yz1 = r(0, 1) * s1 - r(1, 1) * c1;
    const double zz1 = r(0, 2) * s1 - r(1, 2) * c1;
    const double a5 = std::atan2(std::sqrt(xz1 * xz1 + yz1 * yz1), zz1);
    const Eigen::Isometry3d t01_inv = dh(t1, p.d1, 0.0, 0.0, 1.0).inverse(Eigen::Isometry);
    const Eigen::Isometry3d t16 = t01_inv * pose;
    for (const double t5 : {a5, -a5}) {
      const double s5 = std::sin(t5);
      const double t6 = std::fabs(s5) > kWristSingular
                            ? std::atan2(-yz1 * (s5 > 0 ? 1.0 : -1.0), xz1 * (s5 > 0 ? 1.0 : -1.0))
                            : ur_singular_wrist(p, s1, c1, p5, r);
      const Eigen::Isometry3d t14 = t16 * dh(t6, p.d6, 0.0, 1.0, 0.0).inverse(Eigen::Isometry) *
                                    dh(t5, p.d5, 0.0, 0.0, -1.0).inverse(Eigen::Isometry);
      const double x = t14.translation().x(), y = t14.translation().y();
      double cos3 = (x * x + y * y - p.a2 * p.a2 - p.a3 * p.a3) / (2.0 * p.a2 * p.a3);
      if (!clamp_unit(cos3)) {
        // The wrist-1 point lies outside the annulus of radii ||a2| − |a3|| and |a2| + |a3|.
        if (excess) {
          const double distance = std::hypot(x, y);
          excess->add(std::max(std::fabs(std::fabs(p.a2) - std::fabs(p.a3)) - distance,
                               distance - (std::fabs(p.a2) + std::fabs(p.a3))));
        }
        continue;
      }
      const double a3 = std::acos(cos3);
      const double t234 = std::atan2(t14.linear()(1, 0), t14.linear()(0, 0));
      for (const double t3 : {a3, -a3}) {
        const double t2 =
            std::atan2(y, x) - std::atan2(p.a3 * std::sin(t3), p.a2 + p.a3 * std::cos(t3));
        const double t[kArmJoints] = {t1, t2, t3, t234 - t2 - t3, t5, t6};
        emit(m, t, out);
      }
    }
  }
}

}  // namespace

double wrap_to_pi(double angle) noexcept {
  if (!std::isfinite(angle)) return angle;
  // The loops' first steps as selects, which cover the closed forms' angles without a branch
  // to mispredict; the same steps, so the same result.
  angle = angle > kPi ? angle - kTwoPi : angle;
  angle = angle <= -kPi ? angle + kTwoPi : angle;
  while (angle > kPi) angle -= kTwoPi;
  while (angle <= -kPi) angle += kTwoPi;
  return angle;
}

Eigen::Isometry3d analytic_forward(const AnalyticModel& model, const ArmJoints& q) noexcept {
  return std::visit(
      [&](const auto& m) {
        double theta[kArmJoints];
        for (std::size_t i = 0; i < kArmJoints; ++i) theta[i] = m.sign[i] * q[i] - m.offset[i];
        return forward(m.geometry, theta);
      },
      model);
}

void analytic_inverse(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange,
                      AnalyticSolutions& out) noexcept {
  out.count = 0;
  out.skipped_count = 0;
  std::visit([&](const auto& m) { inverse(m, base_T_flange, out, nullptr, nullptr); }, model);
}

void analytic_inverse(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange,
                      const LeadingJointRanges& usable, AnalyticSolutions& out) noexcept {
  out.count = 0;
  out.skipped_count = 0;
  std::visit([&](const auto& m) { inverse(m, base_T_flange, out, nullptr, &usable); }, model);
}

double analytic_reach_excess(const AnalyticModel& model, const Eigen::Isometry3d& base_T_flange) noexcept {
  AnalyticSolutions out;
  ReachExcess excess;
  std::visit([&](const auto& m) { inverse(m, base_T_flange, out, &excess, nullptr); }, model);
  return out.count > 0 ? 0.0 : excess.metres;
}

const char* family_name(const AnalyticModel& model) noexcept {
  struct Name {
    const char* operator()(const OpwModel&) const noexcept { return "opw"; }
    const char* operator()(const UrModel&) const noexcept { return "ur"; }
  };
  return std::visit(Name{}, model);
}

const std::array<double, kArmJoints>& model_signs(const AnalyticModel& model) noexcept {
  return std::visit([](const auto& m) -> const std::array<double, kArmJoints>& { return m.sign; }, model);
}

const std::array<double, kArmJoints>& model_offsets(const AnalyticModel& model) noexcept {
  return std::visit([](const auto& m) -> const std::array<double, kArmJoints>& { return m.offset; }, model);
}

}  // namespace pipegrasp::kinematics

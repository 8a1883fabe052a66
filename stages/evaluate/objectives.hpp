#pragma once
// The objectives of a grasp (paper §3.3.3), defined in one place: what each is called in order
// files, result.json, the cache and the report, how it is computed along a path, and the vector
// of values (or weights) that every consumer shares.
//
// Every objective is a sum of terms along the grasp's path, of one of three kinds:
// - edge terms, one per segment i−1 → i (i ≥ 1): a function of the two configurations;
// - vertex terms, one per waypoint i ≥ 1: a function of the configuration and of the TCP's unit
//   direction of travel from waypoint i−1 to i (zero where it does not translate);
// - position terms: a function of the grasp position (S, len) alone, through the FEA of the pipe
//   clamped there, with a value per waypoint and a total.
// The IK-graph search minimises the weighted edge and vertex terms of a path (the position terms
// are the same on every path of a grasp) and the total adds the weighted position terms:
//   total = min over paths Σᵢ (Σ_edge w_k·e_k(qᵢ₋₁, qᵢ) + Σ_vertex w_k·v_k(qᵢ)) + Σ_position w_k·p_k.
// The paper's three: O1 = Σ‖qᵢ − qᵢ₋₁‖² (edge), O2 = Σ maxDeformᵢ (position, waypoint 0
// excluded: the pipe rests on the fixture), O3 = Σ α(qᵢ) (vertex).
//
// A new objective is one row of kObjectives, its term function below, the schemas' keys (the
// order's objective.weights, result.json's cost) and, for a weighted AHP matrix, one more row and
// column; nothing else names the objectives one by one. Terms are pure functions of plain values,
// so they are exact: the same inputs give the same bits.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "kinematics/types.hpp"

namespace pipegrasp::parse {
struct ObjectiveSettings;
}

namespace pipegrasp::evaluate {

/// Where an objective's terms come from (see the top of this file).
enum class TermKind { edge, vertex, position };

/// The objectives, in the order of kObjectives and of every ObjectiveVector.
enum class Objective : std::size_t { joint_motion, deformation, manipulability };
inline constexpr std::size_t kObjectiveCount = 3;

/// What an edge term sees: the configurations at waypoints i−1 and i, and for a robot on a rail
/// how many metres of carriage travel (joint 6) count as one radian of joint motion.
struct EdgeInput {
  const kinematics::Joints& from;
  const kinematics::Joints& to;
  double carriage_m_per_rad = 1.0;
};

/// What a vertex term sees at waypoint i ≥ 1: the configuration, the arm's world-frame
/// Jacobian at the TCP there (kinematics/types.hpp), the unit direction of TCP travel into
/// it (zero where the TCP moves less than 1 µm) and, for a robot on a free rail, the rail's
/// direction: the whole chain's Jacobian has the column (direction, 0) besides the arm's.
struct VertexInput {
  const kinematics::Joints& q;
  const kinematics::Jacobian& jacobian;
  const Eigen::Vector3d& travel;
  const Eigen::Vector3d* carriage_direction = nullptr;
};

/// What a position term sees: the pipe's deformation with the grasp clamped, the largest
/// displacement per waypoint (mm; entry 0 is waypoint 0, on the fixture) and their sum over
/// waypoints 1 … n (mm), both from fea/deformation.hpp.
struct PositionInput {
  std::span<const double> max_deformation_mm;
  double deformation_sum_mm;
};

/// One objective's names and kind. Keys are the JSON/YAML keys of the files; symbol, title
/// and unit are for people (the report, messages).
struct ObjectiveDefinition {
  Objective objective;
  TermKind kind;
  std::string_view weight_key;    ///< objective.weights.<key> in orders, cost.weights.<key> in results
  std::string_view value_key;     ///< cost.<key> in result.json and `cache show`
  std::string_view waypoint_key;  ///< the per-waypoint value in result.json; empty: not written
  std::string_view symbol;        ///< "O1"
  std::string_view title;         ///< "joint motion"
  std::string_view unit;          ///< "rad²", "mm", "rad/m"
};

inline constexpr std::array<ObjectiveDefinition, kObjectiveCount> kObjectives{{
    {Objective::joint_motion, TermKind::edge, "joint_motion", "joint_motion", "", "O1", "joint motion",
     "rad²"},
    {Objective::deformation, TermKind::position, "deformation", "deformation_mm", "max_deformation_mm", "O2",
     "deformation", "mm"},
    // α = (uᵀ J_v J_vᵀ u)^(−1/2): J_v maps rad/s to m/s, so α is in rad/m.
    {Objective::manipulability, TermKind::vertex, "manipulability", "manipulability", "force_manipulability",
     "O3", "force manipulability", "rad/m"},
}};

constexpr const ObjectiveDefinition& definition(Objective k) noexcept {
  return kObjectives[static_cast<std::size_t>(k)];
}

/// One value per objective, in kObjectives' order: a grasp's objective values, a waypoint's
/// terms or the weights.
struct ObjectiveVector {
  std::array<double, kObjectiveCount> value{};

  constexpr double& operator[](Objective k) noexcept { return value[static_cast<std::size_t>(k)]; }
  constexpr double operator[](Objective k) const noexcept { return value[static_cast<std::size_t>(k)]; }
  constexpr double& operator[](std::size_t k) noexcept { return value[k]; }
  constexpr double operator[](std::size_t k) const noexcept { return value[k]; }
  constexpr std::size_t size() const noexcept { return kObjectiveCount; }
  bool operator==(const ObjectiveVector&) const = default;
};

/// The weights an order's objective settings give, in kObjectives' order. Throws
/// std::invalid_argument where the settings do not match the objectives (the order schema
/// rules that out).
ObjectiveVector weights_of(const parse::ObjectiveSettings& settings);

// ----- the terms ------------------------------------------------------------------------------

/// O1's term: ‖b − a‖² (rad²) over the arm's joints, then each external axis' travel in
/// radians at carriage_m_per_rad, (Δs / carriage_m_per_rad)², joint by joint in index order.
inline double joint_motion_term(const EdgeInput& in) noexcept {
  double sum = 0;
  for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) sum += (in.from[j] - in.to[j]) * (in.from[j] - in.to[j]);
  for (std::size_t j = kinematics::kArmJoints; j < in.from.size(); ++j) {
    const double d = (in.from[j] - in.to[j]) / in.carriage_m_per_rad;
    sum += d * d;
  }
  return sum;
}

/// O3's term: the force manipulability α = (uᵀ J_v J_vᵀ u)^(−1/2) = 1/‖J_vᵀ u‖ along the
/// direction of travel u, J_v the translational rows of the whole chain's Jacobian (a free
/// rail's column adds (direction · u)²); 0 where the TCP does not translate (there is no
/// direction to move in); +∞ where no joint motion moves the TCP along u.
inline double force_manipulability_term(const VertexInput& in) noexcept {
  if (in.travel.isZero()) return 0;
  double along = (in.jacobian.topRows<3>().transpose() * in.travel).squaredNorm();
  if (in.carriage_direction) {
    const double rail = in.carriage_direction->dot(in.travel);
    along += rail * rail;
  }
  return along > 0 ? 1.0 / std::sqrt(along) : std::numeric_limits<double>::infinity();
}

/// O2's value per waypoint i: maxDeformᵢ (mm).
inline double deformation_term(const PositionInput& in, std::size_t waypoint) noexcept {
  return in.max_deformation_mm[waypoint];
}
/// O2: Σ_{i ≥ 1} maxDeformᵢ (mm).
inline double deformation_total(const PositionInput& in) noexcept { return in.deformation_sum_mm; }

/// The edge term of objective k (0 for objectives of another kind).
inline double edge_term(Objective k, const EdgeInput& in) noexcept {
  switch (k) {
    case Objective::joint_motion: return joint_motion_term(in);
    case Objective::deformation:
    case Objective::manipulability: return 0;
  }
  return 0;
}
/// The vertex term of objective k (0 for objectives of another kind).
inline double vertex_term(Objective k, const VertexInput& in) noexcept {
  switch (k) {
    case Objective::manipulability: return force_manipulability_term(in);
    case Objective::joint_motion:
    case Objective::deformation: return 0;
  }
  return 0;
}
/// The position value of objective k at one waypoint, and its total (0 for other kinds).
inline double position_term(Objective k, const PositionInput& in, std::size_t waypoint) noexcept {
  switch (k) {
    case Objective::deformation: return deformation_term(in, waypoint);
    case Objective::joint_motion:
    case Objective::manipulability: return 0;
  }
  return 0;
}
inline double position_total(Objective k, const PositionInput& in) noexcept {
  switch (k) {
    case Objective::deformation: return deformation_total(in);
    case Objective::joint_motion:
    case Objective::manipulability: return 0;
  }
  return 0;
}

// ----- weighted sums ------------------------------------------------------------------------------

/// Calls f(k) for every objective of kind `kind`, in kObjectives' order, resolved at compile time.
template <TermKind kind, typename F>
constexpr void for_each_objective_of(F&& f) {
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    (
        [&] {
          if constexpr (kObjectives[K].kind == kind) f(kObjectives[K].objective);
        }(),
        ...);
  }(std::make_index_sequence<kObjectiveCount>{});
}

/// Σ over edge objectives of w_k · e_k(from, to): an edge's cost in the IK graph.
inline double edge_cost(const ObjectiveVector& w, const EdgeInput& in) noexcept {
  double sum = 0;
  for_each_objective_of<TermKind::edge>([&](Objective k) { sum += w[k] * edge_term(k, in); });
  return sum;
}

/// Σ over vertex objectives of w_k · v_k(q): a vertex's cost in the IK graph, from the terms
/// vertex_terms() computed.
inline double vertex_cost(const ObjectiveVector& w, const ObjectiveVector& terms) noexcept {
  double sum = 0;
  for_each_objective_of<TermKind::vertex>([&](Objective k) { sum += w[k] * terms[k]; });
  return sum;
}

/// Every vertex objective's term at one waypoint (others 0).
inline ObjectiveVector vertex_terms(const VertexInput& in) noexcept {
  ObjectiveVector terms;
  for_each_objective_of<TermKind::vertex>([&](Objective k) { terms[k] = vertex_term(k, in); });
  return terms;
}

/// Σ over position objectives of w_k · p_k: what the grasp position adds to every path's cost.
inline double position_cost(const ObjectiveVector& w, const PositionInput& in) noexcept {
  double sum = 0;
  for_each_objective_of<TermKind::position>([&](Objective k) { sum += w[k] * position_total(k, in); });
  return sum;
}

}  // namespace pipegrasp::evaluate

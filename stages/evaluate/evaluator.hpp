#pragma once
// Grasp evaluation: the paper's Function 1 (GRASP-EVALUATION-MULTI-IK), with the IK graph
// searched in one forward pass and its edges checked lazily.
//
// For grasp g and waypoint i = 0 … n the TCP must reach T_e,i = A_p,i · B_e^P(g).
// Constraints (Cost(C), paper eq. 14–15, summed over every waypoint so that infeasible grasps
// stay comparable): a grasp on a section the gripper cannot close on (its outer diameter outside
// the robot file's gripper.pipe_od_mm) costs 2 per waypoint, as if no waypoint were reachable,
// and nothing else is checked; otherwise 2 for a waypoint with no IK solution inside the joint limits, 1 for one
// whose every solution collides (or misses the safety distance), 0 otherwise; plus 1 for each
// segment between consecutive waypoints that every remaining path has to cross in collision
// (see below). Objectives only for Cost(C) = 0:
//   O1 = Σᵢ ‖qᵢ − qᵢ₋₁‖²   (rad²)            joint motion
//   O2 = Σᵢ maxDeformᵢ    (mm)               pipe sag, from the FEA (memoised per position)
//   O3 = Σᵢ α(qᵢ),  α(q) = (uᵢᵀ J_v J_vᵀ uᵢ)^(−1/2)   force manipulability along the motion
// with uᵢ the unit direction of TCP travel from waypoint i−1 to i and J_v the translational
// rows of the world-frame Jacobian at the TCP. Where the TCP does not translate between two
// waypoints (less than 1 µm) there is no direction to move in and αᵢ counts 0.
// Total = min over paths (w1·O1 + w3·O3) + w2·O2.
//
// The path: the IK graph holds every IK solution of each waypoint, each turn variant of a
// configuration (a joint a whole turn further round) a vertex of its own; the cheapest path is
// found by a forward pass over the layers (wrapped_path.hpp), then its vertices (configuration
// checks) and its segments (joint-space motion at the collision model's resolution) are checked.
// The turn variants of one configuration share its check and its vertex cost (one Jacobian),
// and the motions between two configurations that differ by the same turns share one check. A failed
// vertex or edge is removed and the search repeated, until the cheapest path passes or none
// is left — so only vertices and edges on candidate paths are ever checked, and the path found
// is the cheapest through collision-free vertices and passing edges. Only when an unreachable
// waypoint has already made the grasp infeasible, or a report is wanted, are the vertices
// checked eagerly (each waypoint until it has a free solution, or all of them). When no path is
// left, every vertex is settled and segments are counted as cut where no edge from any free
// vertex still reachable (through passing edges) into the next layer passes; each adds 1 to
// Cost(C).
//
// Single-IK mode (paper §6.2.4): one configuration per waypoint from the numeric IK, seeded by
// the previous waypoint's configuration (waypoint 0 by the robot's zero configuration clamped
// into its limits); no graph. A waypoint where it fails counts 2, one in collision 1, a
// colliding segment 1.
//
// Approach and retreat (approach.hpp): once a grasp has a collision-free path, the straight
// approach to waypoint 0 and the retreat from the last waypoint are planned from the chosen
// configurations. When the order asks for checked approaches (approach.checked, the default),
// a failed approach or retreat adds 1 to Cost(C), so the optimisers skip the grasp like any
// other violation; the lower bound stays valid because this only ever makes a grasp worse.
// With approach.checked false they are planned only when a report is asked for, and reported
// without changing the score. The moves between the home pose and the job count only for a
// robot on a free rail, where they are the carriage's travel across the cell (approach.hpp).
//
// A free carriage (ProblemSettings::carriage) makes the carriage position joint 6: a layer's
// vertices are the arm's IK solutions at every carriage position of Problem::carriage_positions()
// from which the TCP lies within Robot::reach_bound_m() (farther ones are skipped before any IK),
// position by position. O1 counts the carriage's travel at carriage_m_per_rad metres per radian;
// O3 takes the rail's column into the Jacobian (objectives.hpp).
//
// Problem is immutable except for its deformation memo (thread-safe). EvaluationWorkspace is
// per thread. Evaluating the same grasp gives bit-identical results in any thread, in any order.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "collision/collision_model.hpp"
#include "evaluate/approach.hpp"
#include "evaluate/objectives.hpp"
#include "evaluate/problem_settings.hpp"
#include "fea/deformation.hpp"
#include "frame/pipe_frame.hpp"
#include "kinematics/ik.hpp"
#include "parse/order.hpp"

namespace pipegrasp::evaluate {

/// The outcome of one grasp evaluation, as the optimisers compare them (Deb's rules).
struct GraspScore {
  int constraint_cost = 0;   ///< Cost(C); 0 = feasible
  double total = kInfinityCost;
  /// O1 (rad²), O2 (mm), O3 (rad/m), … as objectives.hpp defines them; feasible grasps only
  /// (all 0 otherwise).
  ObjectiveVector objectives{};
  /// Set by an evaluation that its cutoff stopped (EvaluationOptions::cutoff): `total` is then
  /// only a lower bound, at or above the cutoff, and the grasp may even be infeasible. It ranks
  /// as a feasible grasp of that total, so it never beats an incumbent whose total was the
  /// cutoff; nothing else may be read from it.
  bool bounded = false;
  bool feasible() const noexcept { return constraint_cost == 0; }
  static constexpr double kInfinityCost = 1e300;
};

/// Deb's rules (paper §4.1): feasible beats infeasible; between infeasible grasps the smaller
/// constraint cost wins; between feasible ones the lower total. Returns true when a is better.
bool better(const GraspScore& a, const GraspScore& b) noexcept;

enum class WaypointStatus { ok, unreachable, colliding };

struct WaypointReport {
  WaypointStatus status = WaypointStatus::ok;
  int ik_solutions = 0;       ///< within the joint limits
  int free_solutions = 0;     ///< of those, collision-free
  std::string contact;        ///< a colliding pair when status is colliding
  collision::Contact pair;    ///< that pair and its clearance (colliding waypoints)
  /// Why an unreachable waypoint has no solution, and by how much (kinematics/ik.hpp).
  kinematics::ReachShortfall reach;
  Eigen::Isometry3d pipe_pose = Eigen::Isometry3d::Identity();  ///< A_p,i (world, m)
  Eigen::Isometry3d tcp_pose = Eigen::Isometry3d::Identity();   ///< T_e,i (world, m)
  kinematics::Joints joints;     ///< on the chosen path (feasible grasps)
  /// Each objective's value at this waypoint on the chosen path (feasible grasps): the edge
  /// term into it (0 at waypoint 0), its vertex term (0 at waypoint 0), the position's value
  /// here (maxDeform_i, also at waypoint 0, where O2 does not count it).
  ObjectiveVector terms;
};

/// Everything about one evaluation, for `evaluate`, result.json and the report.
struct GraspReport {
  GraspScore score;
  /// Why the grasp cannot be held at all, e.g. "section S5 is 22 mm OD; the gripper closes on
  /// 6 to 20 mm"; empty when it can.
  std::string grasp_failure;
  std::vector<WaypointReport> waypoints;
  std::vector<std::string> cut_segments;  ///< "segment 3→4: link_4 vs cabinet_north (…)"
  int edges_checked = 0;
  /// Whether `approach` was planned: only for grasps with a collision-free path.
  bool approach_planned = false;
  /// The approach and retreat of the chosen path (see approach.hpp).
  ApproachRetreat approach;
};

/// The robot and the cell as an order's carriage setting places them (parse::CarriageSettings):
/// without a rail in the cell, both as given; with the carriage locked, the robot's mount and
/// the carriage's shapes (as obstacles) at its position; with it free, the robot on the rail
/// (kinematics::Robot::on_rail: joint 6 the carriage position) and the cell as given. `robot`
/// stands on the cell's robot_mount.
struct PlacedRobot {
  kinematics::Robot robot;
  collision::Cell cell;
};
PlacedRobot place_on_carriage(const parse::CarriageSettings& carriage, const kinematics::Robot& robot,
                              const collision::Cell& cell);

/// What the evaluator needs of an order, built once: its settings and the models built from
/// them, the robot and the cell (placed by place_on_carriage).
class Problem {
 public:
  Problem(ProblemSettings settings, const kinematics::Robot& robot, const collision::Cell& cell);
  Problem(ProblemSettings settings, const PlacedRobot& placed);
  /// The problem of `order` (problem_settings(order)).
  Problem(const parse::Order& order, const kinematics::Robot& robot, const collision::Cell& cell);

  const ProblemSettings& settings() const noexcept { return settings_; }
  const frame::PipeFrame& pipe() const noexcept { return settings_.pipe; }
  /// A_p,i (world ← pipe, m).
  const std::vector<Eigen::Isometry3d>& trajectory() const noexcept { return settings_.trajectory; }
  const frame::GraspGrid& grid() const noexcept { return grid_; }
  /// The robot as placed on the carriage (a free carriage is its joint 6).
  const kinematics::Robot& robot() const noexcept { return robot_; }
  /// A free carriage's positions searched at every waypoint (m, increasing): the multiples of the
  /// order's step within the rail's travel. Empty when the carriage does not move.
  const std::vector<double>& carriage_positions() const noexcept { return carriage_positions_; }
  /// O1's scale of carriage travel (m per rad); EdgeInput::carriage_m_per_rad.
  double carriage_m_per_rad() const noexcept { return settings_.carriage.metres_per_radian; }
  /// The free rail's direction (world), for O3; nullptr when the carriage does not move.
  const Eigen::Vector3d* carriage_direction() const noexcept {
    return robot_.rail() ? &robot_.rail()->direction : nullptr;
  }
  const collision::CollisionModel& collision_model() const noexcept { return collision_; }
  const fea::FeaModel& fea_model() const noexcept { return fea_; }
  fea::DeformationMemo& deformation_memo() const noexcept { return *deformation_; }
  const ObjectiveVector& weights() const noexcept { return settings_.weights; }
  std::size_t waypoint_count() const noexcept { return settings_.trajectory.size(); }
  /// The robot's zero configuration clamped into its limits: the single-IK mode's first seed.
  const kinematics::Joints& home() const noexcept { return home_; }
  /// Whether the gripper closes on section `section`'s outer diameter (Robot::gripper_pipe_range).
  bool gripper_fits(int section) const noexcept { return section_fits_[static_cast<std::size_t>(section)] != 0; }

 private:
  ProblemSettings settings_;
  frame::GraspGrid grid_;
  kinematics::Robot robot_;
  collision::CollisionModel collision_;
  fea::FeaModel fea_;
  std::unique_ptr<fea::DeformationMemo> deformation_;
  kinematics::Joints home_;
  std::vector<std::uint8_t> section_fits_;
  std::vector<double> carriage_positions_;
};

/// How the IK graph is searched. Its vertices are every IK solution, turn variants included
/// (kinematics/ik.hpp: the same pose with a joint whole turns further round), so that the path
/// chooses the wrap; both searches give a vertex the cost of its branch's first variant.
enum class IkGraphSearch {
  /// Collision checks shared by the variants of one configuration, and of one motion between
  /// two, and the exact pruned search of wrapped_path.hpp: the one to use.
  wrapped,
  /// Every variant and edge checked on its own, and the dense pass over all k² edges of each
  /// layer pair: the reference `wrapped` is tested against (the same scores and paths), far
  /// slower on a robot with many turn variants.
  dense,
};

struct EvaluationOptions {
  bool single_ik = false;
  IkGraphSearch search = IkGraphSearch::wrapped;
  /// Stops the evaluation as soon as the cost of a path search (a lower bound on the total, since
  /// checks only ever remove vertices and edges) plus w2·O2 is not below this, and returns that
  /// bound as `total` with GraspScore::bounded set: the grasp cannot beat a feasible incumbent
  /// of this cost. kInfinityCost disables the shortcut.
  double cutoff = GraspScore::kInfinityCost;
  /// Only whether the grasp is feasible matters (the exhaustive search): an infeasible grasp is
  /// returned as soon as that is known, with a constraint cost of at least 1 that need not be
  /// its Cost(C) (its violations are not counted), and last_detail() is then incomplete.
  bool feasibility_only = false;
  /// Checks every vertex (each analytic branch once) before the first path search, instead of
  /// only those on candidate paths. The outcome is the same (the path found is the cheapest
  /// through passing vertices and edges, ties included, whichever elements were checked), but
  /// fewer searches run where vertices fail; with feasibility_only a waypoint without a free
  /// solution ends the evaluation before any search. The searches see other graphs, so with a
  /// finite cutoff whether the evaluation stops at the cutoff may differ.
  bool check_vertices_first = false;
};

namespace detail {
struct WorkspaceAccess;
}

/// Per-thread scratch for evaluations: IK buffers, the IK graph, collision and FEA workspaces.
class EvaluationWorkspace {
 public:
  explicit EvaluationWorkspace(const Problem& problem);
  ~EvaluationWorkspace();
  EvaluationWorkspace(EvaluationWorkspace&&) noexcept;

 private:
  friend struct detail::WorkspaceAccess;
  struct State;
  std::unique_ptr<State> state_;
};

struct Evaluation {
  GraspScore score;
};

/// What the last evaluate() call with a workspace found besides the score, for callers that keep
/// more than scores (the memo cache). A view into the workspace, valid until it evaluates again.
/// Filled by every complete evaluation (not by one whose score is `bounded`).
struct EvaluationDetail {
  /// The chosen configuration per waypoint; empty unless the grasp is feasible.
  std::span<const kinematics::Joints> path;
  /// Per waypoint: unreachable (no IK solution), colliding (every solution collides) or ok.
  std::span<const WaypointStatus> waypoints;
  /// Per segment: entry i − 1 is 1 when the segment from waypoint i − 1 to i is cut (every
  /// remaining path crosses it in collision). Empty when no segment was examined for cuts.
  std::span<const std::uint8_t> cut_segments;
  /// The order checks approaches and the chosen path's approach or retreat failed.
  bool approach_failed = false;
};
EvaluationDetail last_detail(const EvaluationWorkspace& workspace) noexcept;

/// A lower bound on the total cost of grasp `g` that needs no collision check: the cheapest
/// path through the IK layers of all solutions (collision-free or not, edges unchecked) plus
/// w2·O2. Removing vertices and edges can only make the cheapest path dearer, so a feasible
/// grasp's total is never below it. Returns GraspScore::kInfinityCost when a waypoint has no IK
/// solution (the grasp is infeasible).
double lower_bound(const Problem& problem, EvaluationWorkspace& workspace, const frame::GridGrasp& g,
                   IkGraphSearch search = IkGraphSearch::wrapped);

/// Lower bounds on each objective of grasp `g` (GraspScore::objectives of its evaluation), from
/// the same IK graph as lower_bound(): an edge objective's (O1) is the cheapest path for it
/// alone, a vertex objective's (O3) the sum over waypoints of its least term over every vertex
/// (each turn variant at its own Jacobian, as the evaluation computes the chosen path's), a
/// position objective's (O2) its exact value. The chosen path is one of the graph's paths and
/// rounded addition is monotone, so a feasible grasp's value of every objective is at least its
/// bound. All kInfinityCost when a waypoint has no IK solution.
ObjectiveVector objective_lower_bounds(const Problem& problem, EvaluationWorkspace& workspace, const frame::GridGrasp& g);

/// The approach request (approach.hpp) of grasp `g` with `grasp_q` at waypoint 0 and
/// `release_q` at the last waypoint.
ApproachRequest approach_request(const Problem& problem, const frame::GridGrasp& g, const kinematics::Joints& grasp_q,
                                 const kinematics::Joints& release_q);

/// Plans and checks the approach and retreat of grasp `g` on its own (allocates its scratch):
/// what evaluate() plans for its report, for callers that have the path but no evaluation.
ApproachRetreat plan_approach_retreat(const Problem& problem, const frame::GridGrasp& g,
                                      const kinematics::Joints& grasp_q, const kinematics::Joints& release_q);

/// The pair that blocks each colliding waypoint of grasp `g`, whose statuses an evaluation
/// found: for every i with statuses[i] colliding, contacts[i] becomes the first failing pair of
/// waypoint i's first IK solution (single IK: its numeric solution) — the pair evaluate()'s
/// report names; the other entries are left alone. One IK solve and one configuration check per
/// colliding waypoint (single IK: the numeric chain up to the last of them).
void colliding_pairs(const Problem& problem, EvaluationWorkspace& workspace, const frame::GridGrasp& g,
                     std::span<const WaypointStatus> statuses, bool single_ik, std::span<collision::Contact> contacts);

/// Evaluates grasp `g` of the problem's grid. Fills `report` when given (slower: it also
/// records per-waypoint diagnostics and, for infeasible grasps, checks every waypoint's
/// colliding pair).
Evaluation evaluate(const Problem& problem, EvaluationWorkspace& workspace,
                    const frame::GridGrasp& g, const EvaluationOptions& options = {},
                    GraspReport* report = nullptr);

}  // namespace pipegrasp::evaluate

#include "evaluate/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/pose.hpp"
#include "evaluate/layered_path.hpp"
#include "evaluate/wrapped_path.hpp"

namespace pipegrasp::evaluate {
namespace {

collision::Phase waypoint_phase(std::size_t i) {
  return i == 0 ? collision::Phase::at_fixture : collision::Phase::carrying;
}
collision::Phase segment_phase(std::size_t i) {  // segment from waypoint i−1 to i
  return i == 1 ? collision::Phase::leaving_fixture : collision::Phase::carrying;
}

}  // namespace

bool better(const GraspScore& a, const GraspScore& b) noexcept {
  if (a.constraint_cost != b.constraint_cost) return a.constraint_cost < b.constraint_cost;
  return a.feasible() && a.total < b.total;
}

PlacedRobot place_on_carriage(const parse::CarriageSettings& carriage, const kinematics::Robot& robot,
                              const collision::Cell& cell) {
  if (!cell.rail()) return {robot, cell};
  const collision::Rail& rail = *cell.rail();
  if (!carriage.free) {
    if (carriage.locked_m == 0) return {robot, cell.with_carriage_locked_at(0)};
    collision::Cell locked = cell.with_carriage_locked_at(carriage.locked_m);
    return {robot.placed_at(locked.robot_mount()), std::move(locked)};
  }
  kinematics::LinearAxis axis;
  axis.name = rail.name;
  axis.direction = rail.direction;
  axis.limit = {rail.lower_m, rail.upper_m, rail.max_speed_m_s};
  axis.max_acceleration_m_s2 = rail.max_acceleration_m_s2;
  return {robot.on_rail(axis), cell};
}

Problem::Problem(ProblemSettings settings, const kinematics::Robot& robot, const collision::Cell& cell)
    : Problem(settings, place_on_carriage(settings.carriage, robot, cell)) {}

Problem::Problem(ProblemSettings settings, const PlacedRobot& placed)
    : settings_(std::move(settings)),
      grid_(settings_.pipe, settings_.grid.len_step_mm, settings_.grid.phi_step_deg),
      robot_(placed.robot),
      collision_(placed.robot, placed.cell, settings_.pipe,
                 collision::CollisionSettings{settings_.collision.safety_distance_m,
                                              settings_.collision.max_joint_step_rad,
                                              settings_.carriage.max_step_m,
                                              collision::MarginMethod::inflated_shapes}),
      fea_(settings_.pipe, fea::FeaSettings{settings_.fea.max_element_m,
                                            Eigen::Vector3d(0, 0, -kStandardGravity), settings_.fea.shear}) {
  std::vector<Eigen::Matrix3d> orientations;
  for (const auto& pose : settings_.trajectory) orientations.push_back(pose.linear());
  deformation_ = std::make_unique<fea::DeformationMemo>(fea_, std::move(orientations));
  for (const frame::Section& section : settings_.pipe.sections()) {
    const auto& range = robot_.gripper_pipe_range();
    section_fits_.push_back(!range || range->holds(section.outer_diameter_m) ? 1 : 0);
  }
  home_ = robot_.zero_configuration();
  for (std::size_t j = 0; j < home_.size(); ++j) {
    const auto& limit = robot_.joints()[j].limit;
    home_[j] = std::clamp(0.0, limit.lower, limit.upper);
  }
  if (robot_.rail()) {
    // Whole multiples, so that the positions are exact and the same for every order of one step.
    const auto& travel = robot_.rail()->limit;
    const double step = settings_.carriage.step_m;
    for (auto k = static_cast<long>(std::ceil(travel.lower / step)); k * step <= travel.upper; ++k) {
      if (k * step >= travel.lower) carriage_positions_.push_back(static_cast<double>(k) * step);
    }
  }
}

Problem::Problem(const parse::Order& order, const kinematics::Robot& robot, const collision::Cell& cell)
    : Problem(problem_settings(order), robot, cell) {}

struct EvaluationWorkspace::State {
  const Problem* problem;
  collision::CollisionWorkspace collision;
  collision::CollisionWorkspace approach_collision;  // never carries the pipe (approach.hpp)
  fea::DeformationWorkspace fea;
  kinematics::IkSolutions ik;
  kinematics::IkBranches ik_branches;
  std::vector<Eigen::Isometry3d> tcp;              // T_e,i
  std::vector<Eigen::Vector3d> direction;          // u_i (zero: no translation)
  // The IK graph: layer i holds waypoint i's IK solutions, vertices[layer_begin[i] + v].
  std::vector<kinematics::Joints> vertices;
  std::vector<kinematics::SolutionTurns> vertex_turns;  // which turn variant of which branch
  std::vector<int> layer_begin;
  WrappedGraph wrapped;                            // its branches, and the checks made on it
  std::vector<TurnBranch> new_branches;            // the next graph's branches, while built
  std::vector<std::size_t> new_branch_begin;       // and each layer's first among them
  std::vector<double> branch_cost;                 // per branch: Σ w_k · vertex term k
  std::vector<double> vertex_cost;                 // per vertex: its branch's (dense search)
  LazyGraph graph;                                 // the checks of the dense search
  std::vector<double> failed_at_t;                 // per layer pair: where its last edge failed
  std::vector<int> path;
  std::vector<kinematics::Joints> chosen;          // configuration per waypoint
  std::vector<std::uint8_t> good;                  // single IK: waypoint usable
  std::vector<std::uint8_t> reachable;
  // What last_detail() shows.
  std::vector<WaypointStatus> status;              // per waypoint
  std::vector<std::uint8_t> cut;                   // per segment
  bool cut_examined = false;
  bool feasible = false;
  bool approach_failed = false;
  std::size_t last_unreachable = 0;                // lower_bound: the waypoint that failed last
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // A waypoint's IK solutions solved ahead of the others (the bound tries the last unreachable
  // waypoint first), for the next solve_all_ik to take instead of solving them again.
  struct PresolvedLayer {
    std::size_t waypoint = kNone;
    std::vector<kinematics::Joints> vertices;
    std::vector<kinematics::SolutionTurns> turns;
    std::vector<TurnBranch> branches;  // instead of vertices, for the branch graph
  } presolved;
  LayeredPathWorkspace path_workspace;
  WrappedPathWorkspace wrapped_workspace;
  kinematics::Jacobian jacobian;

  explicit State(const Problem& p)
      : problem(&p), collision(p.collision_model()), approach_collision(p.collision_model()) {
    const std::size_t n = p.waypoint_count();
    tcp.resize(n);
    direction.resize(n);
    layer_begin.resize(n + 1);
    failed_at_t.assign(n, -1.0);
    path.resize(n);
    chosen.resize(n);
    good.resize(n);
    status.resize(n);
    cut.resize(n > 0 ? n - 1 : 0);
  }
  void reset_detail() {
    std::fill(status.begin(), status.end(), WaypointStatus::ok);
    std::fill(cut.begin(), cut.end(), 0);
    cut_examined = false;
    feasible = false;
    approach_failed = false;
  }
};

// What the evaluation functions see of a workspace.
struct detail::WorkspaceAccess {
  using State = EvaluationWorkspace::State;
  static State& state(EvaluationWorkspace& w) noexcept { return *w.state_; }
  static const State& state(const EvaluationWorkspace& w) noexcept { return *w.state_; }
};

EvaluationWorkspace::EvaluationWorkspace(const Problem& problem)
    : state_(std::make_unique<State>(problem)) {}
EvaluationWorkspace::~EvaluationWorkspace() = default;

EvaluationDetail last_detail(const EvaluationWorkspace& workspace) noexcept {
  const auto& s = detail::WorkspaceAccess::state(workspace);
  EvaluationDetail detail;
  if (s.feasible) detail.path = std::span<const kinematics::Joints>(s.chosen);
  detail.waypoints = std::span<const WaypointStatus>(s.status);
  if (s.cut_examined) detail.cut_segments = std::span<const std::uint8_t>(s.cut);
  detail.approach_failed = s.approach_failed;
  return detail;
}
EvaluationWorkspace::EvaluationWorkspace(EvaluationWorkspace&&) noexcept = default;

namespace {

using State = detail::WorkspaceAccess::State;

// The vertex objectives' terms of configuration q reached by travelling along u.
ObjectiveVector vertex_terms_at(State& s, const kinematics::Joints& q, const Eigen::Vector3d& u) {
  s.problem->robot().jacobian(q, s.jacobian);
  return vertex_terms(VertexInput{q, s.jacobian, u, s.problem->carriage_direction()});
}

PositionInput position_input(const fea::PositionDeformation& deformation) {
  return PositionInput{deformation.max_deform_mm, deformation.o2_mm};
}

// Σ w_k · p_k of grasp g's position.
double position_cost_of(State& s, const frame::GridGrasp& g) {
  const frame::Grasp grasp = s.problem->grid().grasp(g);
  return position_cost(s.problem->weights(),
                       position_input(s.problem->deformation_memo().get(grasp.section, grasp.len_m, s.fea)));
}

const kinematics::Joints& vertex_q(const State& s, std::size_t i, int v) {
  return s.vertices[static_cast<std::size_t>(s.layer_begin[i] + v)];
}

// The collision check of vertex v of layer i (the graph remembers it).
bool vertex_free(State& s, std::size_t i, int v, collision::Contact* contact) {
  return s.collision.configuration_free(vertex_q(s, i, v), waypoint_phase(i), contact);
}

// The collision check of the motion from vertex u of layer i − 1 to vertex v of layer i. Without
// a contact to report, the sweep first tries the state where the layer pair's last edge failed:
// the edges between two layers tend to run into the same obstacle at the same point of the
// motion.
bool edge_free(State& s, std::size_t i, int u, int v, collision::Contact* contact) {
  const auto& a = vertex_q(s, i - 1, u);
  const auto& b = vertex_q(s, i, v);
  if (contact) return s.collision.segment_free(a, b, segment_phase(i), contact);
  collision::SweepHint hint{s.failed_at_t[i], -1};
  const bool free = s.collision.segment_free(a, b, segment_phase(i), nullptr, nullptr, &hint);
  if (!free) s.failed_at_t[i] = hint.failed_at_t;
  return free;
}

// Segments that every path must cross in collision (count_cut_layers), with the first colliding
// pair checked for each when a report wants it.
template <typename Graph>
int count_cut_segments(State& s, Graph& graph, GraspReport* report, int& checked) {
  const auto& model = s.problem->collision_model();
  std::size_t contact_layer = 0;  // the layer pair first_contact belongs to; 0: none
  collision::Contact first_contact;
  auto check = [&](std::size_t i, int u, int v) {
    ++checked;
    if (!report) return edge_free(s, i, u, v, nullptr);
    collision::Contact contact;
    const bool free = edge_free(s, i, u, v, &contact);
    if (!free && contact_layer != i && contact.body >= 0) {
      first_contact = contact;
      contact_layer = i;
    }
    return free;
  };
  auto on_cut = [&](std::size_t i) {
    s.cut[i - 1] = 1;
    if (!report) return;
    std::ostringstream text;
    text << "segment " << i - 1 << "->" << i << ": "
         << (contact_layer == i ? model.describe(first_contact) : std::string("every motion collides"));
    report->cut_segments.push_back(text.str());
  };
  s.cut_examined = true;
  return count_cut_layers(graph, check, on_cut, s.reachable);
}

Evaluation infeasible(int constraint_cost, GraspReport* report) {
  Evaluation result;
  result.score.constraint_cost = constraint_cost;
  if (report) report->score = result.score;
  return result;
}

// T_e,i of every waypoint and the directions of travel u_i.
void fill_tcp_poses(State& s, const Eigen::Isometry3d& grasp_pose, GraspReport* report) {
  const auto& trajectory = s.problem->trajectory();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    s.tcp[i] = trajectory[i] * grasp_pose;
    s.direction[i] = Eigen::Vector3d::Zero();
    if (i > 0) {
      const Eigen::Vector3d travel = s.tcp[i].translation() - s.tcp[i - 1].translation();
      if (travel.norm() >= 1e-6) s.direction[i] = travel.normalized();
    }
    if (report) {
      report->waypoints[i].pipe_pose = trajectory[i];
      report->waypoints[i].tcp_pose = s.tcp[i];
    }
  }
}

// The poses, and the pipe in the gripper for the collision checks.
void fill_poses(State& s, const frame::GridGrasp& g, GraspReport* report) {
  const Problem& p = *s.problem;
  const Eigen::Isometry3d grasp_pose = frame::grasp_pose(p.pipe(), p.grid().grasp(g));
  s.collision.attach_pipe(grasp_pose.inverse(), g.section);
  fill_tcp_poses(s, grasp_pose, report);
}

Evaluation finish_feasible(State& s, const frame::GridGrasp& g, double path_cost,
                           const std::vector<kinematics::Joints>& chosen, GraspReport* report) {
  const Problem& p = *s.problem;
  const frame::Grasp grasp = p.grid().grasp(g);
  const PositionInput position = position_input(p.deformation_memo().get(grasp.section, grasp.len_m, s.fea));
  Evaluation result;
  result.score.constraint_cost = 0;
  s.feasible = true;
  ObjectiveVector& o = result.score.objectives;
  for (std::size_t i = 1; i < chosen.size(); ++i) {
    const EdgeInput edge{chosen[i - 1], chosen[i], p.carriage_m_per_rad()};
    for_each_objective_of<TermKind::edge>([&](Objective k) { o[k] += edge_term(k, edge); });
    const ObjectiveVector vertex = vertex_terms_at(s, chosen[i], s.direction[i]);
    for_each_objective_of<TermKind::vertex>([&](Objective k) { o[k] += vertex[k]; });
  }
  for_each_objective_of<TermKind::position>([&](Objective k) { o[k] = position_total(k, position); });
  result.score.total = path_cost + position_cost(p.weights(), position);
  if (report) {
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      auto& wp = report->waypoints[i];
      wp.joints = chosen[i];
      ObjectiveVector& terms = wp.terms;
      if (i > 0) {
        const EdgeInput edge{chosen[i - 1], chosen[i], p.carriage_m_per_rad()};
        for_each_objective_of<TermKind::edge>([&](Objective k) { terms[k] = edge_term(k, edge); });
        const ObjectiveVector vertex = vertex_terms_at(s, chosen[i], s.direction[i]);
        for_each_objective_of<TermKind::vertex>([&](Objective k) { terms[k] = vertex[k]; });
      }
      for_each_objective_of<TermKind::position>([&](Objective k) { terms[k] = position_term(k, position, i); });
    }
  }
  return result;
}

// 1 when the order checks approaches and the chosen path's approach or retreat fails, else 0.
// Plans them also for an unchecked order when a report wants them.
int approach_cost(State& s, const frame::GridGrasp& g, const std::vector<kinematics::Joints>& chosen,
                  GraspReport* report) {
  const bool checked = s.problem->settings().approach.checked;
  if (!checked && !report) return 0;
  ApproachRequest request = approach_request(*s.problem, g, chosen.front(), chosen.back());
  // The home moves belong to the job, not to the search: planned for the report only. On a free
  // rail they are the carriage's travel across the cell to and from the job, and count.
  const bool home_counts = checked && s.problem->robot().rail() && s.problem->robot().home();
  if (report || home_counts) request.home = s.problem->robot().home();
  ApproachRetreat planned = plan_approach_retreat(s.problem->collision_model(), s.approach_collision, s.ik, request);
  const int cost = checked && !(home_counts ? planned.job_ok() : planned.ok()) ? 1 : 0;
  s.approach_failed = cost > 0;
  if (report) {
    report->approach_planned = true;
    report->approach = std::move(planned);
  }
  return cost;
}

Evaluation evaluate_single_ik(State& s, const frame::GridGrasp& g, GraspReport* report) {
  const Problem& p = *s.problem;
  const std::size_t n = p.waypoint_count();
  const auto& model = p.collision_model();
  auto& chosen = s.chosen;
  auto& good = s.good;
  std::fill(good.begin(), good.end(), 0);
  int cost = 0;
  kinematics::Joints seed = p.home();
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = kinematics::numeric_ik(p.robot(), s.tcp[i], seed);
    WaypointReport* wp = report ? &report->waypoints[i] : nullptr;
    if (!q) {
      cost += 2;
      s.status[i] = WaypointStatus::unreachable;
      if (wp) {
        wp->status = WaypointStatus::unreachable;
        wp->reach = kinematics::reach_shortfall(p.robot(), s.tcp[i]);
      }
      continue;
    }
    seed = *q;
    chosen[i] = *q;
    if (wp) wp->ik_solutions = 1;
    collision::Contact contact;
    if (!s.collision.configuration_free(*q, waypoint_phase(i), &contact)) {
      cost += 1;
      s.status[i] = WaypointStatus::colliding;
      if (wp) {
        wp->status = WaypointStatus::colliding;
        wp->contact = model.describe(contact);
        wp->pair = contact;
      }
      continue;
    }
    if (wp) wp->free_solutions = 1;
    good[i] = 1;
  }
  s.cut_examined = true;
  for (std::size_t i = 1; i < n; ++i) {
    if (!good[i - 1] || !good[i]) continue;
    collision::Contact contact;
    if (report) ++report->edges_checked;
    if (!s.collision.segment_free(chosen[i - 1], chosen[i], segment_phase(i), &contact)) {
      cost += 1;
      s.cut[i - 1] = 1;
      if (report) {
        report->cut_segments.push_back("segment " + std::to_string(i - 1) + "->" +
                                       std::to_string(i) + ": " + model.describe(contact));
      }
    }
  }
  if (cost > 0) return infeasible(cost, report);
  if (approach_cost(s, g, chosen, report) > 0) return infeasible(1, report);
  const ObjectiveVector& w = p.weights();
  double path_cost = 0;
  for (std::size_t i = 1; i < n; ++i) {
    path_cost += edge_cost(w, EdgeInput{chosen[i - 1], chosen[i], p.carriage_m_per_rad()}) +
                 vertex_cost(w, vertex_terms_at(s, chosen[i], s.direction[i]));
  }
  Evaluation result = finish_feasible(s, g, path_cost, chosen, report);
  if (report) report->score = result.score;
  return result;
}


// Appends waypoint i's IK solutions to the IK graph: the arm's, or with a free carriage the
// arm's at each carriage position from which the TCP is within reach at all, their branches
// numbered on through the positions.
void solve_waypoint_ik(State& s, std::size_t i) {
  const Problem& p = *s.problem;
  const auto append = [&](std::uint16_t first_branch) {
    s.vertices.insert(s.vertices.end(), s.ik.q.begin(), s.ik.q.begin() + s.ik.count);
    for (int k = 0; k < s.ik.count; ++k) {
      kinematics::SolutionTurns turns = s.ik.turns[static_cast<std::size_t>(k)];
      turns.branch = static_cast<std::uint16_t>(turns.branch + first_branch);
      s.vertex_turns.push_back(turns);
    }
    return s.ik.count > 0 ? static_cast<std::uint16_t>(first_branch + s.ik.turns[static_cast<std::size_t>(s.ik.count - 1)].branch + 1)
                          : first_branch;
  };
  if (p.carriage_positions().empty()) {
    kinematics::solve_ik(p.robot(), s.tcp[i], s.ik);
    append(0);
    return;
  }
  const kinematics::Robot& robot = p.robot();
  const Eigen::Vector3d& tcp = s.tcp[i].translation();
  std::uint16_t branches = 0;
  for (const double carriage_m : p.carriage_positions()) {
    if ((tcp - robot.joint0_origin(carriage_m)).norm() > robot.reach_bound_m()) continue;
    kinematics::solve_ik(robot, s.tcp[i], s.ik, carriage_m);
    branches = append(branches);
  }
}

// Every waypoint's IK solutions as the IK graph's layers; returns 2 per waypoint without one.
// With stop_at_unreachable it stops at the first (the layers are then incomplete).
int solve_all_ik(State& s, bool stop_at_unreachable = false) {
  const std::size_t n = s.problem->waypoint_count();
  int cost = 0;
  s.vertices.clear();
  s.vertex_turns.clear();
  for (std::size_t i = 0; i < n; ++i) {
    s.layer_begin[i] = static_cast<int>(s.vertices.size());
    if (i == s.presolved.waypoint) {
      s.vertices.insert(s.vertices.end(), s.presolved.vertices.begin(), s.presolved.vertices.end());
      s.vertex_turns.insert(s.vertex_turns.end(), s.presolved.turns.begin(), s.presolved.turns.end());
    } else {
      solve_waypoint_ik(s, i);
    }
    if (s.layer_begin[i] == static_cast<int>(s.vertices.size())) {
      cost += 2;
      s.status[i] = WaypointStatus::unreachable;
      if (stop_at_unreachable) {
        s.last_unreachable = i;
        s.presolved.waypoint = State::kNone;
        return cost;
      }
    }
  }
  s.presolved.waypoint = State::kNone;
  s.layer_begin[n] = static_cast<int>(s.vertices.size());
  s.wrapped.reset(std::span<const int>(s.layer_begin.data(), n + 1), s.vertices, s.vertex_turns);
  return cost;
}

// The weighted vertex cost of every branch (0 in the first layer, where the motion has not
// begun), at its first turn variant: the variants are one pose, so one Jacobian serves them all.
// Then every vertex's, its branch's.
void compute_branch_costs(State& s) {
  const ObjectiveVector& w = s.problem->weights();
  const std::size_t n = s.problem->waypoint_count();
  const std::size_t joint_count = s.problem->robot().joint_count();
  s.branch_cost.resize(s.wrapped.branch_begin(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const TurnBranch> branches = s.wrapped.branches(i);
    for (std::size_t b = 0; b < branches.size(); ++b) {
      double cost = 0.0;
      if (i > 0) {
        // The first variant, as solve_ik lists it: every joint at its lowest turn.
        kinematics::Joints q(joint_count);
        for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) q[j] = branches[b].value[j][0];
        if (joint_count > kinematics::kArmJoints) q[kinematics::kArmJoints] = branches[b].carriage_m;
        cost = vertex_cost(w, vertex_terms_at(s, q, s.direction[i]));
      }
      s.branch_cost[s.wrapped.branch_begin(i) + b] = cost;
    }
  }
}

void compute_vertex_costs(State& s) {
  compute_branch_costs(s);
  const std::size_t n = s.problem->waypoint_count();
  s.vertex_cost.resize(s.vertices.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const TurnBranch> branches = s.wrapped.branches(i);
    for (std::size_t b = 0; b < branches.size(); ++b) {
      std::fill_n(s.vertex_cost.begin() + s.layer_begin[i] + branches[b].first, branches[b].count,
                  s.branch_cost[s.wrapped.branch_begin(i) + b]);
    }
  }
}

// shortest_wrapped_path's edge cost is w·joint_motion_term, O1's; another edge objective would
// need its own bounds there.
constexpr bool joint_motion_is_the_only_edge_objective() {
  for (const ObjectiveDefinition& d : kObjectives) {
    if (d.kind == TermKind::edge && d.objective != Objective::joint_motion) return false;
  }
  return true;
}
static_assert(joint_motion_is_the_only_edge_objective());

// The first search of a lazy search leaves out the vertices no cheapest path can reach (the same
// cost and path); after a failed check the next one then starts again from layer 1, over every
// vertex, and those after it only where something changed.
double wrapped_search(State& s, std::span<int> path, std::size_t first_layer) {
  if (first_layer == 0) {
    return shortest_wrapped_path_bounded(s.wrapped, s.branch_cost, s.problem->weights()[Objective::joint_motion],
                                         s.wrapped_workspace, path, s.problem->carriage_m_per_rad());
  }
  return shortest_wrapped_path(s.wrapped, s.branch_cost, s.problem->weights()[Objective::joint_motion],
                               s.wrapped_workspace, path, first_layer, s.problem->carriage_m_per_rad());
}

// Vertex and edge costs of the IK graph held in s.vertices / s.layer_begin / s.vertex_cost.
struct PathCosts {
  const State& s;
  const ObjectiveVector& w;
  double vertex(int i, int v) const {
    return s.vertex_cost[static_cast<std::size_t>(s.layer_begin[static_cast<std::size_t>(i)] + v)];
  }
  double edge(int i, int u, int v) const {
    const auto ui = static_cast<std::size_t>(i);
    return edge_cost(w, EdgeInput{s.vertices[static_cast<std::size_t>(s.layer_begin[ui - 1] + u)],
                                  s.vertices[static_cast<std::size_t>(s.layer_begin[ui] + v)],
                                  s.problem->carriage_m_per_rad()});
  }
};

// The IK graph's lazy search, from the IK solutions onwards, with the checks remembered in
// `graph` (WrappedGraph: shared by turn variants; LazyGraph: each variant on its own) and
// search(path, first_layer) as lazy_search takes it. `cost`: Cost(C) so far (unreachable
// waypoints).
template <typename Graph, typename Search>
Evaluation search_ik_graph(State& s, Graph& graph, Search&& search, const frame::GridGrasp& g,
                           const EvaluationOptions& options, int cost, GraspReport* report) {
  const Problem& problem = *s.problem;
  const std::size_t n = problem.waypoint_count();
  const auto& model = problem.collision_model();
  // The IK graph holds every solution; a vertex's collision check waits until a candidate
  // path runs through it. Eagerly, all at once, only when an unreachable waypoint has already
  // made the grasp infeasible (Cost(C) then needs just whether each other waypoint has a free
  // solution) or when a report wants every count.
  auto vertex_check = [&](std::size_t i, int v) { return vertex_free(s, i, v, nullptr); };
  if (cost > 0 && options.feasibility_only && !report) return infeasible(cost, report);
  if (cost > 0 || report) {
    for (std::size_t i = 0; i < n; ++i) {
      int free = 0;
      collision::Contact first_contact;
      for (int v = 0; v < graph.width(i); ++v) {
        // The pair named is the first solution's (colliding_pairs finds the same one).
        const bool passes = graph.vertex_passes(
            i, v, [&](std::size_t, int) { return vertex_free(s, i, v, v == 0 ? &first_contact : nullptr); });
        if (passes) {
          ++free;
          if (!report) break;
        }
      }
      if (graph.width(i) > 0 && free == 0) {
        cost += 1;
        s.status[i] = WaypointStatus::colliding;
      }
      if (report && graph.width(i) > 0) {
        report->waypoints[i].free_solutions = free;
        if (free == 0) {
          report->waypoints[i].status = WaypointStatus::colliding;
          report->waypoints[i].contact = model.describe(first_contact);
          report->waypoints[i].pair = first_contact;
        }
      }
    }
    if (cost > 0) return infeasible(cost, report);
  }

  if (options.check_vertices_first) {
    for (std::size_t i = 0; i < n; ++i) {
      bool any = false;
      for (int v = 0; v < graph.width(i); ++v) any = graph.vertex_passes(i, v, vertex_check) || any;
      if (!any && options.feasibility_only && !report) return infeasible(1, report);
    }
  }
  compute_vertex_costs(s);
  std::fill(s.failed_at_t.begin(), s.failed_at_t.end(), -1.0);

  // Every search's cost is a lower bound on the total, so the cutoff may end the evaluation
  // after any of them.
  const bool has_cutoff = options.cutoff < GraspScore::kInfinityCost;
  const double position_part = has_cutoff ? position_cost_of(s, g) : 0.0;
  int checked = 0;
  auto edge_check = [&](std::size_t i, int u, int v) {
    ++checked;
    return edge_free(s, i, u, v, nullptr);
  };
  auto stop = [&](double path_cost) { return has_cutoff && !(path_cost + position_part < options.cutoff); };
  bool stopped = false;
  const double path_cost = lazy_search(graph, search, vertex_check, edge_check, stop, s.path, &stopped);
  if (stopped) {
    Evaluation result;
    result.score.bounded = true;
    result.score.total = path_cost + position_part;
    return result;
  }
  if (path_cost == kInfinity && options.feasibility_only && !report) return infeasible(1, report);
  if (path_cost == kInfinity && !report) {
    // No path is left: Cost(C) as for an eager check (a waypoint counts once it is known to
    // have a free solution), then, if every waypoint has one, every vertex for the cut count.
    for (std::size_t i = 0; i < n; ++i) {
      bool any = false;
      for (int v = 0; v < graph.width(i) && !any; ++v) any = graph.vertex_passes(i, v, vertex_check);
      if (!any) {
        cost += 1;
        s.status[i] = WaypointStatus::colliding;
      }
    }
    if (cost > 0) return infeasible(cost, report);
    for (std::size_t i = 0; i < n; ++i) {
      for (int v = 0; v < graph.width(i); ++v) graph.vertex_passes(i, v, vertex_check);
    }
  }
  if (report) report->edges_checked = checked;
  if (path_cost == kInfinity) {
    const int cuts = count_cut_segments(s, graph, report, checked);
    if (report) report->edges_checked = checked;
    return infeasible(cuts, report);
  }
  for (std::size_t i = 0; i < n; ++i) {
    s.chosen[i] = s.vertices[static_cast<std::size_t>(s.layer_begin[i] + s.path[i])];
  }
  if (approach_cost(s, g, s.chosen, report) > 0) return infeasible(1, report);
  Evaluation result = finish_feasible(s, g, path_cost, s.chosen, report);
  if (report) report->score = result.score;
  return result;
}

// The IK graph of every solution of grasp g, for a bound; false when the gripper does not fit
// or a waypoint is out of reach. Most of a grid is out of reach, and neighbouring grasps mostly
// fail at the same waypoint: the one that failed last is tried first, with only its own pose
// computed, and the first failure ends the bound. A bound checks no collisions, so the pipe is
// not attached to the gripper.
bool solve_ik_graph_for_bound(State& s, const frame::GridGrasp& g) {
  const Problem& problem = *s.problem;
  if (!problem.gripper_fits(g.section)) return false;
  const Eigen::Isometry3d grasp_pose = frame::grasp_pose(problem.pipe(), problem.grid().grasp(g));
  const std::size_t first = s.last_unreachable;
  s.tcp[first] = problem.trajectory()[first] * grasp_pose;
  s.vertices.clear();
  s.vertex_turns.clear();
  solve_waypoint_ik(s, first);
  if (s.vertices.empty()) return false;
  fill_tcp_poses(s, grasp_pose, nullptr);
  s.presolved.vertices.swap(s.vertices);
  s.presolved.turns.swap(s.vertex_turns);
  s.presolved.waypoint = first;
  return solve_all_ik(s, true) == 0;
}

// Appends the branches of solve_ik_branches(…, carriage_m) at waypoint i to the graph being
// built (s.new_branches), with one SolutionTurns per variant in solve_ik's order: the graph
// WrappedGraph::reset would find in solve_ik's list. False when solve_ik would have truncated it.
bool append_branches(State& s, std::size_t i, double carriage_m) {
  const Problem& p = *s.problem;
  kinematics::solve_ik_branches(p.robot(), s.tcp[i], s.ik_branches, carriage_m);
  if (s.ik_branches.truncated) return false;
  for (int b = 0; b < s.ik_branches.count; ++b) {
    const kinematics::IkBranch& from = s.ik_branches.branch[static_cast<std::size_t>(b)];
    TurnBranch& to = s.new_branches.emplace_back();
    kinematics::SolutionTurns turns;
    turns.branch = static_cast<std::uint16_t>(s.new_branches.size() - 1 - s.new_branch_begin[i]);
    to.first = static_cast<int>(s.vertex_turns.size()) - s.layer_begin[i];
    to.count = from.count;
    to.carriage_m = s.ik_branches.on_rail ? carriage_m : 0.0;
    int stride = 1;
    for (std::size_t j = kinematics::kArmJoints; j-- > 0;) {
      to.turns[j] = from.turns[j];
      to.stride[j] = stride;
      stride *= from.turns[j];
      std::copy_n(from.value[j].begin(), from.turns[j], to.value[j].begin());
    }
    // The variants' turns as solve_ik counts them, the last joint fastest: a block per joint,
    // the block of the joints after it repeated once per further turn.
    const std::size_t first = s.vertex_turns.size();
    s.vertex_turns.resize(first + static_cast<std::size_t>(from.count));
    kinematics::SolutionTurns* out = s.vertex_turns.data() + first;
    out[0] = turns;
    std::size_t block = 1;
    for (std::size_t j = kinematics::kArmJoints; j-- > 0;) {
      for (int t = 1; t < from.turns[j]; ++t) {
        kinematics::SolutionTurns* copy = out + static_cast<std::size_t>(t) * block;
        for (std::size_t k = 0; k < block; ++k) {  // blocks of a few entries: no memmove call
          copy[k] = out[k];
          copy[k].turn[j] = static_cast<std::uint8_t>(t);
        }
      }
      block *= static_cast<std::size_t>(from.turns[j]);
    }
  }
  return true;
}

// not_built: solve_ik would have truncated a list, so the graph needs every solution written out.
enum class BranchGraph { built, unreachable, not_built };

// solve_ik_graph_for_bound's graph for the wrapped search, built from the IK's branches without
// writing out their turn variants' values (on the UR10e 256 per waypoint, most of what the bound
// spent), the first-tried waypoint solved once as there. s.vertices stays empty: the graph's
// vertices are known by their turns alone.
BranchGraph solve_branch_graph_for_bound(State& s, const frame::GridGrasp& g) {
  const Problem& p = *s.problem;
  if (!p.gripper_fits(g.section)) return BranchGraph::unreachable;
  const std::size_t n = p.waypoint_count();
  const kinematics::Robot& robot = p.robot();
  auto solve = [&](std::size_t i) {
    s.layer_begin[i] = static_cast<int>(s.vertex_turns.size());
    s.new_branch_begin[i] = s.new_branches.size();
    if (p.carriage_positions().empty()) return append_branches(s, i, 0.0);
    const Eigen::Vector3d& tcp = s.tcp[i].translation();
    for (const double carriage_m : p.carriage_positions()) {
      if ((tcp - robot.joint0_origin(carriage_m)).norm() > robot.reach_bound_m()) continue;
      if (!append_branches(s, i, carriage_m)) return false;
    }
    return true;
  };
  const Eigen::Isometry3d grasp_pose = frame::grasp_pose(p.pipe(), p.grid().grasp(g));
  const std::size_t first = s.last_unreachable;
  s.tcp[first] = p.trajectory()[first] * grasp_pose;
  s.vertices.clear();
  s.vertex_turns.clear();
  s.new_branches.clear();
  s.new_branch_begin.assign(n + 1, 0);
  if (!solve(first)) return BranchGraph::not_built;
  if (s.vertex_turns.empty()) return BranchGraph::unreachable;
  fill_tcp_poses(s, grasp_pose, nullptr);
  // A layer's branches and turns are numbered within the layer: it moves to its place as it is.
  s.presolved.branches.swap(s.new_branches);
  s.presolved.turns.swap(s.vertex_turns);
  s.new_branches.clear();
  s.vertex_turns.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i == first) {
      s.layer_begin[i] = static_cast<int>(s.vertex_turns.size());
      s.new_branch_begin[i] = s.new_branches.size();
      s.vertex_turns.insert(s.vertex_turns.end(), s.presolved.turns.begin(), s.presolved.turns.end());
      s.new_branches.insert(s.new_branches.end(), s.presolved.branches.begin(), s.presolved.branches.end());
      continue;
    }
    if (!solve(i)) return BranchGraph::not_built;
    if (s.layer_begin[i] == static_cast<int>(s.vertex_turns.size())) {
      s.status[i] = WaypointStatus::unreachable;
      s.last_unreachable = i;
      return BranchGraph::unreachable;
    }
  }
  s.layer_begin[n] = static_cast<int>(s.vertex_turns.size());
  s.new_branch_begin[n] = s.new_branches.size();
  s.wrapped.reset(std::span<const int>(s.layer_begin.data(), n + 1), s.vertex_turns, s.new_branches, s.new_branch_begin);
  return BranchGraph::built;
}

}  // namespace

double lower_bound(const Problem& problem, EvaluationWorkspace& workspace, const frame::GridGrasp& g,
                   IkGraphSearch search) {
  State& s = detail::WorkspaceAccess::state(workspace);
  const std::size_t n = problem.waypoint_count();
  // The wrapped search's graph from the IK's branches unless solve_ik would truncate a list;
  // otherwise, and for the dense search, from every solution written out.
  const BranchGraph graph = search == IkGraphSearch::wrapped ? solve_branch_graph_for_bound(s, g) : BranchGraph::not_built;
  if (graph == BranchGraph::unreachable) return GraspScore::kInfinityCost;
  if (graph == BranchGraph::not_built && !solve_ik_graph_for_bound(s, g)) return GraspScore::kInfinityCost;
  double path = 0;
  if (search == IkGraphSearch::wrapped) {
    compute_branch_costs(s);
    path = shortest_wrapped_path_bounded(s.wrapped, s.branch_cost, problem.weights()[Objective::joint_motion],
                                         s.wrapped_workspace, s.path, problem.carriage_m_per_rad());
  } else {
    compute_vertex_costs(s);
    const PathCosts costs{s, problem.weights()};
    path = shortest_layered_path(
        std::span<const int>(s.layer_begin.data(), n + 1), [&](int i, int v) { return costs.vertex(i, v); },
        [&](int i, int u, int v) { return costs.edge(i, u, v); }, [](int, int, int) { return true; },
        s.path_workspace, s.path);
  }
  return path + position_cost_of(s, g);
}

ObjectiveVector objective_lower_bounds(const Problem& problem, EvaluationWorkspace& workspace,
                                      const frame::GridGrasp& g) {
  State& s = detail::WorkspaceAccess::state(workspace);
  const std::size_t n = problem.waypoint_count();
  ObjectiveVector bounds;
  bounds.value.fill(GraspScore::kInfinityCost);
  if (!solve_ik_graph_for_bound(s, g)) return bounds;
  // O1 alone: no vertex costs, weight 1 (exact: 1·x = x). Every path's left-to-right sum, as
  // finish_feasible adds it, is at least the forward pass's minimum.
  s.branch_cost.assign(s.wrapped.branch_begin(n), 0.0);
  bounds[Objective::joint_motion] =
      shortest_wrapped_path_bounded(s.wrapped, s.branch_cost, 1.0, s.wrapped_workspace, s.path, problem.carriage_m_per_rad());
  // Vertex terms are separable along a path: the least per layer, summed in waypoint order.
  for_each_objective_of<TermKind::vertex>([&](Objective k) { bounds[k] = 0; });
  for (std::size_t i = 1; i < n; ++i) {
    ObjectiveVector least;
    least.value.fill(std::numeric_limits<double>::infinity());
    for (int v = 0; v < s.layer_begin[i + 1] - s.layer_begin[i]; ++v) {
      const ObjectiveVector terms = vertex_terms_at(s, vertex_q(s, i, v), s.direction[i]);
      for_each_objective_of<TermKind::vertex>([&](Objective k) { least[k] = std::min(least[k], terms[k]); });
    }
    for_each_objective_of<TermKind::vertex>([&](Objective k) { bounds[k] += least[k]; });
  }
  const frame::Grasp grasp = problem.grid().grasp(g);
  const PositionInput position = position_input(problem.deformation_memo().get(grasp.section, grasp.len_m, s.fea));
  for_each_objective_of<TermKind::position>([&](Objective k) { bounds[k] = position_total(k, position); });
  return bounds;
}

Evaluation evaluate(const Problem& problem, EvaluationWorkspace& workspace,
                    const frame::GridGrasp& g, const EvaluationOptions& options,
                    GraspReport* report) {
  State& s = detail::WorkspaceAccess::state(workspace);
  const std::size_t n = problem.waypoint_count();
  if (report) {
    *report = GraspReport{};
    report->waypoints.resize(n);
  }
  s.reset_detail();
  fill_poses(s, g, report);
  if (!problem.gripper_fits(g.section)) {
    if (report) {
      const auto& range = *problem.robot().gripper_pipe_range();
      std::ostringstream text;
      text << "section " << problem.pipe().section(g.section).id << " is "
           << problem.pipe().section(g.section).outer_diameter_m * 1000.0 << " mm OD; the gripper closes on "
           << range.min_od_m * 1000.0 << " to " << range.max_od_m * 1000.0 << " mm";
      report->grasp_failure = text.str();
    }
    return infeasible(2 * static_cast<int>(n), report);
  }
  if (options.single_ik) return evaluate_single_ik(s, g, report);

  // Reachability of every waypoint first: IK is cheap next to collision checks, and an
  // unreachable waypoint settles feasibility before any of them.
  int cost = solve_all_ik(s);
  if (report) {
    for (std::size_t i = 0; i < n; ++i) {
      report->waypoints[i].ik_solutions = s.layer_begin[i + 1] - s.layer_begin[i];
      if (report->waypoints[i].ik_solutions == 0) {
        report->waypoints[i].status = WaypointStatus::unreachable;
        report->waypoints[i].reach = kinematics::reach_shortfall(problem.robot(), s.tcp[i]);
      }
    }
  }

  const std::span<const int> layers(s.layer_begin.data(), n + 1);
  if (options.search == IkGraphSearch::wrapped) {
    auto search = [&](std::span<int> path, std::size_t first_layer) { return wrapped_search(s, path, first_layer); };
    return search_ik_graph(s, s.wrapped, search, g, options, cost, report);
  }
  s.graph.reset(layers);
  const PathCosts costs{s, problem.weights()};
  auto search = [&](std::span<int> path, std::size_t) {
    return shortest_layered_path(
        layers, [&](int i, int v) { return costs.vertex(i, v); }, [&](int i, int u, int v) { return costs.edge(i, u, v); },
        [&](int i, int u, int v) { return s.graph.usable(static_cast<std::size_t>(i), u, v); }, s.path_workspace, path);
  };
  return search_ik_graph(s, s.graph, search, g, options, cost, report);
}

void colliding_pairs(const Problem& problem, EvaluationWorkspace& workspace, const frame::GridGrasp& g,
                     std::span<const WaypointStatus> statuses, bool single_ik, std::span<collision::Contact> contacts) {
  State& s = detail::WorkspaceAccess::state(workspace);
  const auto last = std::find(statuses.rbegin(), statuses.rend(), WaypointStatus::colliding);
  if (last == statuses.rend()) return;
  const std::size_t end = static_cast<std::size_t>(statuses.rend() - last);  // one past the last colliding
  fill_poses(s, g, nullptr);
  kinematics::Joints seed = problem.home();
  for (std::size_t i = 0; i < end; ++i) {
    const bool colliding = statuses[i] == WaypointStatus::colliding;
    if (single_ik) {
      // The numeric chain as evaluate_single_ik follows it: each solution seeds the next.
      const auto q = kinematics::numeric_ik(problem.robot(), s.tcp[i], seed);
      if (!q) continue;
      seed = *q;
      if (colliding) s.collision.configuration_free(*q, waypoint_phase(i), &contacts[i]);
    } else if (colliding) {
      kinematics::solve_ik(problem.robot(), s.tcp[i], s.ik);
      if (s.ik.count > 0) s.collision.configuration_free(s.ik.q[0], waypoint_phase(i), &contacts[i]);
    }
  }
}

ApproachRequest approach_request(const Problem& problem, const frame::GridGrasp& g, const kinematics::Joints& grasp_q,
                                 const kinematics::Joints& release_q) {
  const Eigen::Isometry3d grasp_pose = frame::grasp_pose(problem.pipe(), problem.grid().grasp(g));
  ApproachRequest request;
  request.grasp_tcp = problem.trajectory().front() * grasp_pose;
  request.release_tcp = problem.trajectory().back() * grasp_pose;
  request.grasp_q = grasp_q;
  request.release_q = release_q;
  request.distance_m = problem.settings().approach.distance_m;
  request.tcp_T_pipe = grasp_pose.inverse();
  request.grasped_section = g.section;
  return request;
}

ApproachRetreat plan_approach_retreat(const Problem& problem, const frame::GridGrasp& g,
                                      const kinematics::Joints& grasp_q, const kinematics::Joints& release_q) {
  collision::CollisionWorkspace collision(problem.collision_model());
  auto ik = std::make_unique<kinematics::IkSolutions>();
  ApproachRequest request = approach_request(problem, g, grasp_q, release_q);
  request.home = problem.robot().home();
  return plan_approach_retreat(problem.collision_model(), collision, *ik, request);
}

}  // namespace pipegrasp::evaluate

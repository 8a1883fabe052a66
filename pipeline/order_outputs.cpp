#include "order_outputs.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "core/input_error.hpp"
#include "export/program.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

exporter::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Roll, pitch, yaw (deg) of R = Rz(yaw)·Ry(pitch)·Rx(roll), the orders' rpy_deg.
exporter::Vec3 rpy_deg(const Eigen::Matrix3d& r) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  return {std::atan2(r(2, 1), r(2, 2)) * kDeg, std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2))) * kDeg,
          std::atan2(r(1, 0), r(0, 0)) * kDeg};
}

SourceLocation order_location(const OrderContext& context) { return {context.order.file.string()}; }

// 3 × 4 row-major [R | p] of a pose.
std::array<double, 12> pose12(const Eigen::Isometry3d& pose) {
  std::array<double, 12> out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) out[static_cast<std::size_t>(4 * r + c)] = pose.matrix()(r, c);
  }
  return out;
}

exporter::ReportSolid solid(const std::string& name, const std::string& group, const kinematics::CollisionPrimitive& p) {
  using Shape = kinematics::CollisionPrimitive::Shape;
  exporter::ReportSolid out;
  out.name = name;
  out.group = group;
  switch (p.shape) {
    case Shape::box: out.shape = exporter::ReportSolid::Shape::box; out.size = vec3(p.box_size); break;
    case Shape::cylinder: out.shape = exporter::ReportSolid::Shape::cylinder; out.size = {p.radius, p.length, 0}; break;
    case Shape::sphere: out.shape = exporter::ReportSolid::Shape::sphere; out.size = {p.radius, 0, 0}; break;
  }
  return out;
}

std::optional<std::string> read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The 3D view: the cell, and the robot, the gripper and the pipe at every frame of the job (or,
// without a job, at every waypoint).
exporter::ReportScene report_scene(const OrderContext& context, const evaluate::GraspReport& report) {
  const evaluate::Problem& problem = *context.problem;
  const kinematics::Robot& robot = problem.robot();
  const auto& trajectory = problem.trajectory();
  exporter::ReportScene scene;
  const std::filesystem::path three = PIPEGRASP_THREE_JS_DIR;
  const auto three_js = read_text(three / "three.min.js");
  const auto controls = read_text(three / "examples/js/controls/OrbitControls.js");
  if (!three_js || !controls) {
    scene.unavailable = "three.js was not found in " + three.string() + " (Debian's libjs-three)";
    return scene;
  }
  scene.three_js = *three_js;
  scene.orbit_controls_js = *controls;

  // Each frame: a configuration and the pipe's pose.
  struct Frame {
    std::string label;
    kinematics::Joints q;
    Eigen::Isometry3d pipe;
  };
  std::vector<Frame> frames;
  const bool feasible = report.score.feasible();
  if (feasible && job_refusal(report).empty()) {
    std::vector<kinematics::Joints> path;
    for (const auto& wp : report.waypoints) path.push_back(wp.joints);
    const exporter::Motion motion = job_motion(context, path, report.approach, "export");
    std::size_t waypoint = 0;
    for (std::size_t k = 0; k < motion.moves.size(); ++k) {
      const exporter::Move& move = motion.moves[k];
      if (move.kind == exporter::MoveKind::carry || move.kind == exporter::MoveKind::release) ++waypoint;
      frames.push_back({std::to_string(k) + ": " + std::string(exporter::to_string(move.kind)) +
                            (move.kind == exporter::MoveKind::carry ? " to waypoint " + std::to_string(waypoint) : ""),
                        move.q, trajectory[std::min(waypoint, trajectory.size() - 1)]});
    }
  } else {
    const kinematics::Joints rest = robot.home().value_or(robot.zero_configuration());
    for (std::size_t i = 0; i < trajectory.size(); ++i) {
      frames.push_back({"waypoint " + std::to_string(i) + (feasible ? "" : " (no robot path: the robot stands at rest)"),
                        feasible ? report.waypoints[i].joints : rest, trajectory[i]});
    }
  }
  for (const Frame& f : frames) scene.frames.push_back(f.label);

  // A primitive obstacle as a solid (meshes are not drawn: the view has primitives only).
  auto obstacle_solid = [](const collision::Obstacle& o, const char* group) -> std::optional<exporter::ReportSolid> {
    exporter::ReportSolid s;
    s.name = o.name;
    s.group = group;
    switch (o.shape) {
      case collision::Obstacle::Shape::box: s.shape = exporter::ReportSolid::Shape::box; s.size = vec3(o.box_size); break;
      case collision::Obstacle::Shape::cylinder: s.shape = exporter::ReportSolid::Shape::cylinder; s.size = {o.radius, o.length, 0}; break;
      case collision::Obstacle::Shape::sphere: s.shape = exporter::ReportSolid::Shape::sphere; s.size = {o.radius, 0, 0}; break;
      case collision::Obstacle::Shape::mesh: return std::nullopt;
    }
    return s;
  };
  for (const collision::Obstacle& o : problem.collision_model().cell().obstacles()) {
    auto s = obstacle_solid(o, "cell");
    if (!s) continue;
    s->poses.push_back(pose12(o.world_pose));
    scene.solids.push_back(std::move(*s));
  }
  // A free carriage travels with the robot (a locked one is among the cell's obstacles).
  const auto& rail = problem.collision_model().cell().rail();
  const std::size_t first_carriage = scene.solids.size();
  if (robot.rail() && rail) {
    for (const collision::Obstacle& part : rail->carriage) {
      if (auto s = obstacle_solid(part, "robot")) scene.solids.push_back(std::move(*s));
    }
  }
  const std::size_t carriage_count = scene.solids.size() - first_carriage;
  std::vector<Eigen::Isometry3d> links(robot.links().size());
  const std::size_t first_robot = scene.solids.size();
  for (const auto& link : robot.links()) {
    for (const auto& p : link.collision) scene.solids.push_back(solid(p.name, "robot", p));
  }
  for (const auto& p : robot.gripper_collision()) scene.solids.push_back(solid(p.name, "gripper", p));
  const frame::PipeFrame& pipe = problem.pipe();
  const std::size_t first_pipe = scene.solids.size();
  for (const auto& section : pipe.sections()) {
    kinematics::CollisionPrimitive tube;
    tube.shape = kinematics::CollisionPrimitive::Shape::cylinder;
    tube.radius = section.outer_diameter_m / 2;
    tube.length = section.length_m;
    scene.solids.push_back(solid("pipe " + section.id, "pipe", tube));
  }
  for (const Frame& f : frames) {
    for (std::size_t c = 0; c < carriage_count; ++c) {
      scene.solids[first_carriage + c].poses.push_back(
          pose12(rail->offset(f.q[kinematics::kArmJoints]) * rail->carriage[c].world_pose));
    }
    robot.link_poses(f.q, links);
    std::size_t k = first_robot;
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (const auto& p : robot.links()[l].collision) scene.solids[k++].poses.push_back(pose12(links[l] * p.pose));
    }
    const Eigen::Isometry3d flange = robot.flange_pose(f.q);
    for (const auto& p : robot.gripper_collision()) scene.solids[k++].poses.push_back(pose12(flange * p.pose));
    for (std::size_t i = 0; i < pipe.sections().size(); ++i) {
      const frame::Section& section = pipe.sections()[i];
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translation() = pipe.point_on(static_cast<int>(i), section.length_m / 2);
      local.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), section.direction).toRotationMatrix();
      scene.solids[first_pipe + i].poses.push_back(pose12(f.pipe * local));
    }
  }
  return scene;
}

}  // namespace

exporter::Motion job_motion(const OrderContext& context, const std::vector<kinematics::Joints>& path,
                            const evaluate::ApproachRetreat& planned, const std::string& field) {
  if (!planned.job_ok()) {
    throw InputError(order_location(context), field,
                     "no robot program: nothing that fails its approach, retreat or home check is exported: " +
                         planned.job_failure());
  }
  exporter::MotionPlan plan;
  if (planned.from_home) plan.home = planned.from_home->q.front();
  plan.pre_grasp = planned.approach.q.front();
  plan.approach.assign(planned.approach.q.begin() + 1, planned.approach.q.end() - 1);
  plan.path = path;
  if (planned.retreat.q.size() > 1) {
    plan.retreat.assign(planned.retreat.q.begin() + 1, planned.retreat.q.end());
  } else {
    plan.retreat = {path.back()};  // approach.distance_mm = 0: the job ends at the release
  }
  try {
    return exporter::build_motion(context.problem->robot(), plan);
  } catch (const exporter::ExportError& e) {
    throw InputError(order_location(context), field, e.what());
  }
}

exporter::ProgramInfo program_info(const OrderContext& context, const frame::GridGrasp& g,
                                   const std::string& input_hash) {
  const evaluate::Problem& problem = *context.problem;
  exporter::ProgramInfo info;
  info.order_id = context.order.id;
  info.pipegrasp_version = PIPEGRASP_VERSION;
  info.input_hash = input_hash;
  info.payload_mass_kg = problem.pipe().total_mass_kg();
  if (context.cell->rail() && !context.order.carriage.free)
    info.locked_carriage = exporter::ProgramInfo::LockedCarriage{context.cell->rail()->name, context.order.carriage.locked_m};
  const Eigen::Isometry3d pipe_T_tcp = frame::grasp_pose(problem.pipe(), problem.grid().grasp(g));
  info.payload_cog_tcp_m = pipe_T_tcp.inverse() * problem.pipe().centre_of_mass_m();
  return info;
}

exporter::ReportData report_data(const OrderContext& context, const frame::GridGrasp& g,
                                 const evaluate::GraspReport& report, const nlohmann::ordered_json& result,
                                 const std::vector<std::string>& program_files) {
  const evaluate::Problem& problem = *context.problem;
  const auto& score = report.score;
  exporter::ReportData d;
  d.order_id = context.order.id;
  d.robot = problem.robot().name();
  d.status = result.value("status", std::string(score.feasible() ? "best_found" : "infeasible"));
  d.algorithm = result.value("algorithm", std::string("evaluate"));
  d.certified = result.value("certified", false);
  d.grasp_label = problem.grid().label(problem.pipe(), g);
  d.constraint_cost = score.constraint_cost;
  if (score.feasible()) d.total = score.total;
  for (const evaluate::ObjectiveDefinition& objective : evaluate::kObjectives) {
    d.objectives.push_back({std::string(objective.weight_key), std::string(objective.symbol),
                            std::string(objective.title), std::string(objective.unit),
                            score.objectives[objective.objective], problem.weights()[objective.objective],
                            !objective.waypoint_key.empty()});
  }
  d.evaluations = result.value("evaluations", std::uint64_t{0});
  for (const auto& wp : report.waypoints) {
    exporter::ReportWaypoint w;
    w.status = waypoint_status_name(wp.status);
    w.contact = wp.contact;
    w.ik_solutions = wp.ik_solutions;
    w.free_solutions = wp.free_solutions;
    w.pipe_position_m = vec3(wp.pipe_pose.translation());
    w.pipe_rpy_deg = rpy_deg(wp.pipe_pose.linear());
    w.tcp_position_m = vec3(wp.tcp_pose.translation());
    w.tcp_from_base_m = (wp.tcp_pose.translation() - problem.robot().world_T_base().translation()).norm();
    if (wp.status == evaluate::WaypointStatus::unreachable) w.reach = reach_phrase(reach_json(problem, wp.reach));
    if (score.feasible()) {
      w.joints_rad = std::vector<double>(wp.joints.begin(), wp.joints.begin() + kinematics::kArmJoints);
      w.objective_values.assign(wp.terms.value.begin(), wp.terms.value.end());
      if (problem.robot().rail()) w.carriage_mm = wp.joints[kinematics::kArmJoints] * 1000.0;
    }
    if (!problem.robot().rail() && context.cell->rail()) w.carriage_mm = context.order.carriage.locked_m * 1000.0;
    d.waypoints.push_back(std::move(w));
  }
  d.cut_segments = report.cut_segments;
  d.grasp_failure = report.grasp_failure;
  d.approach_checked = problem.settings().approach.checked;
  d.approach_distance_mm = problem.settings().approach.distance_m * 1000.0;
  d.approach_status = !report.approach_planned ? "not_planned" : report.approach.ok() ? "ok" : "failed";
  if (report.approach_planned) d.approach_failure = report.approach.failure();
  if (result.contains("blocking")) {
    const auto& b = result["blocking"];
    exporter::ReportBlocking blocking;
    blocking.grasps = b["grasps"].get<std::uint64_t>();
    blocking.infeasible = b["infeasible"].get<std::uint64_t>();
    blocking.gripper_cannot_hold = b["gripper_cannot_hold"].get<std::uint64_t>();
    blocking.approach_failed = b["approach_failed"].get<std::uint64_t>();
    for (const auto& w : b["waypoints"]) {
      blocking.waypoints.push_back({w["unreachable"].get<std::uint64_t>(), w["colliding"].get<std::uint64_t>()});
    }
    for (const auto& c : b["segments_cut"]) {
      blocking.segments_cut.push_back({c["segment"].get<std::string>(), c["grasps"].get<std::uint64_t>()});
    }
    for (const auto& c : b["pairs"]) blocking.pairs.push_back({c["pair"].get<std::string>(), c["grasps"].get<std::uint64_t>()});
    blocking.pairs_total = b["pairs_total"].get<std::uint64_t>();
    if (!b["nearest_miss"].is_null()) {
      const auto& miss = b["nearest_miss"];
      blocking.nearest_miss = miss["grasp"].get<std::string>();
      blocking.nearest_miss_cost = miss["constraint_cost"].get<int>();
      for (const auto& v : miss["violations"]) blocking.nearest_miss_violations.push_back(violation_sentence(v));
    }
    d.blocking = std::move(blocking);
  }
  if (result.contains("trace")) {
    for (const auto& point : result["trace"]) {
      exporter::ReportTracePoint t;
      t.evaluations = point["evaluations"].get<std::uint64_t>();
      t.constraint_cost = point["constraint_cost"].get<int>();
      if (!point["total"].is_null()) t.total = point["total"].get<double>();
      d.trace.push_back(t);
    }
  }
  if (result.contains("pareto")) {
    const auto& pareto = result["pareto"];
    d.pareto_reachable = pareto["reachable"].get<std::uint64_t>();
    d.pareto_front.emplace();
    for (const auto& point : pareto["front"]) {
      std::vector<double> values;
      for (const evaluate::ObjectiveDefinition& objective : evaluate::kObjectives) {
        values.push_back(point[std::string(objective.value_key)].get<double>());
      }
      d.pareto_front->push_back(std::move(values));
    }
  }

  // The pipe drawing: geometry, grasp and approach in the pipe frame.
  const frame::PipeFrame& pipe = problem.pipe();
  for (const auto& s : pipe.sections()) {
    d.pipe.sections.push_back({s.id, vec3(pipe.nodes()[static_cast<std::size_t>(s.from)].position),
                               vec3(pipe.nodes()[static_cast<std::size_t>(s.to)].position), s.outer_diameter_m});
  }
  const frame::Grasp grasp = problem.grid().grasp(g);
  const Eigen::Isometry3d grasp_pose = frame::grasp_pose(pipe, grasp);
  d.pipe.grasp_point = vec3(grasp_pose.translation());
  d.pipe.approach = vec3(grasp_pose.linear().col(2));
  // The sag is drawn for the waypoint that deforms most (waypoint 0 rests on the fixture).
  if (problem.waypoint_count() > 1) {
    fea::DeformationWorkspace fea;
    const fea::PositionDeformation& deformation = problem.deformation_memo().get(grasp.section, grasp.len_m, fea);
    std::size_t worst = 1;
    for (std::size_t i = 1; i < deformation.max_deform_mm.size(); ++i) {
      if (deformation.max_deform_mm[i] > deformation.max_deform_mm[worst]) worst = i;
    }
    const fea::DisplacedShape shape = problem.deformation_memo().displaced_shape_at(grasp.section, grasp.len_m, worst, fea);
    for (const auto& p : shape.rest_m) d.pipe.rest_m.push_back(vec3(p));
    for (const auto& p : shape.displaced_m) d.pipe.displaced_m.push_back(vec3(p));
    d.pipe.elements = shape.elements;
    d.pipe.max_translation_m = shape.max_translation_m;
    d.pipe.shape_waypoint = static_cast<int>(worst);
  }
  d.program_files = program_files;
  d.scene = report_scene(context, report);
  return d;
}

std::vector<std::filesystem::path> write_order_outputs(const OrderContext& context, const frame::GridGrasp& g,
                                                       const evaluate::GraspReport& report,
                                                       const nlohmann::ordered_json& result,
                                                       const std::filesystem::path& order_dir) {
  const parse::Order& order = context.order;
  const auto& formats = order.export_formats;
  if (formats.empty()) return {};
  std::vector<exporter::ExportedFile> files;
  bool want_report = false;
  bool have_programs = false;
  for (const auto& format : formats) {
    if (format == kReportFormat) {
      want_report = true;
      continue;
    }
    have_programs = true;
  }
  const std::string refusal = have_programs ? job_refusal(report) : "";
  if (have_programs && refusal.empty()) {
    std::vector<kinematics::Joints> path;
    for (const auto& wp : report.waypoints) path.push_back(wp.joints);
    const exporter::Motion motion = job_motion(context, path, report.approach, "export");
    const exporter::ProgramInfo info = program_info(context, g, result.value("input_hash", std::string()));
    for (const auto& format : formats) {
      if (format == kReportFormat) continue;
      try {
        for (auto& file : exporter::export_program(context.problem->robot(), motion, format, info)) {
          files.push_back(std::move(file));
        }
      } catch (const exporter::ExportError& e) {
        throw InputError(order_location(context), "export", e.what());
      }
    }
  } else if (have_programs) {
    std::cerr << "pipegrasp: " << order.id << ": no robot program: " << refusal << '\n';
  }
  std::vector<std::string> names;
  for (const auto& file : files) names.push_back(file.name);
  if (want_report) {
    files.push_back({"report.html", exporter::render_report_html(report_data(context, g, report, result, names))});
  }
  std::vector<std::filesystem::path> written;
  for (const auto& file : files) {
    written.push_back(order_dir / file.name);
    write_file_atomically(written.back(), file.contents);
  }
  return written;
}

}  // namespace pipegrasp::cli

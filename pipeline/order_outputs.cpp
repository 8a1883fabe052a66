#include "order_outputs.hpp"

#include <iostream>

#include "core/input_error.hpp"
#include "core/pose.hpp"
#include "evaluate/approach.hpp"
#include "export/program.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

exporter::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

SourceLocation order_location(const evaluate::Problem& problem) { return {problem.order().file.string()}; }

}  // namespace

exporter::Motion job_motion(const evaluate::Problem& problem, const frame::GridGrasp& g,
                            const std::vector<kinematics::Joints>& path, const std::string& field) {
  collision::CollisionWorkspace collision(problem.collision_model());
  auto ik = std::make_unique<kinematics::IkSolutions>();
  const evaluate::ApproachRetreat planned =
      evaluate::plan_approach_retreat(problem, collision, *ik, g, path.front(), path.back());
  for (const evaluate::LegResult* leg : {&planned.approach, &planned.retreat}) {
    if (!leg->complete || (!leg->ok && problem.order().approach.checked)) {
      throw InputError(order_location(problem), field, "cannot build the job: " + leg->failure);
    }
    if (!leg->ok) std::cerr << "pipegrasp: warning: " << leg->failure << " (approach.checked is false)\n";
  }
  exporter::MotionPlan plan;
  plan.pre_grasp = planned.approach.q.front();
  plan.approach.assign(planned.approach.q.begin() + 1, planned.approach.q.end() - 1);
  plan.path = path;
  if (planned.retreat.q.size() > 1) {
    plan.retreat.assign(planned.retreat.q.begin() + 1, planned.retreat.q.end());
  } else {
    plan.retreat = {path.back()};  // approach.distance_mm = 0: the job ends at the release
  }
  try {
    return exporter::build_motion(problem.robot(), plan);
  } catch (const exporter::ExportError& e) {
    throw InputError(order_location(problem), field, e.what());
  }
}

exporter::ReportData report_data(const evaluate::Problem& problem, const frame::GridGrasp& g,
                                 const evaluate::GraspReport& report, const nlohmann::ordered_json& result,
                                 const std::vector<std::string>& program_files) {
  const auto& order = problem.order();
  const auto& score = report.score;
  exporter::ReportData d;
  d.order_id = order.id;
  d.robot = problem.robot().name();
  d.status = score.feasible() ? "optimal" : "infeasible";
  d.algorithm = result.value("algorithm", std::string("evaluate"));
  d.certified = result.value("certified", false);
  d.grasp_label = problem.grid().label(problem.pipe(), g);
  d.constraint_cost = score.constraint_cost;
  if (score.feasible()) d.total = score.total;
  d.joint_motion = score.joint_motion;
  d.deformation_mm = score.deformation_mm;
  d.manipulability = score.manipulability;
  d.weights = problem.weights();
  d.evaluations = result.value("evaluations", std::uint64_t{0});
  for (const auto& wp : report.waypoints) {
    exporter::ReportWaypoint w;
    w.status = waypoint_status_name(wp.status);
    w.contact = wp.contact;
    w.ik_solutions = wp.ik_solutions;
    w.free_solutions = wp.free_solutions;
    if (score.feasible()) {
      w.joints_rad = std::vector<double>(wp.joints.begin(), wp.joints.end());
      w.max_deformation_mm = wp.max_deformation_mm;
      w.force_manipulability = wp.force_manipulability;
    }
    d.waypoints.push_back(std::move(w));
  }
  d.cut_segments = report.cut_segments;
  d.approach_checked = order.approach.checked;
  d.approach_distance_mm = order.approach.distance_m * 1000.0;
  d.approach_status = !report.approach_planned ? "not_planned" : report.approach.ok() ? "ok" : "failed";
  if (report.approach_planned) d.approach_failure = report.approach.failure();
  if (result.contains("trace")) {
    for (const auto& point : result["trace"]) {
      exporter::ReportTracePoint t;
      t.evaluations = point["evaluations"].get<std::uint64_t>();
      t.constraint_cost = point["constraint_cost"].get<int>();
      if (!point["total"].is_null()) t.total = point["total"].get<double>();
      d.trace.push_back(t);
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
    const Eigen::Vector3d g_pipe =
        order.trajectory[worst].linear().transpose() * Eigen::Vector3d(0, 0, -kStandardGravity);
    const fea::DisplacedShape shape =
        fea::displaced_shape(problem.fea_model(), grasp.section, grasp.len_m, g_pipe, fea, 1.0);
    for (const auto& p : shape.rest_m) d.pipe.rest_m.push_back(vec3(p));
    for (const auto& p : shape.displaced_m) d.pipe.displaced_m.push_back(vec3(p));
    d.pipe.elements = shape.elements;
    d.pipe.max_translation_m = shape.max_translation_m;
    d.pipe.shape_waypoint = static_cast<int>(worst);
  }
  d.program_files = program_files;
  return d;
}

std::vector<std::filesystem::path> write_order_outputs(const evaluate::Problem& problem, const frame::GridGrasp& g,
                                                       const evaluate::GraspReport& report,
                                                       const nlohmann::ordered_json& result,
                                                       const std::filesystem::path& order_dir) {
  const auto& formats = problem.order().export_formats;
  if (formats.empty()) return {};
  const bool feasible = report.score.feasible();
  std::vector<exporter::ExportedFile> files;
  bool want_report = false;
  bool have_programs = false;
  for (const auto& format : formats) {
    if (format == "report") {
      want_report = true;
      continue;
    }
    have_programs = true;
  }
  if (have_programs && feasible) {
    std::vector<kinematics::Joints> path;
    for (const auto& wp : report.waypoints) path.push_back(wp.joints);
    const exporter::Motion motion = job_motion(problem, g, path, "export");
    const std::string name = exporter::program_name_from(problem.order().id);
    for (const auto& format : formats) {
      if (format == "report") continue;
      try {
        for (auto& file : exporter::export_program(problem.robot(), motion, format, name)) files.push_back(std::move(file));
      } catch (const exporter::ExportError& e) {
        throw InputError(order_location(problem), "export", e.what());
      }
    }
  } else if (have_programs) {
    std::cerr << "pipegrasp: " << problem.order().id << ": no robot program: the order is infeasible\n";
  }
  std::vector<std::string> names;
  for (const auto& file : files) names.push_back(file.name);
  if (want_report) {
    files.push_back({"report.html", exporter::render_report_html(report_data(problem, g, report, result, names))});
  }
  std::vector<std::filesystem::path> written;
  for (const auto& file : files) {
    written.push_back(order_dir / file.name);
    write_file_atomically(written.back(), file.contents);
  }
  return written;
}

}  // namespace pipegrasp::cli

#include "order_outputs.hpp"

#include <iostream>

#include "core/input_error.hpp"
#include "export/program.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

exporter::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

SourceLocation order_location(const OrderContext& context) { return {context.order.file.string()}; }

}  // namespace

exporter::Motion job_motion(const OrderContext& context, const std::vector<kinematics::Joints>& path,
                            const evaluate::ApproachRetreat& planned, const std::string& field) {
  for (const evaluate::LegResult* leg : {&planned.approach, &planned.retreat}) {
    if (!leg->complete || (!leg->ok && context.order.approach.checked)) {
      throw InputError(order_location(context), field, "cannot build the job: " + leg->failure);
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
    return exporter::build_motion(context.problem->robot(), plan);
  } catch (const exporter::ExportError& e) {
    throw InputError(order_location(context), field, e.what());
  }
}

exporter::ReportData report_data(const OrderContext& context, const frame::GridGrasp& g,
                                 const evaluate::GraspReport& report, const nlohmann::ordered_json& result,
                                 const std::vector<std::string>& program_files) {
  const evaluate::Problem& problem = *context.problem;
  const auto& score = report.score;
  exporter::ReportData d;
  d.order_id = context.order.id;
  d.robot = problem.robot().name();
  d.status = score.feasible() ? "optimal" : "infeasible";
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
    if (score.feasible()) {
      w.joints_rad = std::vector<double>(wp.joints.begin(), wp.joints.end());
      w.objective_values.assign(wp.terms.value.begin(), wp.terms.value.end());
    }
    d.waypoints.push_back(std::move(w));
  }
  d.cut_segments = report.cut_segments;
  d.grasp_failure = report.grasp_failure;
  d.approach_checked = problem.settings().approach.checked;
  d.approach_distance_mm = problem.settings().approach.distance_m * 1000.0;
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
    const fea::DisplacedShape shape = problem.deformation_memo().displaced_shape_at(grasp.section, grasp.len_m, worst, fea);
    for (const auto& p : shape.rest_m) d.pipe.rest_m.push_back(vec3(p));
    for (const auto& p : shape.displaced_m) d.pipe.displaced_m.push_back(vec3(p));
    d.pipe.elements = shape.elements;
    d.pipe.max_translation_m = shape.max_translation_m;
    d.pipe.shape_waypoint = static_cast<int>(worst);
  }
  d.program_files = program_files;
  return d;
}

std::vector<std::filesystem::path> write_order_outputs(const OrderContext& context, const frame::GridGrasp& g,
                                                       const evaluate::GraspReport& report,
                                                       const nlohmann::ordered_json& result,
                                                       const std::filesystem::path& order_dir) {
  const parse::Order& order = context.order;
  const auto& formats = order.export_formats;
  if (formats.empty()) return {};
  const bool feasible = report.score.feasible();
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
  if (have_programs && feasible) {
    std::vector<kinematics::Joints> path;
    for (const auto& wp : report.waypoints) path.push_back(wp.joints);
    const exporter::Motion motion = job_motion(context, path, report.approach, "export");
    const std::string name = exporter::program_name_from(order.id);
    for (const auto& format : formats) {
      if (format == kReportFormat) continue;
      try {
        for (auto& file : exporter::export_program(context.problem->robot(), motion, format, name)) {
          files.push_back(std::move(file));
        }
      } catch (const exporter::ExportError& e) {
        throw InputError(order_location(context), "export", e.what());
      }
    }
  } else if (have_programs) {
    std::cerr << "pipegrasp: " << order.id << ": no robot program: the order is infeasible\n";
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

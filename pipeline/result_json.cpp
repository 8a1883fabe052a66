#include "result_json.hpp"

#include "core/pose.hpp"

namespace pipegrasp::cli {
namespace {

nlohmann::ordered_json matrix(const Eigen::Isometry3d& pose) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::ordered_json total_or_null(const evaluate::GraspScore& score) {
  return score.feasible() ? nlohmann::ordered_json(score.total) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json result_json(const evaluate::Problem& problem, const frame::GridGrasp& g,
                                   const evaluate::GraspReport& report, const RunInfo& run) {
  const frame::GraspGrid& grid = problem.grid();
  const auto& w = problem.weights();
  const evaluate::GraspScore& score = report.score;
  nlohmann::ordered_json doc;
  doc["order"] = problem.order().id;
  doc["order_file"] = problem.order().file.generic_string();
  doc["status"] = score.feasible() ? "optimal" : "infeasible";
  doc["algorithm"] = run.algorithm;
  doc["strategy"] = run.strategy ? nlohmann::ordered_json(*run.strategy) : nlohmann::ordered_json(nullptr);
  doc["seed"] = run.seed ? nlohmann::ordered_json(*run.seed) : nlohmann::ordered_json(nullptr);
  doc["single_ik"] = run.single_ik;
  doc["certified"] = run.certified;
  doc["grasp"] = {{"label", grid.label(problem.pipe(), g)},
                  {"section", problem.pipe().section(g.section).id},
                  {"len_mm", grid.len_mm(g)},
                  {"phi_deg", grid.phi_deg(g)},
                  {"theta_deg", g.theta_index ? 180 : 0}};
  doc["cost"] = {{"total", total_or_null(score)},
                 {"joint_motion", score.joint_motion},
                 {"deformation_mm", score.deformation_mm},
                 {"manipulability", score.manipulability},
                 {"weights", {{"joint_motion", w[0]}, {"deformation", w[1]}, {"manipulability", w[2]}}}};
  doc["constraint_cost"] = score.constraint_cost;
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
  for (const auto& wp : report.waypoints) {
    nlohmann::ordered_json item;
    item["status"] = waypoint_status_name(wp.status);
    if (!wp.contact.empty()) item["contact"] = wp.contact;
    item["ik_solutions"] = wp.ik_solutions;
    item["free_solutions"] = wp.free_solutions;
    item["pipe_pose"] = matrix(wp.pipe_pose);
    item["tcp_pose"] = matrix(wp.tcp_pose);
    if (score.feasible()) {
      item["joints_rad"] = std::vector<double>(wp.joints.begin(), wp.joints.end());
      item["max_deformation_mm"] = wp.max_deformation_mm;
      item["force_manipulability"] = wp.force_manipulability;
    }
    waypoints.push_back(std::move(item));
  }
  doc["waypoints"] = std::move(waypoints);
  if (!report.cut_segments.empty()) doc["cut_segments"] = report.cut_segments;
  {
    const auto& settings = problem.order().approach;
    nlohmann::ordered_json approach{{"checked", settings.checked}, {"distance_mm", settings.distance_m * 1000.0}};
    if (!report.approach_planned) {
      approach["status"] = "not_planned";
    } else {
      const auto& planned = report.approach;
      approach["status"] = planned.ok() ? "ok" : "failed";
      approach["approach_ok"] = planned.approach.ok;
      approach["retreat_ok"] = planned.retreat.ok;
      if (!planned.ok()) approach["failure"] = planned.failure();
      approach["approach_samples"] = planned.approach.samples;
      approach["retreat_samples"] = planned.retreat.samples;
    }
    doc["approach"] = std::move(approach);
  }
  doc["evaluations"] = run.evaluations;
  doc["cache_hits"] = run.cache_hits;
  if (run.bounded) doc["bounded"] = *run.bounded;
  doc["seconds"] = run.seconds;
  if (run.iterations) doc["iterations"] = *run.iterations;
  if (!run.trace.empty()) {
    nlohmann::ordered_json trace = nlohmann::ordered_json::array();
    for (const auto& point : run.trace) {
      trace.push_back({{"iteration", point.iteration},
                       {"evaluations", point.evaluations},
                       {"constraint_cost", point.best.constraint_cost},
                       {"total", total_or_null(point.best)}});
    }
    doc["trace"] = std::move(trace);
  }
  if (run.exhaustive) doc["exhaustive"] = *run.exhaustive;
  return doc;
}

const char* waypoint_status_name(evaluate::WaypointStatus status) {
  switch (status) {
    case evaluate::WaypointStatus::ok: return "ok";
    case evaluate::WaypointStatus::unreachable: return "unreachable";
    case evaluate::WaypointStatus::colliding: return "colliding";
  }
  return "ok";
}

}  // namespace pipegrasp::cli

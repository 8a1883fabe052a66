#include "result_json.hpp"

#include <algorithm>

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

const char* result_status(const evaluate::GraspReport& report, const RunInfo& run) {
  if (!report.score.feasible()) return "infeasible";
  return run.certified ? "certified_optimum" : "best_found";
}

bool is_feasible_status(const std::string& status) {
  return status == "certified_optimum" || status == "best_found";
}

std::string job_refusal(const evaluate::GraspReport& report) {
  if (!report.score.feasible()) return "the order is infeasible";
  if (!report.approach_planned) return "the approach and retreat were not planned";
  return report.approach.job_failure();
}

nlohmann::ordered_json result_json(const OrderContext& context, const frame::GridGrasp& g,
                                   const evaluate::GraspReport& report, const RunInfo& run) {
  const evaluate::Problem& problem = *context.problem;
  const frame::GraspGrid& grid = problem.grid();
  const evaluate::GraspScore& score = report.score;
  nlohmann::ordered_json doc;
  doc["order"] = context.order.id;
  doc["order_file"] = context.order.file.generic_string();
  doc["status"] = result_status(report, run);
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
  nlohmann::ordered_json cost{{"total", total_or_null(score)}};
  nlohmann::ordered_json weights = nlohmann::ordered_json::object();
  for (const evaluate::ObjectiveDefinition& objective : evaluate::kObjectives) {
    cost[std::string(objective.value_key)] = score.objectives[objective.objective];
    weights[std::string(objective.weight_key)] = problem.weights()[objective.objective];
  }
  cost["weights"] = std::move(weights);
  doc["cost"] = std::move(cost);
  doc["constraint_cost"] = score.constraint_cost;
  if (!report.grasp_failure.empty()) doc["grasp_failure"] = report.grasp_failure;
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
      for (const evaluate::ObjectiveDefinition& objective : evaluate::kObjectives) {
        if (!objective.waypoint_key.empty()) item[std::string(objective.waypoint_key)] = wp.terms[objective.objective];
      }
    }
    waypoints.push_back(std::move(item));
  }
  doc["waypoints"] = std::move(waypoints);
  if (!report.cut_segments.empty()) doc["cut_segments"] = report.cut_segments;
  {
    const auto& settings = problem.settings().approach;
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
      if (planned.from_home && planned.to_home) {
        const bool home_ok = planned.from_home->ok && planned.to_home->ok;
        nlohmann::ordered_json home{{"status", home_ok ? "ok" : "failed"}};
        if (!home_ok) home["failure"] = planned.from_home->ok ? planned.to_home->failure : planned.from_home->failure;
        approach["home"] = std::move(home);
      }
    }
    doc["approach"] = std::move(approach);
  }
  const auto& formats = context.order.export_formats;
  if (std::any_of(formats.begin(), formats.end(), [](const std::string& f) { return f != "report"; })) {
    const std::string refusal = job_refusal(report);
    nlohmann::ordered_json programs{{"status", refusal.empty() ? "written" : "refused"}};
    if (!refusal.empty()) programs["reason"] = refusal;
    doc["programs"] = std::move(programs);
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
  if (run.pareto) doc["pareto"] = *run.pareto;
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

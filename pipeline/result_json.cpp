#include "result_json.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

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

// A pair's names, "link_4 vs cabinet_north", without its clearance.
std::string pair_name(const evaluate::Problem& problem, const evaluate::BlockingTally::Pair& pair) {
  const collision::CollisionModel& model = problem.collision_model();
  const auto [body, other, obstacle] = pair;
  return model.bodies()[static_cast<std::size_t>(body)].name + " vs " +
         (obstacle ? model.cell().obstacles()[static_cast<std::size_t>(other)].name
                   : model.bodies()[static_cast<std::size_t>(other)].name);
}

double share(std::uint64_t count, std::uint64_t of) {
  return of == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(of);
}

}  // namespace

nlohmann::ordered_json reach_json(const evaluate::Problem& problem, const kinematics::ReachShortfall& reach) {
  nlohmann::ordered_json doc{{"beyond_reach_mm", reach.beyond_reach_m * 1000.0}};
  if (reach.joint >= 0) {
    doc["joint"] = problem.robot().joints()[static_cast<std::size_t>(reach.joint)].name;
    doc["beyond_limit_deg"] = reach.beyond_limit_rad * 180.0 / kPi;
  }
  return doc;
}

std::string reach_phrase(const nlohmann::ordered_json& reach) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1);
  const double beyond_mm = reach.value("beyond_reach_mm", 0.0);
  if (beyond_mm > 0) {
    text << beyond_mm << " mm beyond the arm's reach";
  } else if (reach.contains("joint")) {
    text << "within the arm's reach, but the nearest solution has " << reach["joint"].get<std::string>() << " "
         << reach.value("beyond_limit_deg", 0.0) << "\u00b0 beyond its limit";
  } else {
    text << "within the arm's reach and the joint limits: the numeric IK did not converge from its seed";
  }
  return text.str();
}

std::string violation_sentence(const nlohmann::ordered_json& v) {
  const std::string kind = v.value("kind", std::string());
  std::ostringstream text;
  text << std::fixed << std::setprecision(1);
  if (kind == "unreachable") {
    text << "waypoint " << v["waypoint"].get<std::size_t>() << " unreachable: " << reach_phrase(v["reach"]);
  } else if (kind == "colliding") {
    text << "waypoint " << v["waypoint"].get<std::size_t>() << " colliding: " << v["pair"].get<std::string>() << ", "
         << v["distance_mm"].get<double>() << " mm apart";
  } else {
    text << v.value("what", std::string());
  }
  return text.str();
}

nlohmann::ordered_json violations_json(const evaluate::Problem& problem, const evaluate::GraspReport& report) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  if (!report.grasp_failure.empty()) list.push_back({{"kind", "grasp"}, {"what", report.grasp_failure}});
  for (std::size_t i = 0; i < report.waypoints.size(); ++i) {
    const evaluate::WaypointReport& wp = report.waypoints[i];
    if (wp.status == evaluate::WaypointStatus::unreachable) {
      list.push_back({{"kind", "unreachable"}, {"waypoint", i}, {"reach", reach_json(problem, wp.reach)}});
    } else if (wp.status == evaluate::WaypointStatus::colliding) {
      list.push_back({{"kind", "colliding"},
                      {"waypoint", i},
                      {"pair", pair_name(problem, {wp.pair.body, wp.pair.other, wp.pair.other_is_obstacle})},
                      {"distance_mm", wp.pair.distance_m * 1000.0}});
    }
  }
  for (const std::string& cut : report.cut_segments) list.push_back({{"kind", "cut_segment"}, {"what", cut}});
  if (report.approach_planned && !report.approach.ok() && report.score.constraint_cost > 0) {
    list.push_back({{"kind", "approach"}, {"what", report.approach.failure()}});
  }
  return list;
}

nlohmann::ordered_json blocking_json(const evaluate::Problem& problem, const evaluate::BlockingTally& tally,
                                     const frame::GridGrasp& nearest, const evaluate::GraspReport& nearest_report) {
  const std::uint64_t n = tally.grasps();
  nlohmann::ordered_json doc{{"grasps", n}, {"infeasible", tally.infeasible()}};
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < tally.unreachable().size(); ++i) {
    waypoints.push_back({{"waypoint", i},
                         {"unreachable", tally.unreachable()[i]},
                         {"unreachable_share", share(tally.unreachable()[i], n)},
                         {"colliding", tally.colliding()[i]},
                         {"colliding_share", share(tally.colliding()[i], n)}});
  }
  doc["waypoints"] = std::move(waypoints);
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < tally.cut().size(); ++i) {
    if (tally.cut()[i] == 0) continue;
    segments.push_back({{"segment", std::to_string(i) + "->" + std::to_string(i + 1)},
                        {"grasps", tally.cut()[i]},
                        {"share", share(tally.cut()[i], n)}});
  }
  doc["segments_cut"] = std::move(segments);
  // The pairs that block most grasps, then most waypoints, then by name.
  struct Row {
    std::string name;
    evaluate::BlockingTally::PairCount count;
  };
  std::vector<Row> rows;
  for (const auto& [pair, count] : tally.pairs()) rows.push_back({pair_name(problem, pair), count});
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    if (a.count.grasps != b.count.grasps) return a.count.grasps > b.count.grasps;
    if (a.count.waypoints != b.count.waypoints) return a.count.waypoints > b.count.waypoints;
    return a.name < b.name;
  });
  constexpr std::size_t kPairsShown = 10;
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < rows.size() && i < kPairsShown; ++i) {
    pairs.push_back({{"pair", rows[i].name},
                     {"grasps", rows[i].count.grasps},
                     {"share", share(rows[i].count.grasps, n)},
                     {"waypoints", rows[i].count.waypoints}});
  }
  doc["pairs"] = std::move(pairs);
  doc["pairs_total"] = rows.size();
  doc["gripper_cannot_hold"] = tally.gripper_cannot_hold();
  doc["approach_failed"] = tally.approach_failed();
  if (tally.nearest_miss()) {
    doc["nearest_miss"] = {{"grasp", problem.grid().label(problem.pipe(), nearest)},
                           {"constraint_cost", nearest_report.score.constraint_cost},
                           {"violations", violations_json(problem, nearest_report)}};
  } else {
    doc["nearest_miss"] = nullptr;
  }
  return doc;
}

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
    if (!wp.contact.empty()) {
      item["contact"] = wp.contact;
      item["contact_distance_mm"] = wp.pair.distance_m * 1000.0;
    }
    if (wp.status == evaluate::WaypointStatus::unreachable) item["reach"] = reach_json(problem, wp.reach);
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
  if (run.blocking) doc["blocking"] = *run.blocking;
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

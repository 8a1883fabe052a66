#pragma once
// result.json (schemas/result.schema.yaml): the chosen grasp, its costs and the robot at every
// waypoint. Field order and number formatting are fixed, so the same run writes the same bytes
// apart from `seconds`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluate/blocking.hpp"
#include "evaluate/evaluator.hpp"
#include "order_context.hpp"

namespace pipegrasp::cli {

struct TracePoint {
  int iteration = 0;
  std::uint64_t evaluations = 0;
  evaluate::GraspScore best;
};

struct RunInfo {
  std::string algorithm;                 ///< bees | ga | pso | exhaustive | evaluate
  std::optional<std::string> strategy;   ///< bees only
  std::optional<std::uint32_t> seed;
  bool single_ik = false;
  bool certified = false;
  std::uint64_t evaluations = 0;
  std::uint64_t cache_hits = 0;
  std::optional<std::uint64_t> bounded;  ///< metaheuristics only
  double seconds = 0;
  std::optional<int> iterations;
  std::vector<TracePoint> trace;
  std::optional<nlohmann::ordered_json> exhaustive;
  std::optional<nlohmann::ordered_json> pareto;  ///< exhaustive with the Pareto front only
  std::optional<nlohmann::ordered_json> blocking;  ///< blocking_json, when collected
};

/// "ok", "unreachable" or "colliding", as result.json, the report and `cache show` spell them.
const char* waypoint_status_name(evaluate::WaypointStatus status);

/// What result.json's `status` says of grasp `report` found by `run`: "certified_optimum" when
/// the search certified it (exhaustive), "best_found" for any other feasible grasp,
/// "infeasible" otherwise.
const char* result_status(const evaluate::GraspReport& report, const RunInfo& run);
/// result.json's `status` values that name a feasible grasp, whose job can be exported.
bool is_feasible_status(const std::string& status);

/// Why no robot program may be written for `report`'s grasp, or "" when one may: the order is
/// infeasible, or its approach or retreat was not planned, has no continuous IK solution or
/// collides. The approach and retreat are checked before any export, also for orders with
/// `approach.checked: false` (where they do not count in the search), so that nothing known to
/// collide is exported.
std::string job_refusal(const evaluate::GraspReport& report);

/// result.json's `blocking`: what the tally holds (shares of its `grasps`), the pairs that
/// block most, and the nearest miss `nearest` with its detailed evaluation `nearest_report`.
nlohmann::ordered_json blocking_json(const evaluate::Problem& problem, const evaluate::BlockingTally& tally,
                                     const frame::GridGrasp& nearest, const evaluate::GraspReport& nearest_report);

/// Every violation of an infeasible grasp's detailed evaluation, one object each: the grasp
/// the gripper cannot hold, each unreachable waypoint with its shortfall, each colliding
/// waypoint with its pair and clearance, each cut segment, a failed approach or retreat.
nlohmann::ordered_json violations_json(const evaluate::Problem& problem, const evaluate::GraspReport& report);

/// A waypoint's `reach` (how far out of reach it is) as a phrase for the report.
std::string reach_phrase(const nlohmann::ordered_json& reach);
/// One of violations_json's objects as a sentence.
std::string violation_sentence(const nlohmann::ordered_json& violation);
/// result.json's `reach` of a waypoint with that shortfall.
nlohmann::ordered_json reach_json(const evaluate::Problem& problem, const kinematics::ReachShortfall& reach);

/// The result document for grasp `g` of the context's order, with `report` its detailed
/// evaluation.
nlohmann::ordered_json result_json(const OrderContext& context, const frame::GridGrasp& g,
                                   const evaluate::GraspReport& report, const RunInfo& run);

}  // namespace pipegrasp::cli

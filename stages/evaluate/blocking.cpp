#include "evaluate/blocking.hpp"

#include <algorithm>
#include <stdexcept>

namespace pipegrasp::evaluate {

BlockingTally::BlockingTally(const Problem& problem)
    : problem_(problem),
      unreachable_(problem.waypoint_count()),
      colliding_(problem.waypoint_count()),
      cut_(problem.waypoint_count() > 0 ? problem.waypoint_count() - 1 : 0) {}

void BlockingTally::add(std::span<const frame::GridGrasp> grasps, std::span<const std::string_view> records) {
  const frame::GraspGrid& grid = problem_.grid();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (records[i].empty()) continue;
    std::optional<EvaluationRecord> record = decode_evaluation(records[i], problem_.robot().joint_count());
    if (!record || record->waypoints.size() != problem_.waypoint_count()) {
      throw std::invalid_argument("blocking tally: not an evaluation record of this problem");
    }
    ++grasps_;
    if (record->score.feasible()) continue;
    ++infeasible_;
    const Miss miss{record->score.constraint_cost, grid.index_of(grasps[i])};
    if (!nearest_miss_ || miss.constraint_cost < nearest_miss_->constraint_cost ||
        (miss.constraint_cost == nearest_miss_->constraint_cost && miss.grid_index < nearest_miss_->grid_index)) {
      nearest_miss_ = miss;
    }
    if (!problem_.gripper_fits(grasps[i].section)) ++gripper_cannot_hold_;
    if (record->approach_failed) ++approach_failed_;
    for (std::size_t s = 0; s < record->cut_segments.size(); ++s) cut_[s] += record->cut_segments[s];
    bool any_colliding = false;
    for (std::size_t w = 0; w < record->waypoints.size(); ++w) {
      if (record->waypoints[w] == WaypointStatus::unreachable) ++unreachable_[w];
      if (record->waypoints[w] != WaypointStatus::colliding) continue;
      ++colliding_[w];
      any_colliding = true;
    }
    if (any_colliding) pending_.push_back(Pending{grasps[i], std::move(record->waypoints), {}});
  }
}

void BlockingTally::find_pairs(ParallelEvaluator& evaluator, bool single_ik) {
  evaluator.for_each(pending_.size(), [&](std::size_t k, EvaluationWorkspace& workspace) {
    Pending& p = pending_[k];
    p.contacts.assign(p.statuses.size(), collision::Contact{});
    colliding_pairs(problem_, workspace, p.grasp, p.statuses, single_ik, p.contacts);
  });
  std::vector<Pair> blocked;
  for (const Pending& p : pending_) {
    blocked.clear();
    for (std::size_t w = 0; w < p.statuses.size(); ++w) {
      const collision::Contact& c = p.contacts[w];
      if (p.statuses[w] != WaypointStatus::colliding || c.body < 0) continue;
      const Pair pair{c.body, c.other, c.other_is_obstacle};
      ++pairs_[pair].waypoints;
      if (std::find(blocked.begin(), blocked.end(), pair) == blocked.end()) blocked.push_back(pair);
    }
    for (const Pair& pair : blocked) ++pairs_[pair].grasps;
  }
  pending_.clear();
}

}  // namespace pipegrasp::evaluate

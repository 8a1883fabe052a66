#pragma once
// What blocks an order: why the grasps a search evaluated in full failed, tallied over all of
// them so that a user sees which waypoint, segment or obstacle to move.
//
// Each grasp counts once per cause: a waypoint without an IK solution (unreachable), one whose
// every solution collides (colliding), a segment every remaining path crosses in collision
// (cut), a failed approach or retreat, a section the gripper cannot close on. The pair that
// blocks a colliding waypoint is the first failing pair of its first IK solution
// (colliding_pairs, the pair evaluate()'s report names); a pair counts the grasps in which it
// blocked at least one waypoint, and the waypoints it blocked. The nearest miss is the best
// infeasible grasp by Deb's rules, ties to the lower grid index.
//
// The tally reads evaluation records (evaluation_record.hpp), which hold the statuses and cut
// segments of every complete evaluation, so a grasp answered by the memo cache counts as one
// evaluated afresh; only the pairs are computed again, one configuration check per colliding
// waypoint. Counts are sums and the nearest miss a minimum, so the tally does not depend on the
// order of the grasps, the number of threads or the cache.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <tuple>
#include <vector>

#include "evaluate/evaluation_record.hpp"
#include "evaluate/parallel.hpp"

namespace pipegrasp::evaluate {

class BlockingTally {
 public:
  /// A blocking pair: moving body, other body or obstacle, whether the other is an obstacle.
  using Pair = std::tuple<int, int, bool>;
  struct PairCount {
    std::uint64_t grasps = 0;     ///< grasps in which it blocked at least one waypoint
    std::uint64_t waypoints = 0;  ///< (grasp, waypoint) occurrences
  };
  struct Miss {
    int constraint_cost = 0;
    std::uint64_t grid_index = 0;
  };

  explicit BlockingTally(const Problem& problem);

  /// Adds a batch of complete evaluations: records[i] is grasps[i]'s evaluation record, or
  /// empty for a grasp not to be tallied. Throws std::invalid_argument for a record that does
  /// not decode as one of this problem.
  void add(std::span<const frame::GridGrasp> grasps, std::span<const std::string_view> records);
  /// Finds the pairs of the colliding waypoints added since the last call, on the evaluator's
  /// threads (a configuration check each: left until the pairs are wanted).
  void find_pairs(ParallelEvaluator& evaluator, bool single_ik);

  std::uint64_t grasps() const noexcept { return grasps_; }
  std::uint64_t infeasible() const noexcept { return infeasible_; }
  std::uint64_t gripper_cannot_hold() const noexcept { return gripper_cannot_hold_; }
  std::uint64_t approach_failed() const noexcept { return approach_failed_; }
  /// Per waypoint.
  const std::vector<std::uint64_t>& unreachable() const noexcept { return unreachable_; }
  const std::vector<std::uint64_t>& colliding() const noexcept { return colliding_; }
  /// Per segment: entry i − 1 for the segment from waypoint i − 1 to i.
  const std::vector<std::uint64_t>& cut() const noexcept { return cut_; }
  const std::map<Pair, PairCount>& pairs() const noexcept { return pairs_; }
  /// Nothing when every tallied grasp was feasible.
  const std::optional<Miss>& nearest_miss() const noexcept { return nearest_miss_; }

 private:
  const Problem& problem_;
  std::uint64_t grasps_ = 0, infeasible_ = 0, gripper_cannot_hold_ = 0, approach_failed_ = 0;
  std::vector<std::uint64_t> unreachable_, colliding_, cut_;
  std::map<Pair, PairCount> pairs_;
  std::optional<Miss> nearest_miss_;
  struct Pending {
    frame::GridGrasp grasp;
    std::vector<WaypointStatus> statuses;
    std::vector<collision::Contact> contacts;
  };
  std::vector<Pending> pending_;  ///< grasps with colliding waypoints whose pairs are not counted yet
};

}  // namespace pipegrasp::evaluate

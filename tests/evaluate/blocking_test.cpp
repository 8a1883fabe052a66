// The blocking tally against what evaluate()'s report says of every grasp of a small grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string_view>

#include "evaluate/blocking.hpp"
#include "evaluate/evaluation_record.hpp"
#include "scenario.hpp"

namespace pipegrasp::evaluate {
namespace {

using test::Scenario;

// Waypoint 1 far out of reach for every grasp; waypoint 2 inside a block.
const char* kBlock =
    "  - {name: block, box: {size_mm: [1500, 1500, 400]}, pose: {position_mm: [1900, -700, 300], rpy_deg: [0, 0, 0]}}\n";
const char* kBlockedTrajectory =
    "  - {position_mm: [1900, -700, 800], rpy_deg: [0, 0, 0]}\n"
    "  - {position_mm: [6000, 3000, 800], rpy_deg: [0, 0, 0]}\n"
    "  - {position_mm: [1900, -700, 300], rpy_deg: [0, 0, 0]}\n";

// The records of every grasp of the grid, in grid order.
std::vector<std::string> records_of(const Problem& problem, bool single_ik) {
  EvaluationWorkspace workspace(problem);
  EvaluationOptions options;
  options.single_ik = single_ik;
  std::vector<std::string> records;
  for (std::uint64_t index = 0; index < problem.grid().size(); ++index) {
    const Evaluation e = evaluate(problem, workspace, problem.grid().at(index), options);
    records.push_back(encode_evaluation(e.score, last_detail(workspace)));
  }
  return records;
}

BlockingTally tally_of(const Problem& problem, const std::vector<std::uint64_t>& order,
                       const std::vector<std::string>& records, int threads, bool single_ik, std::size_t batch) {
  BlockingTally tally(problem);
  ParallelEvaluator evaluator(problem, threads);
  for (std::size_t start = 0; start < order.size(); start += batch) {
    std::vector<frame::GridGrasp> grasps;
    std::vector<std::string_view> views;
    for (std::size_t k = start; k < std::min(order.size(), start + batch); ++k) {
      grasps.push_back(problem.grid().at(order[k]));
      views.push_back(records[order[k]]);
    }
    tally.add(grasps, views);
  }
  tally.find_pairs(evaluator, single_ik);
  return tally;
}

TEST(Blocking, CountsWhatTheReportsSay) {
  const Scenario scenario(kBlock, kBlockedTrajectory);
  const Problem& problem = scenario.problem();
  const std::uint64_t n = problem.grid().size();
  std::vector<std::uint64_t> order(n);
  for (std::uint64_t i = 0; i < n; ++i) order[i] = i;
  for (const bool single_ik : {false, true}) {
    SCOPED_TRACE(single_ik ? "single IK" : "multi IK");
    // What the reports say, counted here.
    EvaluationWorkspace workspace(problem);
    EvaluationOptions options;
    options.single_ik = single_ik;
    std::vector<std::uint64_t> unreachable(3), colliding(3);
    std::map<BlockingTally::Pair, BlockingTally::PairCount> pairs;
    int best_cost = 1 << 30;
    std::uint64_t best_index = 0;
    for (std::uint64_t index = 0; index < n; ++index) {
      GraspReport report;
      evaluate(problem, workspace, problem.grid().at(index), options, &report);
      ASSERT_FALSE(report.score.feasible());
      if (report.score.constraint_cost < best_cost) {
        best_cost = report.score.constraint_cost;
        best_index = index;
      }
      std::vector<BlockingTally::Pair> seen;
      for (std::size_t w = 0; w < 3; ++w) {
        const WaypointReport& wp = report.waypoints[w];
        unreachable[w] += wp.status == WaypointStatus::unreachable;
        if (wp.status != WaypointStatus::colliding) continue;
        ++colliding[w];
        const BlockingTally::Pair pair{wp.pair.body, wp.pair.other, wp.pair.other_is_obstacle};
        ++pairs[pair].waypoints;
        if (std::find(seen.begin(), seen.end(), pair) == seen.end()) seen.push_back(pair);
      }
      for (const auto& pair : seen) ++pairs[pair].grasps;
    }
    // Waypoint 1 blocks every grasp; waypoint 2 every one too, out of reach or in the block.
    EXPECT_EQ(unreachable[1], n);
    EXPECT_EQ(unreachable[2] + colliding[2], n);
    EXPECT_GT(colliding[2], 0u);

    const std::vector<std::string> records = records_of(problem, single_ik);
    const BlockingTally tally = tally_of(problem, order, records, 1, single_ik, n);
    EXPECT_EQ(tally.grasps(), n);
    EXPECT_EQ(tally.infeasible(), n);
    EXPECT_EQ(tally.unreachable(), unreachable);
    EXPECT_EQ(tally.colliding(), colliding);
    EXPECT_EQ(tally.cut(), std::vector<std::uint64_t>(2, 0));
    EXPECT_EQ(tally.approach_failed(), 0u);
    EXPECT_EQ(tally.gripper_cannot_hold(), 0u);
    ASSERT_EQ(tally.pairs().size(), pairs.size());
    for (const auto& [pair, count] : pairs) {
      ASSERT_TRUE(tally.pairs().count(pair));
      EXPECT_EQ(tally.pairs().at(pair).grasps, count.grasps);
      EXPECT_EQ(tally.pairs().at(pair).waypoints, count.waypoints);
      // Every blocking pair is the block against a moving body.
      EXPECT_EQ(problem.collision_model().cell().obstacles()[static_cast<std::size_t>(std::get<1>(pair))].name, "block");
    }
    ASSERT_TRUE(tally.nearest_miss());
    EXPECT_EQ(tally.nearest_miss()->constraint_cost, best_cost);
    EXPECT_EQ(tally.nearest_miss()->grid_index, best_index);

    // Any order of the grasps, any batches, any number of threads: the same tally.
    std::vector<std::uint64_t> shuffled = order;
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(7));
    const BlockingTally other = tally_of(problem, shuffled, records, 3, single_ik, 7);
    EXPECT_EQ(other.unreachable(), tally.unreachable());
    EXPECT_EQ(other.colliding(), tally.colliding());
    ASSERT_EQ(other.pairs().size(), tally.pairs().size());
    for (const auto& [pair, count] : tally.pairs()) {
      EXPECT_EQ(other.pairs().at(pair).grasps, count.grasps);
      EXPECT_EQ(other.pairs().at(pair).waypoints, count.waypoints);
    }
    EXPECT_EQ(other.nearest_miss()->grid_index, tally.nearest_miss()->grid_index);
  }
}

TEST(Blocking, CountsCutSegmentsAndSkipsWhatIsNotTallied) {
  // Waypoints both free, a plate between them in the pipe's way: only the motion collides.
  const Scenario scenario(
      "  - {name: plate, box: {size_mm: [20, 400, 300]}, pose: {position_mm: [1850, -500, 600], rpy_deg: [0, 0, 0]}}\n",
      "  - {position_mm: [1500, -500, 600], rpy_deg: [0, 0, 0]}\n"
      "  - {position_mm: [2000, -500, 600], rpy_deg: [0, 0, 0]}\n");
  const Problem& problem = scenario.problem();
  const std::uint64_t n = problem.grid().size();
  const std::vector<std::string> records = records_of(problem, false);
  std::uint64_t cut = 0, feasible = 0;
  EvaluationWorkspace workspace(problem);
  for (std::uint64_t index = 0; index < n; ++index) {
    GraspReport report;
    evaluate(problem, workspace, problem.grid().at(index), {}, &report);
    cut += report.cut_segments.size();
    feasible += report.score.feasible();
  }
  // Every other grasp left out: an empty record is not tallied.
  std::vector<frame::GridGrasp> grasps;
  std::vector<std::string_view> views;
  std::uint64_t cut_even = 0;
  for (std::uint64_t index = 0; index < n; ++index) {
    grasps.push_back(problem.grid().at(index));
    views.push_back(index % 2 == 0 ? std::string_view(records[index]) : std::string_view());
    if (index % 2 != 0) continue;
    const auto record = decode_evaluation(records[index], problem.robot().joint_count());
    if (!record->cut_segments.empty()) cut_even += record->cut_segments[0];
  }
  BlockingTally tally(problem);
  tally.add(grasps, views);
  EXPECT_EQ(tally.grasps(), (n + 1) / 2);
  EXPECT_EQ(tally.cut()[0], cut_even);
  BlockingTally all(problem);
  std::vector<std::string_view> every(records.begin(), records.end());
  all.add(grasps, every);
  EXPECT_GT(cut, 0u);
  EXPECT_EQ(all.cut()[0], cut);
  EXPECT_EQ(all.grasps() - all.infeasible(), feasible);
}

}  // namespace
}  // namespace pipegrasp::evaluate

// The evaluator's wrapped search (turn variants share their checks, the pruned search of
// wrapped_path.hpp) against the dense reference (every variant checked on its own, the dense
// pass over every edge) on random grasps of Pipe1 on the UR10e, whose ±360° joints give up to
// 256 IK solutions per waypoint, and on the ABB IRB 2400: the same scores to the bit, the same
// paths, the same per-waypoint verdicts (the report's count of collision-free solutions is the
// dense search's count of variants checked one by one) and the same lower bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>

#include "evaluate/evaluator.hpp"
#include "support/three_turn_ur10e.hpp"

namespace pipegrasp::evaluate {
namespace {

struct Pipe1 {
  parse::Order order;
  std::unique_ptr<collision::Cell> cell;
  std::unique_ptr<kinematics::Robot> robot;
  std::unique_ptr<Problem> problem;

  explicit Pipe1(const std::string& order_file)
      : order(parse::load_order(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / order_file, PIPEGRASP_SOURCE_DIR)) {
    cell = std::make_unique<collision::Cell>(collision::Cell::load(order.cell_file, order.allowed_root));
    kinematics::RobotLoadOptions options;
    options.allowed_root = order.allowed_root;
    options.world_T_mount = cell->robot_mount();
    robot = std::make_unique<kinematics::Robot>(kinematics::Robot::load(order.robot_file, options));
    problem = std::make_unique<Problem>(order, *robot, *cell);
  }
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_score(const GraspScore& a, const GraspScore& b, std::uint64_t index) {
  ASSERT_EQ(a.constraint_cost, b.constraint_cost) << "grasp " << index;
  ASSERT_EQ(bits(a.total), bits(b.total)) << "grasp " << index;
  for (std::size_t k = 0; k < kObjectiveCount; ++k) ASSERT_EQ(bits(a.objectives[k]), bits(b.objectives[k])) << "grasp " << index;
}

struct Tally {
  int feasible = 0, infeasible = 0, with_report = 0, unreachable = 0;
};

// `grasps` random grasps of the order's grid whose every waypoint is reachable, every
// `report_every`th also with a report; and the first grasps/4 unreachable ones (settled before
// any search, and on the UR10e 99% of the grid).
Tally compare(const std::string& order_file, int grasps, int report_every, std::uint64_t seed) {
  const Pipe1 pipe1(order_file);
  const Problem& problem = *pipe1.problem;
  EvaluationWorkspace wrapped(problem), dense(problem);
  EvaluationOptions dense_options;
  dense_options.search = IkGraphSearch::dense;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::uint64_t> pick(0, problem.grid().size() - 1);
  Tally tally;
  for (int k = 0; k < grasps;) {
    const std::uint64_t index = pick(random);
    const frame::GridGrasp g = problem.grid().at(index);
    const double bound = lower_bound(problem, wrapped, g);
    if (bound == GraspScore::kInfinityCost && ++tally.unreachable > grasps / 4) continue;
    EXPECT_EQ(bits(bound), bits(lower_bound(problem, dense, g, IkGraphSearch::dense))) << "grasp " << index;
    if (bound != GraspScore::kInfinityCost) ++k;
    const Evaluation a = evaluate(problem, wrapped, g);
    const Evaluation b = evaluate(problem, dense, g, dense_options);
    expect_same_score(a.score, b.score, index);
    const EvaluationDetail da = last_detail(wrapped), db = last_detail(dense);
    EXPECT_TRUE(std::equal(da.path.begin(), da.path.end(), db.path.begin(), db.path.end())) << "grasp " << index;
    EXPECT_TRUE(std::equal(da.waypoints.begin(), da.waypoints.end(), db.waypoints.begin(), db.waypoints.end()))
        << "grasp " << index;
    EXPECT_TRUE(std::equal(da.cut_segments.begin(), da.cut_segments.end(), db.cut_segments.begin(),
                           db.cut_segments.end()))
        << "grasp " << index;
    ++(a.score.feasible() ? tally.feasible : tally.infeasible);
    if (bound == GraspScore::kInfinityCost || k % report_every != 0) continue;
    GraspReport ra, rb;
    evaluate(problem, wrapped, g, {}, &ra);
    evaluate(problem, dense, g, dense_options, &rb);
    expect_same_score(ra.score, rb.score, index);
    EXPECT_EQ(ra.waypoints.size(), rb.waypoints.size());
    for (std::size_t i = 0; i < ra.waypoints.size() && i < rb.waypoints.size(); ++i) {
      EXPECT_EQ(ra.waypoints[i].ik_solutions, rb.waypoints[i].ik_solutions) << "grasp " << index << " waypoint " << i;
      EXPECT_EQ(ra.waypoints[i].free_solutions, rb.waypoints[i].free_solutions) << "grasp " << index << " waypoint " << i;
      EXPECT_EQ(ra.waypoints[i].status, rb.waypoints[i].status) << "grasp " << index << " waypoint " << i;
      EXPECT_EQ(ra.waypoints[i].joints, rb.waypoints[i].joints) << "grasp " << index << " waypoint " << i;
    }
    EXPECT_EQ(ra.cut_segments.size(), rb.cut_segments.size()) << "grasp " << index;
    ++tally.with_report;
  }
  std::cout << order_file << ": " << grasps << " reachable grasps (" << tally.feasible << " feasible), "
            << tally.unreachable << " unreachable, " << tally.with_report << " also with a report\n";
  return tally;
}

// Checking every variant of the UR10e's grasps on its own is slow (about 0.1 s of CPU a
// reachable grasp): the suite compares 100, PIPEGRASP_UR10E_GRASPS=1000 in the environment 1000.
TEST(WrappedSearch, SameResultsAsCheckingEveryVariantOnTheUr10e) {
  const char* asked = std::getenv("PIPEGRASP_UR10E_GRASPS");
  const int grasps = asked ? std::max(1, std::atoi(asked)) : 100;
  const Tally tally = compare("bench/orders/pipe1-ur10e.yaml", grasps, 20, 20);
  EXPECT_GT(tally.feasible, grasps / 2);
  EXPECT_GT(tally.infeasible, 0);
}

TEST(WrappedSearch, SameResultsAsCheckingEveryVariantOnTheAbb) {
  const Tally tally = compare("jobs/pipe1.yaml", 1000, 10, 21);
  EXPECT_GT(tally.feasible, 30);
  EXPECT_GT(tally.infeasible, 100);
}

// A free carriage (jobs/nightly/pipe1-transfer.yaml): a layer holds the arm's solutions at every
// carriage position in reach, the wrapped search groups them by position.
TEST(WrappedSearch, SameResultsAsCheckingEveryVariantWithAFreeCarriage) {
  const Tally tally = compare("jobs/nightly/pipe1-transfer.yaml", 12, 6, 22);
  EXPECT_GT(tally.infeasible + tally.feasible, 0);
}

// A UR10e whose joints turn ±3π: more variants than solve_ik lists, so that the lower bound
// cannot build its graph from the IK's branches and solves again with the truncated lists.
TEST(WrappedSearch, LowerBoundWithTruncatedIkListsEqualsTheDenseBound) {
  const Pipe1 pipe1("bench/orders/pipe1-ur10e.yaml");
  kinematics::RobotLoadOptions options;
  options.world_T_mount = pipe1.cell->robot_mount();
  const kinematics::Robot wide = test::ur10e_with_three_turns(options);
  const Problem problem(pipe1.order, wide, *pipe1.cell);
  EvaluationWorkspace wrapped(problem), dense(problem);
  std::mt19937_64 random(23);
  std::uniform_int_distribution<std::uint64_t> pick(0, problem.grid().size() - 1);
  int reachable = 0;
  for (int k = 0; k < 20000 && reachable < 8; ++k) {
    const std::uint64_t index = pick(random);
    const frame::GridGrasp g = problem.grid().at(index);
    const double bound = lower_bound(problem, wrapped, g);
    if (bound == GraspScore::kInfinityCost) continue;
    ++reachable;
    EXPECT_EQ(bits(bound), bits(lower_bound(problem, dense, g, IkGraphSearch::dense))) << "grasp " << index;
  }
  EXPECT_EQ(reachable, 8);
}

// The transfer order needs the rail: its optimum (recorded in jobs/benchmark/known_optima.yaml)
// is feasible with the carriage free, and out of reach with it locked where the robot_mount is.
TEST(Rail, TheTransferNeedsTheCarriageToTravel) {
  Pipe1 transfer("jobs/nightly/pipe1-transfer.yaml");
  ASSERT_TRUE(transfer.order.carriage.free);
  const frame::GridGrasp optimum{0, 8, 13, 1};  // S1:80:-50:180 on the 10 mm × 10° grid
  ASSERT_EQ(transfer.problem->grid().label(transfer.problem->pipe(), optimum), "S1:80:-50:180");
  EvaluationWorkspace free_workspace(*transfer.problem);
  GraspReport report;
  const Evaluation free = evaluate(*transfer.problem, free_workspace, optimum, {}, &report);
  ASSERT_TRUE(free.score.feasible());
  double lowest = 1e9, highest = -1e9;
  for (const auto& waypoint : report.waypoints) {
    ASSERT_EQ(waypoint.joints.size(), 7u);
    lowest = std::min(lowest, waypoint.joints[6]);
    highest = std::max(highest, waypoint.joints[6]);
  }
  EXPECT_GE(highest - lowest, 1.0) << "the carriage travels with the pipe";

  ProblemSettings locked = transfer.problem->settings();
  locked.carriage = parse::CarriageSettings{};
  const Problem at_mount(locked, *transfer.robot, *transfer.cell);
  EXPECT_EQ(at_mount.robot().joint_count(), 6u);
  EvaluationWorkspace locked_workspace(at_mount);
  const Evaluation stuck = evaluate(at_mount, locked_workspace, optimum);
  EXPECT_FALSE(stuck.score.feasible());
  // No grasp of the grid at all: every one has a waypoint out of reach of the locked mount.
  for (std::uint64_t k = 0; k < at_mount.grid().size(); k += 7) {
    EXPECT_EQ(lower_bound(at_mount, locked_workspace, at_mount.grid().at(k)), GraspScore::kInfinityCost) << k;
  }
}

}  // namespace
}  // namespace pipegrasp::evaluate

// The Pareto front on a coarse grid of the paper's Pipe1 (jobs/pipe1.yaml on 10 mm × 10°, 9,432 grasps):
// exactly the non-dominated set of every grasp's evaluated objective vector, whatever the
// threads and blocks; the per-objective bounds it prunes with never exceed what an evaluation
// finds.

#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "optimise/pareto.hpp"
#include "pipe1_problem.hpp"

namespace pipegrasp::optimise {
namespace {

using evaluate::ObjectiveVector;

// Every grasp's evaluation, in grid order.
std::vector<evaluate::GraspScore> evaluate_every_grasp(const evaluate::Problem& problem) {
  evaluate::EvaluationWorkspace workspace(problem);
  std::vector<evaluate::GraspScore> scores;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
    scores.push_back(evaluate::evaluate(problem, workspace, problem.grid().at(i)).score);
  }
  return scores;
}

std::set<std::uint64_t> indices(const evaluate::Problem& problem, const ParetoResult& r) {
  std::set<std::uint64_t> out;
  for (const RankedGrasp& g : r.front) out.insert(problem.grid().index_of(g.grasp));
  return out;
}

TEST(Dominance, IsStrictAndExact) {
  const ObjectiveVector a{{1, 2, 3}};
  EXPECT_FALSE(dominates(a, a));  // equal vectors dominate neither way
  EXPECT_TRUE(dominates(a, ObjectiveVector{{1, 2, 4}}));
  EXPECT_FALSE(dominates(ObjectiveVector{{1, 2, 4}}, a));
  EXPECT_FALSE(dominates(a, ObjectiveVector{{0, 5, 5}}));  // better in one, worse in another
  EXPECT_FALSE(dominates(ObjectiveVector{{0, 5, 5}}, a));
  const double up = std::nextafter(2.0, 3.0);  // one unit in the last place decides
  EXPECT_TRUE(dominates(a, ObjectiveVector{{1, up, 3}}));
  EXPECT_FALSE(dominates(ObjectiveVector{{1, up, 3}}, a));
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(dominates(a, ObjectiveVector{{1, 2, inf}}));
  EXPECT_FALSE(dominates(ObjectiveVector{{1, 2, inf}}, ObjectiveVector{{1, 2, inf}}));
}

TEST(ParetoFront, EqualsTheBruteForceOverEveryGrasp) {
  const test::Pipe1Problem coarse = test::coarse_pipe1();
  const evaluate::Problem& problem = coarse.problem();
  const frame::GraspGrid& grid = problem.grid();
  const std::vector<evaluate::GraspScore> scores = evaluate_every_grasp(problem);

  // The bounds hold for every feasible grasp, objective by objective; O2's is its value.
  evaluate::EvaluationWorkspace workspace(problem);
  std::uint64_t feasible = 0, tight_o1 = 0;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    const ObjectiveVector bound = evaluate::objective_lower_bounds(problem, workspace, grid.at(i));
    if (!scores[i].feasible()) continue;
    ++feasible;
    const ObjectiveVector& value = scores[i].objectives;
    for (std::size_t k = 0; k < value.size(); ++k) EXPECT_LE(bound[k], value[k]) << grid.label(problem.pipe(), grid.at(i));
    EXPECT_EQ(bound[evaluate::Objective::deformation], value[evaluate::Objective::deformation]);
    if (bound[evaluate::Objective::joint_motion] == value[evaluate::Objective::joint_motion]) ++tight_o1;
  }
  ASSERT_GT(feasible, 20u);
  EXPECT_GT(tight_o1, 0u);  // the bound is the cheapest O1 path, often the chosen one

  // The brute force: every feasible grasp that no feasible grasp dominates.
  std::set<std::uint64_t> expected;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    if (!scores[i].feasible()) continue;
    bool dominated = false;
    for (std::uint64_t j = 0; j < grid.size() && !dominated; ++j) {
      dominated = scores[j].feasible() && dominates(scores[j].objectives, scores[i].objectives);
    }
    if (!dominated) expected.insert(i);
  }
  ASSERT_GT(expected.size(), 1u);

  ParetoSettings settings;
  settings.threads = 1;
  settings.block_size = 16;
  const ParetoResult reference = pareto_front(problem, settings);
  EXPECT_EQ(indices(problem, reference), expected);
  EXPECT_EQ(reference.feasible + (reference.evaluated - reference.feasible) + reference.skipped, reference.reachable);
  EXPECT_GT(reference.skipped, 0u);  // the bounds prune
  for (const RankedGrasp& g : reference.front) {
    const evaluate::GraspScore& s = scores[grid.index_of(g.grasp)];
    EXPECT_EQ(g.score.objectives, s.objectives);
    EXPECT_EQ(g.score.total, s.total);
  }
  for (std::size_t i = 1; i < reference.front.size(); ++i) {
    EXPECT_LE(reference.front[i - 1].score.total, reference.front[i].score.total);
  }

  // Threads and blocks change what each block prunes against, never the front or its order.
  for (const auto& [threads, block] : {std::pair{2, 16}, std::pair{3, 1}, std::pair{2, 1000}}) {
    SCOPED_TRACE(std::to_string(threads) + " threads, blocks of " + std::to_string(block));
    settings.threads = threads;
    settings.block_size = block;
    const ParetoResult r = pareto_front(problem, settings);
    ASSERT_EQ(r.front.size(), reference.front.size());
    for (std::size_t i = 0; i < r.front.size(); ++i) {
      EXPECT_EQ(grid.index_of(r.front[i].grasp), grid.index_of(reference.front[i].grasp));
      EXPECT_EQ(r.front[i].score.objectives, reference.front[i].score.objectives);
    }
    EXPECT_EQ(r.reachable, reference.reachable);
    if (block == 16) {
      EXPECT_EQ(r.skipped, reference.skipped);
      EXPECT_EQ(r.evaluated, reference.evaluated);
    }
  }
}

}  // namespace
}  // namespace pipegrasp::optimise

// The exhaustive search on a coarse grid of the paper's Pipe1 (jobs/pipe1.yaml on 10 mm × 10°,
// 9,432 grasps): the optimum and the near-optimal list of evaluating every grasp, the same
// counts for any number of threads; and the evaluator's check_vertices_first, which it uses
// before it has an incumbent, changes no evaluation.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "optimise/exhaustive.hpp"
#include "pipe1_problem.hpp"

namespace pipegrasp::optimise {
namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(Exhaustive, FindsTheOptimumOfEveryGraspWithTheSameCountsOnAnyThreads) {
  const test::Pipe1Problem coarse = test::coarse_pipe1();
  const evaluate::Problem& problem = coarse.problem();
  evaluate::EvaluationWorkspace workspace(problem);
  double best = evaluate::GraspScore::kInfinityCost;
  std::vector<double> totals(problem.grid().size(), evaluate::GraspScore::kInfinityCost);
  std::uint64_t reachable = 0;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
    const frame::GridGrasp g = problem.grid().at(i);
    if (evaluate::lower_bound(problem, workspace, g) < evaluate::GraspScore::kInfinityCost) ++reachable;
    const evaluate::GraspScore score = evaluate::evaluate(problem, workspace, g).score;
    if (!score.feasible()) continue;
    totals[i] = score.total;
    best = std::min(best, score.total);
  }
  ASSERT_LT(best, evaluate::GraspScore::kInfinityCost);
  ExhaustiveSettings settings;
  std::vector<ExhaustiveResult> results;
  for (int threads : {1, 2}) {
    settings.threads = threads;
    results.push_back(exhaustive(problem, settings));
  }
  const ExhaustiveResult& r = results.front();
  ASSERT_TRUE(r.found);
  EXPECT_EQ(bits(r.best.score.total), bits(best));
  EXPECT_EQ(r.reachable, reachable);
  std::uint64_t near = 0;
  for (double total : totals) near += total <= best * (1 + settings.near_optimum) ? 1 : 0;
  EXPECT_EQ(r.near_optimal.size(), near);
  for (const RankedGrasp& g : r.near_optimal) {
    EXPECT_EQ(bits(g.score.total), bits(totals[problem.grid().index_of(g.grasp)]));
  }
  const ExhaustiveResult& two = results.back();
  EXPECT_EQ(two.full_evaluations, r.full_evaluations);
  EXPECT_EQ(two.bounded, r.bounded);
  EXPECT_EQ(bits(two.best.score.total), bits(r.best.score.total));
  ASSERT_EQ(two.near_optimal.size(), r.near_optimal.size());
  for (std::size_t k = 0; k < r.near_optimal.size(); ++k) {
    EXPECT_EQ(problem.grid().index_of(two.near_optimal[k].grasp), problem.grid().index_of(r.near_optimal[k].grasp));
  }
}

// Every reachable grasp evaluated with and without check_vertices_first, for feasibility only
// and in full: the same score to the bit and, when feasible, the same path.
TEST(Exhaustive, CheckingVerticesFirstChangesNoEvaluation) {
  const test::Pipe1Problem coarse = test::coarse_pipe1();
  const evaluate::Problem& problem = coarse.problem();
  evaluate::EvaluationWorkspace lazy(problem), eager(problem);
  int feasible = 0, infeasible = 0;
  for (bool feasibility_only : {false, true}) {
    evaluate::EvaluationOptions options;
    options.feasibility_only = feasibility_only;
    evaluate::EvaluationOptions first = options;
    first.check_vertices_first = true;
    for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
      const frame::GridGrasp g = problem.grid().at(i);
      if (evaluate::lower_bound(problem, lazy, g) == evaluate::GraspScore::kInfinityCost) continue;
      const evaluate::GraspScore a = evaluate::evaluate(problem, lazy, g, options).score;
      const evaluate::GraspScore b = evaluate::evaluate(problem, eager, g, first).score;
      ASSERT_EQ(a.feasible(), b.feasible()) << "grasp " << i;
      if (!feasibility_only || a.feasible()) {
        ASSERT_EQ(a.constraint_cost, b.constraint_cost) << "grasp " << i;
      }
      ASSERT_EQ(bits(a.total), bits(b.total)) << "grasp " << i;
      for (std::size_t k = 0; k < evaluate::kObjectiveCount; ++k) ASSERT_EQ(bits(a.objectives[k]), bits(b.objectives[k]));
      const evaluate::EvaluationDetail da = evaluate::last_detail(lazy), db = evaluate::last_detail(eager);
      EXPECT_TRUE(std::equal(da.path.begin(), da.path.end(), db.path.begin(), db.path.end())) << "grasp " << i;
      ++(a.feasible() ? feasible : infeasible);
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

}  // namespace
}  // namespace pipegrasp::optimise

#include <gtest/gtest.h>

#include <set>

#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

using test::expect_same_result;
using test::Synthetic;

// One configuration of each algorithm, as the run-level contract applies to all of them.
std::vector<parse::OptimiserSettings> every_algorithm(std::uint32_t seed) {
  std::vector<parse::OptimiserSettings> all;
  for (const char* strategy : {"str1", "str2", "str3"}) all.push_back(test::bees_set7(strategy, seed));
  parse::OptimiserSettings g;
  g.algorithm = "ga";
  g.seed = seed;
  g.max_iterations = 45;
  g.ga = {34, 0.3};
  all.push_back(g);
  parse::OptimiserSettings p = g;
  p.algorithm = "pso";
  p.pso = {34, 0.5};
  all.push_back(p);
  return all;
}

std::string name(const parse::OptimiserSettings& s) {
  return s.algorithm == "bees" ? "bees " + s.strategy : s.algorithm;
}

TEST(OptimiserRun, SameSeedSameResultAndTrace) {
  const Synthetic problem;
  for (const parse::OptimiserSettings& s : every_algorithm(17)) {
    SCOPED_TRACE(name(s));
    const OptimiserResult a = optimise(problem.frame, problem.grid, s, problem.evaluator());
    const OptimiserResult b = optimise(problem.frame, problem.grid, s, problem.evaluator());
    expect_same_result(a, b);
    parse::OptimiserSettings other = s;
    other.seed = 18;
    const OptimiserResult c = optimise(problem.frame, problem.grid, other, problem.evaluator());
    bool differs = c.evaluations != a.evaluations;
    for (std::size_t i = 0; i < a.trace.size() && !differs; ++i) differs = !(a.trace[i].best == c.trace[i].best);
    EXPECT_TRUE(differs);
  }
}

// The caller may evaluate a batch in any order on any number of threads.
TEST(OptimiserRun, BatchPartitioningDoesNotChangeTheRun) {
  const Synthetic problem;
  for (const parse::OptimiserSettings& s : every_algorithm(29)) {
    SCOPED_TRACE(name(s));
    const OptimiserResult a = optimise(problem.frame, problem.grid, s, problem.evaluator());
    const OptimiserResult b = optimise(problem.frame, problem.grid, s, problem.reversed_two_threads());
    expect_same_result(a, b);
  }
}

// A bounded score for every grasp that cannot beat its cutoff (the harshest the contract
// allows) steers each algorithm exactly as the exact score: the same grasps generated, the same
// result and trace. BA recruits and PSO positions have cutoffs; the GA sends none.
TEST(OptimiserRun, BoundedScoresDoNotChangeTheRun) {
  const Synthetic problem;
  for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    for (const parse::OptimiserSettings& s : every_algorithm(seed)) {
      SCOPED_TRACE(name(s) + " seed " + std::to_string(seed));
      std::vector<std::uint64_t> exact_generated, bounded_generated;
      auto recorder = [&](std::vector<std::uint64_t>& out) {
        return [&problem, &out](int, std::span<const Candidate> c) {
          for (const Candidate& x : c) out.push_back(problem.grid.index_of(x.grasp));
        };
      };
      int bounded = 0;
      const OptimiserResult a = optimise(problem.frame, problem.grid, s, problem.evaluator(), recorder(exact_generated));
      const OptimiserResult b =
          optimise(problem.frame, problem.grid, s, problem.bounding(&bounded), recorder(bounded_generated));
      expect_same_result(a, b);
      EXPECT_FALSE(b.score.bounded);
      EXPECT_EQ(exact_generated, bounded_generated);
      if (s.algorithm == "ga") {
        EXPECT_EQ(bounded, 0);
      } else {
        EXPECT_GT(bounded, 0);
      }
    }
  }
}

// `evaluations` counts distinct grasps; none is ever sent twice; each iteration makes at most
// one call; the trace counts add up.
TEST(OptimiserRun, DistinctEvaluationCountIsExact) {
  const Synthetic problem;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    for (const parse::OptimiserSettings& s : every_algorithm(seed)) {
      SCOPED_TRACE(name(s));
      std::vector<std::uint64_t> sent;
      int calls = 0;
      std::set<std::uint64_t> generated;
      std::uint64_t generated_count = 0;
      const OptimiserResult r = optimise(problem.frame, problem.grid, s, problem.evaluator(&sent, &calls),
                                         [&](int, std::span<const Candidate> c) {
                                           for (const Candidate& x : c) generated.insert(problem.grid.index_of(x.grasp));
                                           generated_count += c.size();
                                         });
      const std::set<std::uint64_t> distinct(sent.begin(), sent.end());
      EXPECT_EQ(distinct.size(), sent.size()) << "a grasp was evaluated twice";
      EXPECT_EQ(r.evaluations, sent.size());
      EXPECT_EQ(distinct, generated);
      EXPECT_EQ(r.generated, generated_count);
      EXPECT_LE(calls, r.iterations);
      ASSERT_EQ(r.trace.size(), static_cast<std::size_t>(r.iterations));
      EXPECT_EQ(r.trace.back().evaluations, r.evaluations);
      EXPECT_EQ(r.trace.back().generated, r.generated);
      for (std::size_t i = 1; i < r.trace.size(); ++i) {
        EXPECT_GE(r.trace[i].evaluations, r.trace[i - 1].evaluations);
        // The best so far never gets worse.
        evaluate::GraspScore now, before;
        now.constraint_cost = r.trace[i].best_constraint_cost;
        now.total = r.trace[i].best_total;
        before.constraint_cost = r.trace[i - 1].best_constraint_cost;
        before.total = r.trace[i - 1].best_total;
        EXPECT_FALSE(evaluate::better(before, now));
      }
      // The result's best is the best of everything evaluated.
      for (std::uint64_t index : distinct) {
        EXPECT_FALSE(evaluate::better(problem.score(problem.grid.at(index)), r.score));
      }
    }
  }
}

TEST(OptimiserRun, StopsWhenTheTargetIsReached) {
  const Synthetic problem;
  for (parse::OptimiserSettings s : every_algorithm(4)) {
    SCOPED_TRACE(name(s));
    s.max_iterations = 200;
    s.target_cost = Synthetic::kOptimalCost;
    const OptimiserResult r = optimise(problem.frame, problem.grid, s, problem.evaluator());
    ASSERT_TRUE(r.reached_target);
    EXPECT_LT(r.iterations, 200);
    EXPECT_TRUE(reaches_target(r.score, 10.0));
    EXPECT_LE(r.trace.back().best_total, 10.01);
    // It stopped at the first iteration that reached the band.
    for (std::size_t i = 0; i + 1 < r.trace.size(); ++i) EXPECT_GT(r.trace[i].best_total, 10.01);

    // A target no grasp reaches: the run goes to max_iterations.
    s.target_cost = 5.0;
    s.max_iterations = 30;
    const OptimiserResult all = optimise(problem.frame, problem.grid, s, problem.evaluator());
    EXPECT_FALSE(all.reached_target);
    EXPECT_EQ(all.iterations, 30);
  }
}

TEST(OptimiserRun, TargetBandIsPlusMinusOnePerMille) {
  evaluate::GraspScore s;
  s.constraint_cost = 0;
  s.total = 10.01;
  EXPECT_TRUE(reaches_target(s, 10.0));
  s.total = 10.0101;
  EXPECT_FALSE(reaches_target(s, 10.0));
  s.total = 9.5;  // better than the "known" optimum: stop too
  EXPECT_TRUE(reaches_target(s, 10.0));
  s.constraint_cost = 1;
  s.total = 0;
  EXPECT_FALSE(reaches_target(s, 10.0));
}

TEST(OptimiserRun, RefusesOtherAlgorithms) {
  const Synthetic problem;
  parse::OptimiserSettings s;
  s.algorithm = "exhaustive";
  EXPECT_THROW(optimise(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
  s.algorithm = "annealing";
  EXPECT_THROW(optimise(problem.frame, problem.grid, s, problem.evaluator()), std::invalid_argument);
}

// An order with no feasible grasp still gives an answer: the least infeasible grasp.
TEST(OptimiserRun, AllInfeasibleGivesTheLeastViolatingGrasp) {
  const Synthetic problem;
  const BatchEvaluator infeasible = [&](std::span<const frame::GridGrasp> g, std::span<const double>,
                                        std::span<evaluate::GraspScore> out) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      out[i].constraint_cost = 1 + std::abs(g[i].len_index - 40) / 10 + g[i].section;
    }
  };
  for (const parse::OptimiserSettings& s : every_algorithm(8)) {
    SCOPED_TRACE(name(s));
    const OptimiserResult r = optimise(problem.frame, problem.grid, s, infeasible);
    EXPECT_FALSE(r.score.feasible());
    EXPECT_EQ(r.score.constraint_cost, 1);
    EXPECT_EQ(r.best.section, 0);
  }
}

}  // namespace
}  // namespace pipegrasp::optimise

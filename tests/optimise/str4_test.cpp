// The Bees Algorithm's Str4 on a real problem (jobs/pipe1.yaml): the same run on any number of
// threads, evaluations only where evaluate::lower_bound lets a recruit beat its site, and the
// certified optimum reached.

#include <gtest/gtest.h>

#include "evaluate/parallel.hpp"
#include "pipe1_problem.hpp"
#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

// jobs/benchmark/known_optima.yaml
constexpr double kPipe1Optimum = 6.221723501984922;

struct Str4Run {
  OptimiserResult result;
  std::vector<std::pair<frame::GridGrasp, double>> with_cutoff;  ///< grasps sent with a finite cutoff
};

Str4Run run_str4(const evaluate::Problem& problem, std::uint32_t seed, int threads) {
  evaluate::ParallelEvaluator parallel(problem, threads);
  Str4Run run;
  parse::OptimiserSettings s = test::bees_set7("str4", seed);
  s.target_cost = kPipe1Optimum;
  run.result = optimise(
      problem.pipe(), problem.grid(), s,
      [&](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
          std::span<evaluate::GraspScore> scores) {
        for (std::size_t i = 0; i < grasps.size(); ++i) {
          if (cutoffs[i] < evaluate::GraspScore::kInfinityCost) run.with_cutoff.emplace_back(grasps[i], cutoffs[i]);
        }
        parallel.evaluate(grasps, cutoffs, scores);
      },
      {}, [&](std::span<const frame::GridGrasp> grasps, std::span<double> bounds) { parallel.lower_bounds(grasps, bounds); });
  return run;
}

TEST(Str4, SameRunOnAnyThreadCountEvaluatingOnlyWhatItsBoundsAllow) {
  const test::Pipe1Problem pipe1;
  const evaluate::Problem& problem = pipe1.problem();
  evaluate::EvaluationWorkspace workspace(problem);
  for (std::uint32_t seed : {51u, 52u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Str4Run one = run_str4(problem, seed, 1);
    const Str4Run three = run_str4(problem, seed, 3);
    test::expect_same_result(one.result, three.result);
    EXPECT_EQ(one.result.bounds, three.result.bounds);
    EXPECT_TRUE(one.result.reached_target);
    EXPECT_GT(one.result.bounds, one.result.evaluations);
    ASSERT_FALSE(one.with_cutoff.empty());
    for (const auto& [g, cutoff] : one.with_cutoff) {
      EXPECT_LT(evaluate::lower_bound(problem, workspace, g), cutoff) << problem.grid().label(problem.pipe(), g);
    }
  }
}

}  // namespace
}  // namespace pipegrasp::optimise

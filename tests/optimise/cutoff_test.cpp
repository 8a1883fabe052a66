// The optimisers' cutoffs on a real problem: the Bees Algorithm and PSO take the same path
// through jobs/pipe1.yaml whether the evaluator stops at the cutoffs or ignores them.

#include <gtest/gtest.h>

#include "pipe1_problem.hpp"
#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

class RealProblem {
 public:
  RealProblem() : workspace_(pipe1_.problem()) {}

  const evaluate::Problem& problem() const { return pipe1_.problem(); }

  /// Evaluates with each grasp's cutoff when `honour_cutoffs`, else in full; counts the
  /// bounded scores it returns.
  BatchEvaluator evaluator(bool honour_cutoffs, int* bounded) {
    return [this, honour_cutoffs, bounded](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                                           std::span<evaluate::GraspScore> scores) {
      evaluate::EvaluationOptions options;
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        options.cutoff = honour_cutoffs ? cutoffs[i] : evaluate::GraspScore::kInfinityCost;
        scores[i] = evaluate::evaluate(problem(), workspace_, grasps[i], options).score;
        if (scores[i].bounded) ++*bounded;
      }
    };
  }

 private:
  test::Pipe1Problem pipe1_;
  evaluate::EvaluationWorkspace workspace_;
};

TEST(Cutoffs, BoundedEvaluationsLeaveBeesAndPsoRunsUnchanged) {
  RealProblem real;
  const evaluate::Problem& problem = real.problem();
  std::vector<parse::OptimiserSettings> runs;
  for (std::uint32_t seed : {1u, 2u, 3u}) runs.push_back(test::bees_set7("str3", seed));
  parse::OptimiserSettings pso;
  pso.algorithm = "pso";
  pso.seed = 1;
  pso.max_iterations = 15;
  pso.pso = {34, 0.5};
  runs.push_back(pso);
  for (const parse::OptimiserSettings& s : runs) {
    SCOPED_TRACE(s.algorithm + " seed " + std::to_string(s.seed));
    int bounded = 0, never = 0;
    const OptimiserResult with = optimise(problem.pipe(), problem.grid(), s, real.evaluator(true, &bounded));
    const OptimiserResult without = optimise(problem.pipe(), problem.grid(), s, real.evaluator(false, &never));
    test::expect_same_result(with, without);
    EXPECT_EQ(with.score.objectives, without.score.objectives);
    EXPECT_GT(bounded, 0);
    EXPECT_EQ(never, 0);
  }
}

}  // namespace
}  // namespace pipegrasp::optimise

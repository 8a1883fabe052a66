// The optimisers' cutoffs on a real problem: the Bees Algorithm and PSO take the same path
// through jobs/pipe1.yaml whether the evaluator stops at the cutoffs or ignores them.

#include <gtest/gtest.h>

#include <filesystem>

#include "synthetic.hpp"

namespace pipegrasp::optimise {
namespace {

class RealProblem {
 public:
  RealProblem()
      : order_(parse::load_order(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml")),
        cell_(collision::Cell::load(order_.cell_file, order_.allowed_root)),
        robot_(kinematics::Robot::load(order_.robot_file, robot_options(order_, cell_))),
        problem_(order_, robot_, cell_),
        workspace_(problem_) {}

  const evaluate::Problem& problem() const { return problem_; }

  /// Evaluates with each grasp's cutoff when `honour_cutoffs`, else in full; counts the
  /// bounded scores it returns.
  BatchEvaluator evaluator(bool honour_cutoffs, int* bounded) {
    return [this, honour_cutoffs, bounded](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                                           std::span<evaluate::GraspScore> scores) {
      evaluate::EvaluationOptions options;
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        options.cutoff = honour_cutoffs ? cutoffs[i] : evaluate::GraspScore::kInfinityCost;
        scores[i] = evaluate::evaluate(problem_, workspace_, grasps[i], options).score;
        if (scores[i].bounded) ++*bounded;
      }
    };
  }

 private:
  static kinematics::RobotLoadOptions robot_options(const parse::Order& order, const collision::Cell& cell) {
    kinematics::RobotLoadOptions options;
    options.allowed_root = order.allowed_root;
    options.world_T_mount = cell.robot_mount();
    return options;
  }

  parse::Order order_;
  collision::Cell cell_;
  kinematics::Robot robot_;
  evaluate::Problem problem_;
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

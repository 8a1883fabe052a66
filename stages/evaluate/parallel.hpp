#pragma once
// Evaluates a batch of grasps on several threads, one EvaluationWorkspace per thread, kept
// between batches. Scores land at the index of their grasp, so the outcome does not depend on
// the number of threads or on which thread evaluated which grasp.

#include <memory>
#include <span>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::evaluate {

class ParallelEvaluator {
 public:
  ParallelEvaluator(const Problem& problem, int threads, EvaluationOptions options = {});
  ~ParallelEvaluator();

  /// scores[i] = evaluate(grasps[i]).score for every i.
  void evaluate(std::span<const frame::GridGrasp> grasps, std::span<GraspScore> scores);
  int threads() const noexcept { return static_cast<int>(workspaces_.size()); }

 private:
  const Problem& problem_;
  EvaluationOptions options_;
  std::vector<std::unique_ptr<EvaluationWorkspace>> workspaces_;
};

}  // namespace pipegrasp::evaluate

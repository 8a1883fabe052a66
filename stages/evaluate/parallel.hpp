#pragma once
// Evaluates a batch of grasps on several threads, one EvaluationWorkspace per thread, kept
// between batches. Scores land at the index of their grasp, so the outcome does not depend on
// the number of threads or on which thread evaluated which grasp.

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::evaluate {

class ParallelEvaluator {
 public:
  ParallelEvaluator(const Problem& problem, int threads, EvaluationOptions options = {});
  ~ParallelEvaluator();

  /// scores[i] = evaluate(grasps[i]).score for every i, with the options' cutoff, or with
  /// cutoffs[i] when `cutoffs` is not empty (then it has one entry per grasp).
  void evaluate(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                std::span<GraspScore> scores);
  /// Called on the evaluating thread right after grasps[i] was evaluated, with i and the
  /// evaluation's detail (see last_detail); calls for different i may run concurrently.
  using DetailSink = std::function<void(std::size_t i, const EvaluationDetail& detail)>;
  /// As above, and hands every evaluation's detail to `sink`.
  void evaluate(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                std::span<GraspScore> scores, const DetailSink& sink);
  /// bounds[i] = lower_bound(grasps[i]) for every i (the spans have the same size): an
  /// optimise::BatchBounder.
  void lower_bounds(std::span<const frame::GridGrasp> grasps, std::span<double> bounds);
  /// Calls task(i, workspace) for every i < count, spread over the threads, each with the
  /// workspace of the thread it runs on; calls for different i may run concurrently.
  void for_each(std::size_t count, const std::function<void(std::size_t i, EvaluationWorkspace& workspace)>& task);
  int threads() const noexcept { return static_cast<int>(workspaces_.size()); }

 private:
  const Problem& problem_;
  EvaluationOptions options_;
  std::vector<std::unique_ptr<EvaluationWorkspace>> workspaces_;
};

}  // namespace pipegrasp::evaluate

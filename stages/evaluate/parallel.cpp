#include "evaluate/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace pipegrasp::evaluate {

ParallelEvaluator::ParallelEvaluator(const Problem& problem, int threads, EvaluationOptions options)
    : problem_(problem), options_(options) {
  for (int t = 0; t < std::max(1, threads); ++t) {
    workspaces_.push_back(std::make_unique<EvaluationWorkspace>(problem));
  }
}

ParallelEvaluator::~ParallelEvaluator() = default;

void ParallelEvaluator::evaluate(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                                 std::span<GraspScore> scores) {
  evaluate(grasps, cutoffs, scores, DetailSink{});
}

void ParallelEvaluator::evaluate(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                                 std::span<GraspScore> scores, const DetailSink& sink) {
  for_each(grasps.size(), [&](std::size_t i, EvaluationWorkspace& workspace) {
    EvaluationOptions options = options_;
    if (!cutoffs.empty()) options.cutoff = cutoffs[i];
    scores[i] = pipegrasp::evaluate::evaluate(problem_, workspace, grasps[i], options).score;
    if (sink) sink(i, last_detail(workspace));
  });
}

void ParallelEvaluator::lower_bounds(std::span<const frame::GridGrasp> grasps, std::span<double> bounds) {
  for_each(grasps.size(), [&](std::size_t i, EvaluationWorkspace& workspace) {
    bounds[i] = lower_bound(problem_, workspace, grasps[i]);
  });
}

void ParallelEvaluator::for_each(std::size_t count,
                                 const std::function<void(std::size_t i, EvaluationWorkspace& workspace)>& task) {
  std::atomic<std::size_t> next{0};
  auto worker = [&](EvaluationWorkspace& workspace) {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) task(i, workspace);
  };
  const std::size_t helpers = std::min(workspaces_.size(), std::max<std::size_t>(count, 1)) - 1;
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < helpers; ++t) pool.emplace_back(worker, std::ref(*workspaces_[t + 1]));
  worker(*workspaces_[0]);
  for (auto& thread : pool) thread.join();
}

}  // namespace pipegrasp::evaluate

#pragma once
// Internal to pipegrasp_optimise: what every optimiser run shares — the memo of scores by grid
// index, the one batch per iteration, the best grasp so far, the trace and the stopping rule.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "optimise/optimiser.hpp"

namespace pipegrasp::optimise::detail {

/// Strict total order on (score, grid index): Deb's rules first, then the lower grid index.
inline bool ranks_before(const evaluate::GraspScore& a, std::uint64_t a_index,
                         const evaluate::GraspScore& b, std::uint64_t b_index) noexcept {
  if (evaluate::better(a, b)) return true;
  if (evaluate::better(b, a)) return false;
  return a_index < b_index;
}

/// The cutoff a grasp gets when it matters only if it beats `incumbent`: the incumbent's total
/// when feasible (an infeasible incumbent bounds nothing).
inline double cutoff_beating(const evaluate::GraspScore& incumbent) noexcept {
  return incumbent.feasible() ? incumbent.total : evaluate::GraspScore::kInfinityCost;
}

/// The best grasp evaluated so far in a run, by ranks_before.
class BestGrasp {
 public:
  /// Keeps `grasp` when it ranks before the best so far (or is the first).
  void offer(const frame::GridGrasp& grasp, std::uint64_t index, const evaluate::GraspScore& score) noexcept {
    if (score.bounded || (have_ && !ranks_before(score, index, score_, index_))) return;
    have_ = true;
    grasp_ = grasp;
    index_ = index;
    score_ = score;
  }
  /// cutoff_beating() of the best so far: kInfinityCost before a feasible grasp is found.
  double cutoff() const noexcept { return have_ ? cutoff_beating(score_) : evaluate::GraspScore::kInfinityCost; }
  bool reaches(const std::optional<double>& target_cost) const noexcept {
    return have_ && target_cost && reaches_target(score_, *target_cost);
  }
  TraceEntry trace_entry(int iteration, std::uint64_t evaluations, std::uint64_t generated) const noexcept {
    return TraceEntry{iteration, evaluations, generated, score_.total, score_.constraint_cost, grasp_};
  }
  /// The result's best, score and the run's counts.
  OptimiserResult result(int iterations, std::uint64_t evaluations, std::uint64_t generated, bool reached_target,
                         std::vector<TraceEntry> trace) const {
    OptimiserResult r;
    r.best = grasp_;
    r.score = score_;
    r.iterations = iterations;
    r.evaluations = evaluations;
    r.generated = generated;
    r.reached_target = reached_target;
    r.trace = std::move(trace);
    return r;
  }

 private:
  bool have_ = false;
  frame::GridGrasp grasp_;
  std::uint64_t index_ = 0;
  evaluate::GraspScore score_;
};

class Run {
 public:
  Run(const frame::GraspGrid& grid, const parse::OptimiserSettings& settings,
      const BatchEvaluator& evaluate, const GenerationObserver& observer, const BatchBounder& bound = {})
      : grid_(grid), settings_(settings), evaluate_(evaluate), observer_(observer), bound_(bound) {}

  /// Scores one iteration's generated grasps: the unseen ones (each once, with the largest of
  /// their cutoffs) go to the evaluator in a single batch, the rest come from the memo. Ends
  /// the iteration: updates the best grasp and appends a trace entry. Returns the scores
  /// parallel to `candidates`. `cutoffs` is empty (no cutoffs) or parallel to `candidates`.
  std::vector<evaluate::GraspScore> evaluate_iteration(const std::vector<Candidate>& candidates,
                                                       const std::vector<double>& cutoffs = {});

  /// True once max_iterations iterations have run or the target has been reached.
  bool done() const noexcept;
  int iteration() const noexcept { return iteration_; }
  const BestGrasp& best() const noexcept { return best_; }
  /// Whether grid grasp `index` has been sent to the evaluator in this run.
  bool scored(std::uint64_t index) const noexcept { return memo_.contains(index); }

  /// The lower bounds of `grasps` (parallel to them), from the BatchBounder: those not bounded
  /// before in this run go to it in one call, each once, in order of first appearance.
  std::vector<double> bounds(std::span<const frame::GridGrasp> grasps);

  OptimiserResult result() &&;

 private:
  const frame::GraspGrid& grid_;
  const parse::OptimiserSettings& settings_;
  const BatchEvaluator& evaluate_;
  const GenerationObserver& observer_;
  const BatchBounder& bound_;
  std::unordered_map<std::uint64_t, evaluate::GraspScore> memo_;
  std::unordered_map<std::uint64_t, double> bound_memo_;
  int iteration_ = 0;
  std::uint64_t generated_ = 0;
  bool reached_target_ = false;
  BestGrasp best_;
  std::vector<TraceEntry> trace_;
  // Scratch reused between iterations.
  std::vector<frame::GridGrasp> batch_;
  std::vector<std::uint64_t> batch_indices_;
  std::vector<double> batch_cutoffs_;
  std::vector<evaluate::GraspScore> batch_scores_;
};

}  // namespace pipegrasp::optimise::detail

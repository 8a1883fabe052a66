#include "optimise/detail/run.hpp"

#include <cmath>
#include <unordered_map>

namespace pipegrasp::optimise {

namespace detail {

std::vector<evaluate::GraspScore> Run::evaluate_iteration(const std::vector<Candidate>& candidates,
                                                          const std::vector<double>& cutoffs) {
  ++iteration_;
  generated_ += candidates.size();
  if (observer_) observer_(iteration_, candidates);

  // Grasps without a usable memo entry (none, or a bound below the cutoff now needed), each
  // once, in order of first appearance with the largest of their cutoffs: the batch's content
  // and order depend only on the run, never on the caller. The evaluator gets the next double
  // up: a grasp exactly at the incumbent's total might still become the best by its lower
  // grid index, so only a bound above it may stand in for its score.
  batch_.clear();
  batch_indices_.clear();
  batch_cutoffs_.clear();
  std::vector<std::uint64_t> indices(candidates.size());
  std::unordered_map<std::uint64_t, std::size_t> fresh;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    indices[i] = grid_.index_of(candidates[i].grasp);
    const double cutoff = cutoffs.empty() || !(cutoffs[i] < evaluate::GraspScore::kInfinityCost)
                              ? evaluate::GraspScore::kInfinityCost
                              : std::nextafter(cutoffs[i], evaluate::GraspScore::kInfinityCost);
    const auto [at, inserted] = fresh.emplace(indices[i], batch_.size());
    if (inserted) {
      batch_.push_back(candidates[i].grasp);
      batch_indices_.push_back(indices[i]);
      batch_cutoffs_.push_back(cutoff);
    } else {
      batch_cutoffs_[at->second] = std::max(batch_cutoffs_[at->second], cutoff);
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    const auto known = memo_.find(batch_indices_[i]);
    if (known != memo_.end() && !(known->second.bounded && known->second.total < batch_cutoffs_[i])) continue;
    batch_[kept] = batch_[i];
    batch_indices_[kept] = batch_indices_[i];
    batch_cutoffs_[kept++] = batch_cutoffs_[i];
  }
  batch_.resize(kept);
  batch_indices_.resize(kept);
  batch_cutoffs_.resize(kept);
  if (!batch_.empty()) {
    batch_scores_.assign(batch_.size(), evaluate::GraspScore{});
    evaluate_(std::span<const frame::GridGrasp>(batch_), std::span<const double>(batch_cutoffs_),
              std::span<evaluate::GraspScore>(batch_scores_));
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      memo_.insert_or_assign(batch_indices_[i], batch_scores_[i]);
      best_.offer(batch_[i], batch_indices_[i], batch_scores_[i]);
    }
  }

  std::vector<evaluate::GraspScore> scores;
  scores.reserve(candidates.size());
  for (std::uint64_t index : indices) scores.push_back(memo_.at(index));

  if (best_.reaches(settings_.target_cost)) reached_target_ = true;
  trace_.push_back(best_.trace_entry(iteration_, memo_.size(), generated_));
  return scores;
}

std::vector<double> Run::bounds(std::span<const frame::GridGrasp> grasps) {
  std::vector<frame::GridGrasp> fresh;
  std::vector<std::uint64_t> fresh_indices;
  for (const frame::GridGrasp& g : grasps) {
    const std::uint64_t index = grid_.index_of(g);
    if (bound_memo_.emplace(index, 0.0).second) {
      fresh.push_back(g);
      fresh_indices.push_back(index);
    }
  }
  if (!fresh.empty()) {
    std::vector<double> fresh_bounds(fresh.size(), 0.0);
    bound_(std::span<const frame::GridGrasp>(fresh), std::span<double>(fresh_bounds));
    for (std::size_t i = 0; i < fresh.size(); ++i) bound_memo_[fresh_indices[i]] = fresh_bounds[i];
  }
  std::vector<double> out;
  out.reserve(grasps.size());
  for (const frame::GridGrasp& g : grasps) out.push_back(bound_memo_.at(grid_.index_of(g)));
  return out;
}

bool Run::done() const noexcept {
  return reached_target_ || iteration_ >= settings_.max_iterations;
}

OptimiserResult Run::result() && {
  OptimiserResult r = best_.result(iteration_, memo_.size(), generated_, reached_target_, std::move(trace_));
  r.bounds = bound_memo_.size();
  return r;
}

}  // namespace detail
}  // namespace pipegrasp::optimise

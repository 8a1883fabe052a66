#include "optimise/pareto.hpp"

#include <algorithm>

#include "optimise/detail/parallel_for.hpp"

namespace pipegrasp::optimise {
namespace {

using evaluate::GraspScore;
using evaluate::ObjectiveVector;

bool dominated_by_any(const std::vector<RankedGrasp>& front, const ObjectiveVector& v) noexcept {
  return std::any_of(front.begin(), front.end(), [&](const RankedGrasp& f) { return dominates(f.score.objectives, v); });
}

// Adds `point` to the non-dominated set `front` unless a member dominates it, and drops the
// members it dominates.
void add_to_front(std::vector<RankedGrasp>& front, const RankedGrasp& point) {
  if (dominated_by_any(front, point.score.objectives)) return;
  std::erase_if(front, [&](const RankedGrasp& f) { return dominates(point.score.objectives, f.score.objectives); });
  front.push_back(point);
}

}  // namespace

bool dominates(const ObjectiveVector& a, const ObjectiveVector& b) noexcept {
  bool less = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!(a[k] <= b[k])) return false;
    less = less || a[k] < b[k];
  }
  return less;
}

ParetoResult pareto_front(const evaluate::Problem& problem, const ParetoSettings& settings) {
  const frame::GraspGrid& grid = problem.grid();
  ParetoResult result;
  result.grid_size = grid.size();
  std::vector<evaluate::EvaluationWorkspace> workspaces = detail::workspaces(problem, settings.threads);
  const std::span<evaluate::EvaluationWorkspace> pool(workspaces);
  std::vector<ObjectiveVector> bounds(grid.size());
  detail::parallel_for(pool, grid.size(), [&](evaluate::EvaluationWorkspace& ws, std::size_t i) {
    bounds[i] = evaluate::objective_lower_bounds(problem, ws, grid.at(i));
  });
  // Visiting good compromises first finds the members that dominate most of the grid early.
  const ObjectiveVector& w = problem.weights();
  std::vector<double> weighted(grid.size());
  std::vector<std::uint64_t> order;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    if (bounds[i][0] >= GraspScore::kInfinityCost) continue;  // out of reach: every bound is infinite
    double sum = 0;
    for (std::size_t k = 0; k < w.size(); ++k) sum += w[k] * bounds[i][k];
    weighted[i] = sum;
    order.push_back(i);
  }
  result.reachable = order.size();
  std::sort(order.begin(), order.end(), [&](std::uint64_t a, std::uint64_t b) {
    return weighted[a] != weighted[b] ? weighted[a] < weighted[b] : a < b;
  });

  evaluate::EvaluationOptions options;
  options.feasibility_only = true;  // an infeasible grasp is never on the front
  std::vector<RankedGrasp> front;
  std::vector<std::uint8_t> skip;
  std::vector<GraspScore> scores;
  const auto block = static_cast<std::size_t>(std::max(1, settings.block_size));
  for (std::size_t start = 0; start < order.size(); start += block) {
    const std::size_t count = std::min(block, order.size() - start);
    skip.assign(count, 0);
    scores.assign(count, {});
    detail::parallel_for(pool, count, [&](evaluate::EvaluationWorkspace& ws, std::size_t k) {
      const std::uint64_t index = order[start + k];
      if (dominated_by_any(front, bounds[index])) {
        skip[k] = 1;
        return;
      }
      scores[k] = evaluate::evaluate(problem, ws, grid.at(index), options).score;
    });
    for (std::size_t k = 0; k < count; ++k) {
      if (skip[k]) {
        ++result.skipped;
        continue;
      }
      ++result.evaluated;
      if (!scores[k].feasible()) continue;
      ++result.feasible;
      add_to_front(front, {grid.at(order[start + k]), scores[k]});
    }
  }
  std::sort(front.begin(), front.end(), [&](const RankedGrasp& a, const RankedGrasp& b) {
    return a.score.total != b.score.total ? a.score.total < b.score.total
                                          : grid.index_of(a.grasp) < grid.index_of(b.grasp);
  });
  result.front = std::move(front);
  return result;
}

}  // namespace pipegrasp::optimise

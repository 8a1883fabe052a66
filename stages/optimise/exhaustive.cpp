#include "optimise/exhaustive.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include "optimise/detail/parallel_for.hpp"

namespace pipegrasp::optimise {
namespace {

using evaluate::EvaluationWorkspace;
using evaluate::GraspScore;

using detail::parallel_for;

std::uint64_t find_root(std::vector<std::uint64_t>& parent, std::uint64_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void survey(const evaluate::Problem& problem, std::span<EvaluationWorkspace> pool, const std::vector<double>& bounds,
            ExhaustiveResult& result) {
  const frame::GraspGrid& grid = problem.grid();
  const std::uint64_t size = grid.size();
  std::vector<std::uint8_t> feasible(size, 0);
  parallel_for(pool, size, [&](EvaluationWorkspace& ws, std::size_t i) {
    if (bounds[i] >= GraspScore::kInfinityCost) return;
    evaluate::EvaluationOptions options;
    options.feasibility_only = true;
    feasible[i] = evaluate::evaluate(problem, ws, grid.at(i), options).score.feasible() ? 1 : 0;
  });
  // Regions with θ merged: one node per (section, len, φ).
  std::vector<std::uint64_t> parent(size / 2);
  std::iota(parent.begin(), parent.end(), 0);
  auto node = [&](const frame::GridGrasp& g) { return grid.index_of({g.section, g.len_index, g.phi_index, 0}) / 2; };
  auto join = [&](std::uint64_t a, std::uint64_t b) {
    parent[find_root(parent, a)] = find_root(parent, b);
  };
  const frame::PipeFrame& pipe = problem.pipe();
  for (std::uint64_t i = 0; i < size; ++i) {
    if (!feasible[i]) continue;
    ++result.feasible;
    const frame::GridGrasp g = grid.at(i);
    auto link = [&](frame::GridGrasp other) {
      if (feasible[grid.index_of(other)]) join(node(g), node(other));
    };
    link({g.section, g.len_index, g.phi_index, 1 - g.theta_index});
    if (g.len_index + 1 < grid.len_count(g.section)) link({g.section, g.len_index + 1, g.phi_index, g.theta_index});
    link({g.section, g.len_index, (g.phi_index + 1) % grid.phi_count(), g.theta_index});
    const bool at_start = g.len_index == 0, at_end = g.len_index + 1 == grid.len_count(g.section);
    for (bool start : {true, false}) {
      if ((start && !at_start) || (!start && !at_end)) continue;
      for (const frame::SectionEnd& end : pipe.neighbours(g.section, start)) {
        const int len_index = end.at_start ? 0 : grid.len_count(end.section) - 1;
        link({end.section, len_index, g.phi_index, g.theta_index});
      }
    }
  }
  std::vector<std::uint64_t> sizes(parent.size(), 0);
  for (std::uint64_t i = 0; i < size; ++i) {
    if (feasible[i]) ++sizes[find_root(parent, i / 2)];
  }
  for (std::uint64_t s : sizes) {
    if (s > 0) result.region_sizes.push_back(s);
  }
  std::sort(result.region_sizes.rbegin(), result.region_sizes.rend());
  result.surveyed = true;
}

}  // namespace

ExhaustiveResult exhaustive(const evaluate::Problem& problem, const ExhaustiveSettings& settings) {
  const frame::GraspGrid& grid = problem.grid();
  ExhaustiveResult result;
  result.grid_size = grid.size();
  // One workspace per thread for both phases: a workspace is built once, not per block.
  std::vector<EvaluationWorkspace> pool = detail::workspaces(problem, settings.threads);
  std::vector<double> bounds(grid.size());
  parallel_for(std::span(pool), grid.size(), [&](EvaluationWorkspace& ws, std::size_t i) {
    bounds[i] = evaluate::lower_bound(problem, ws, grid.at(i));
  });
  std::vector<std::uint64_t> order;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    if (bounds[i] < GraspScore::kInfinityCost) order.push_back(i);
  }
  result.reachable = order.size();
  std::sort(order.begin(), order.end(), [&](std::uint64_t a, std::uint64_t b) {
    return bounds[a] != bounds[b] ? bounds[a] < bounds[b] : a < b;
  });

  const double slack = 1.0 + settings.near_optimum;
  double incumbent = GraspScore::kInfinityCost;
  std::vector<RankedGrasp> evaluated;  // feasible, fully evaluated
  std::vector<evaluate::Evaluation> block_results;
  const auto block = static_cast<std::size_t>(std::max(1, settings.block_size));
  for (std::size_t start = 0; start < order.size(); start += block) {
    const double limit = incumbent < GraspScore::kInfinityCost ? incumbent * slack : incumbent;
    if (bounds[order[start]] > limit) break;  // and so are all later ones
    const std::size_t count = std::min(block, order.size() - start);
    block_results.assign(count, {});
    evaluate::EvaluationOptions options;
    options.cutoff = limit < GraspScore::kInfinityCost ? std::nextafter(limit, GraspScore::kInfinityCost) : limit;
    options.feasibility_only = true;  // an infeasible grasp's Cost(C) is never used here
    // Until a feasible grasp is found there is no cutoff, and an evaluation's outcome does not
    // depend on what it checks first: checking every vertex first leaves every result and count
    // as they are and saves the searches that failing vertices found one by one would repeat
    // (on Pipe3 the first 55,000 grasps in bound order are infeasible). With a cutoff it could
    // change which evaluations the cutoff stops, so it is not used there.
    options.check_vertices_first = limit == GraspScore::kInfinityCost;
    parallel_for(std::span(pool), count, [&](EvaluationWorkspace& ws, std::size_t k) {
      const std::uint64_t index = order[start + k];
      if (bounds[index] > limit) return;  // left default: not evaluated
      block_results[k] = evaluate::evaluate(problem, ws, grid.at(index), options);
    });
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint64_t index = order[start + k];
      if (bounds[index] > limit) continue;
      const evaluate::Evaluation& e = block_results[k];
      if (e.score.bounded) {
        ++result.bounded;
        continue;
      }
      ++result.full_evaluations;
      if (!e.score.feasible()) continue;
      evaluated.push_back({grid.at(index), e.score});
      incumbent = std::min(incumbent, e.score.total);
    }
  }
  std::sort(evaluated.begin(), evaluated.end(), [&](const RankedGrasp& a, const RankedGrasp& b) {
    return a.score.total != b.score.total ? a.score.total < b.score.total
                                          : grid.index_of(a.grasp) < grid.index_of(b.grasp);
  });
  if (!evaluated.empty()) {
    result.found = true;
    result.best = evaluated.front();
    for (const RankedGrasp& r : evaluated) {
      if (r.score.total <= result.best.score.total * slack) result.near_optimal.push_back(r);
    }
  }
  if (settings.survey) survey(problem, pool, bounds, result);
  return result;
}

}  // namespace pipegrasp::optimise

#pragma once
// Internal to pipegrasp_optimise: the grid-wide loops of the exhaustive search and the Pareto
// front, one evaluation workspace per thread.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <span>
#include <thread>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::optimise::detail {

/// Runs body(workspace, i) for i in [0, count) on one thread per workspace, thread t with
/// workspaces[t]; items are handed out in chunks from a shared counter. Outputs must be written
/// per item, so the result does not depend on which thread ran which item. A small batch (the
/// exhaustive search's blocks of 64 evaluations) goes item by item, so that the threads finish
/// it together: the next batch waits for the last of them.
template <typename Body>
void parallel_for(std::span<evaluate::EvaluationWorkspace> workspaces, std::size_t count, Body&& body) {
  constexpr std::size_t kChunk = 256;
  const std::size_t chunk = std::clamp<std::size_t>(count / (64 * workspaces.size()), 1, kChunk);
  std::atomic<std::size_t> next{0};
  auto worker = [&](evaluate::EvaluationWorkspace& workspace) {
    for (std::size_t start; (start = next.fetch_add(chunk)) < count;) {
      for (std::size_t i = start; i < std::min(count, start + chunk); ++i) body(workspace, i);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workspaces.size(); ++t) pool.emplace_back(worker, std::ref(workspaces[t]));
  worker(workspaces[0]);
  for (auto& thread : pool) thread.join();
}

/// `threads` (at least one) workspaces of `problem`.
inline std::vector<evaluate::EvaluationWorkspace> workspaces(const evaluate::Problem& problem, int threads) {
  std::vector<evaluate::EvaluationWorkspace> out;
  out.reserve(static_cast<std::size_t>(std::max(1, threads)));
  for (int t = 0; t < std::max(1, threads); ++t) out.emplace_back(problem);
  return out;
}

}  // namespace pipegrasp::optimise::detail

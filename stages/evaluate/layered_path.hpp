#pragma once
// Cheapest path through a layered graph (the paper's §4.3 IK graph): layer i holds the
// collision-free IK solutions of waypoint i, every vertex of layer i−1 connects to every
// vertex of layer i, and a path takes one vertex per layer.
//
// Vertex v of layer i (i ≥ 1) costs vertex_cost(i, v); an edge u → v into layer i costs
// edge_cost(i, u, v). The paper runs Dijkstra once per vertex of the first layer; because the
// graph is a DAG in layer order, one forward pass (dynamic programming over the layers)
// reaches the same optimum in O(Σ kᵢ₋₁·kᵢ). dijkstra_layered_path is the paper's method, kept
// as the reference the tests compare against.
//
// Ties are broken deterministically: the lowest vertex index in each layer wins.

#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <span>
#include <vector>

namespace pipegrasp::evaluate {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Scratch for the forward pass, reused between calls (no allocation once grown).
struct LayeredPathWorkspace {
  std::vector<double> cost;  ///< best cost to each vertex, by global vertex index
  std::vector<int> parent;   ///< previous vertex (global index) on that best path
};

/// Forward pass over the layers. `layer_begin` has one entry per layer plus a final end (global
/// vertex indices of each layer are layer_begin[i] … layer_begin[i+1]−1); every layer must be
/// non-empty. Edges for which `usable(i, u, v)` is false are skipped (u, v local indices).
/// Fills `path` (one local vertex index per layer) and returns the path cost, or returns
/// kInfinity (path untouched) when no path exists.
template <typename VertexCost, typename EdgeCost, typename Usable>
double shortest_layered_path(std::span<const int> layer_begin, VertexCost&& vertex_cost,
                             EdgeCost&& edge_cost, Usable&& usable, LayeredPathWorkspace& ws,
                             std::span<int> path) {
  const std::size_t layers = layer_begin.size() - 1;
  const auto total = static_cast<std::size_t>(layer_begin[layers]);
  ws.cost.assign(total, kInfinity);
  ws.parent.assign(total, -1);
  for (int v = layer_begin[0]; v < layer_begin[1]; ++v) ws.cost[static_cast<std::size_t>(v)] = 0;
  for (std::size_t i = 1; i < layers; ++i) {
    const int prev_begin = layer_begin[i - 1], begin = layer_begin[i], end = layer_begin[i + 1];
    for (int v = begin; v < end; ++v) {
      double best = kInfinity;
      int best_parent = -1;
      for (int u = prev_begin; u < begin; ++u) {
        const double reach = ws.cost[static_cast<std::size_t>(u)];
        if (reach == kInfinity) continue;
        if (!usable(static_cast<int>(i), u - prev_begin, v - begin)) continue;
        const double c = reach + edge_cost(static_cast<int>(i), u - prev_begin, v - begin);
        if (c < best) {
          best = c;
          best_parent = u;
        }
      }
      if (best_parent >= 0) {
        ws.cost[static_cast<std::size_t>(v)] = best + vertex_cost(static_cast<int>(i), v - begin);
        ws.parent[static_cast<std::size_t>(v)] = best_parent;
      }
    }
  }
  const int last_begin = layer_begin[layers - 1];
  int best_end = -1;
  double best = kInfinity;
  for (int v = last_begin; v < layer_begin[layers]; ++v) {
    if (ws.cost[static_cast<std::size_t>(v)] < best) {
      best = ws.cost[static_cast<std::size_t>(v)];
      best_end = v;
    }
  }
  if (best_end < 0) return kInfinity;
  int v = best_end;
  for (std::size_t i = layers; i-- > 0;) {
    path[i] = v - layer_begin[i];
    v = ws.parent[static_cast<std::size_t>(v)];
  }
  return best;
}

/// The paper's method: Dijkstra from each vertex of the first layer to any vertex of the last,
/// keeping the cheapest. Same contract as shortest_layered_path; for tests only (allocates).
double dijkstra_layered_path(std::span<const int> layer_begin,
                             const std::function<double(int, int)>& vertex_cost,
                             const std::function<double(int, int, int)>& edge_cost,
                             const std::function<bool(int, int, int)>& usable,
                             std::vector<int>& path);

}  // namespace pipegrasp::evaluate

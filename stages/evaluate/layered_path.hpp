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
//
// The lazy search (lazy_layered_search) finds the cheapest path through the vertices and edges
// that pass a check (a collision check, in the evaluator), checking only what a candidate path
// runs through: search the graph with every unchecked vertex and edge taken as passing, check
// the path's vertices and then its edges in layer order, drop the first that fails and search
// again, until the cheapest path passes or no path is left. Each vertex and edge is checked at
// most once (LazyGraph remembers). Every search's cost is a lower bound on the final one,
// because checks only ever remove vertices and edges; a caller may stop on it. When no path is
// left, count_cut_layers() says which layer pairs every remaining path would have to cross on a
// failing edge.

#include <cstddef>
#include <cstdint>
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

// ----- the lazy search -----------------------------------------------------------------------

/// What is known of a vertex or an edge: nothing yet, or the outcome of its one check.
enum class CheckState : std::uint8_t { unknown, passes, fails };

/// The checks a lazy search has made on one layered graph. Reused between graphs: reset() keeps
/// its storage, so a warm LazyGraph does not allocate.
class LazyGraph {
 public:
  /// A graph of the layers `layer_begin` (as shortest_layered_path takes them), nothing
  /// checked. The span must stay valid while the graph is used.
  void reset(std::span<const int> layer_begin) {
    layers_ = layer_begin;
    const std::size_t n = layer_begin.size() - 1;
    vertex_.assign(static_cast<std::size_t>(layer_begin[n]), CheckState::unknown);
    edge_begin_.assign(n + 1, 0);
    std::size_t edges = 0;
    for (std::size_t i = 1; i < n; ++i) {
      edge_begin_[i] = edges;
      edges += static_cast<std::size_t>(width(i - 1)) * static_cast<std::size_t>(width(i));
    }
    edge_.assign(edges, CheckState::unknown);
  }
  std::span<const int> layers() const noexcept { return layers_; }
  std::size_t layer_count() const noexcept { return layers_.size() - 1; }
  int width(std::size_t i) const noexcept { return layers_[i + 1] - layers_[i]; }
  /// Vertex v of layer i.
  CheckState& vertex(std::size_t i, int v) noexcept { return vertex_[static_cast<std::size_t>(layers_[i] + v)]; }
  /// The edge from vertex u of layer i − 1 to vertex v of layer i (i ≥ 1).
  CheckState& edge(std::size_t i, int u, int v) noexcept {
    return edge_[edge_begin_[i] + static_cast<std::size_t>(u * width(i) + v)];
  }
  /// Whether vertex v of layer i passes; checks it with check(i, v) → bool unless known.
  template <typename Check>
  bool vertex_passes(std::size_t i, int v, Check&& check) {
    CheckState& state = vertex(i, v);
    if (state == CheckState::unknown) state = check(i, v) ? CheckState::passes : CheckState::fails;
    return state == CheckState::passes;
  }
  /// Whether edge u → v into layer i passes; checks it with check(i, u, v) → bool unless known.
  template <typename Check>
  bool edge_passes(std::size_t i, int u, int v, Check&& check) {
    CheckState& state = edge(i, u, v);
    if (state == CheckState::unknown) state = check(i, u, v) ? CheckState::passes : CheckState::fails;
    return state == CheckState::passes;
  }
  /// Neither end nor the edge itself is known to fail.
  bool usable(std::size_t i, int u, int v) noexcept {
    return vertex(i - 1, u) != CheckState::fails && vertex(i, v) != CheckState::fails &&
           edge(i, u, v) != CheckState::fails;
  }

 private:
  std::span<const int> layers_;
  std::vector<CheckState> vertex_;
  std::vector<CheckState> edge_;
  std::vector<std::size_t> edge_begin_;
};

/// The lazy search on any graph that remembers its checks as LazyGraph does (LazyGraph,
/// WrappedGraph in wrapped_path.hpp): search(path, first_layer) → cost fills `path` with the
/// cheapest path through the vertices and edges not known to fail and returns its cost
/// (kInfinity: none); first_layer is the first layer whose costs may have changed since its
/// previous call (0 on the first call). Otherwise as lazy_layered_search.
template <typename Graph, typename Search, typename VertexCheck, typename EdgeCheck, typename Stop>
double lazy_search(Graph& graph, Search&& search, VertexCheck&& vertex_check, EdgeCheck&& edge_check, Stop&& stop,
                   std::span<int> path, bool* stopped) {
  const std::size_t n = graph.layer_count();
  if (stopped) *stopped = false;
  std::size_t first_layer = 0;
  while (true) {
    const double cost = search(path, first_layer);
    if (cost == kInfinity) return kInfinity;
    if (stop(cost)) {
      if (stopped) *stopped = true;
      return cost;
    }
    std::size_t failed = n;  // the layer of the first vertex, then edge, that fails
    for (std::size_t i = 0; i < n && failed == n; ++i) {
      if (!graph.vertex_passes(i, path[i], vertex_check)) failed = i;
    }
    for (std::size_t i = 1; i < n && failed == n; ++i) {
      if (!graph.edge_passes(i, path[i - 1], path[i], edge_check)) failed = i;
    }
    if (failed == n) return cost;
    first_layer = failed;
  }
}

/// The cheapest path of `graph` through vertices and edges that pass vertex_check(i, v) and
/// edge_check(i, u, v) (both → bool, each called at most once per vertex or edge over the
/// graph's life, as LazyGraph remembers), with the costs of shortest_layered_path. Fills `path`
/// and returns its cost; kInfinity when no path passes. After each search, stop(cost) → bool
/// may end the search on that lower bound: then `*stopped` is set and the bound is returned
/// (path undefined).
template <typename VertexCost, typename EdgeCost, typename VertexCheck, typename EdgeCheck, typename Stop>
double lazy_layered_search(LazyGraph& graph, VertexCost&& vertex_cost, EdgeCost&& edge_cost, VertexCheck&& vertex_check,
                           EdgeCheck&& edge_check, Stop&& stop, LayeredPathWorkspace& ws, std::span<int> path,
                           bool* stopped) {
  auto usable = [&](int i, int u, int v) { return graph.usable(static_cast<std::size_t>(i), u, v); };
  auto search = [&](std::span<int> p, std::size_t) {
    return shortest_layered_path(graph.layers(), vertex_cost, edge_cost, usable, ws, p);
  };
  return lazy_search(graph, search, vertex_check, edge_check, stop, path, stopped);
}

/// The layer pairs that no path can cross, once every vertex of `graph` (a LazyGraph or a
/// WrappedGraph) is checked: forward
/// reachability over the passing vertices through passing edges (unknown edges are checked
/// with edge_check(i, u, v), in the order v, then u, until one reaches v); where it dies at layer
/// i, the pair i − 1 → i is cut, on_cut(i) is called and reachability restarts from layer i's
/// passing vertices. Returns the number of cut pairs. `reachable` is scratch.
template <typename Graph, typename EdgeCheck, typename OnCut>
int count_cut_layers(Graph& graph, EdgeCheck&& edge_check, OnCut&& on_cut, std::vector<std::uint8_t>& reachable) {
  const std::span<const int> layers = graph.layers();
  const std::size_t n = graph.layer_count();
  reachable.assign(static_cast<std::size_t>(layers[n]), 0);
  auto restart = [&](std::size_t i) {
    for (int v = 0; v < graph.width(i); ++v) {
      reachable[static_cast<std::size_t>(layers[i] + v)] = graph.vertex(i, v) == CheckState::passes ? 1 : 0;
    }
  };
  restart(0);
  int cuts = 0;
  for (std::size_t i = 1; i < n; ++i) {
    bool any = false;
    for (int v = 0; v < graph.width(i); ++v) {
      if (graph.vertex(i, v) != CheckState::passes) continue;
      for (int u = 0; u < graph.width(i - 1); ++u) {
        if (!reachable[static_cast<std::size_t>(layers[i - 1] + u)]) continue;
        if (graph.edge_passes(i, u, v, edge_check)) {
          reachable[static_cast<std::size_t>(layers[i] + v)] = 1;
          any = true;
          break;
        }
      }
    }
    if (!any) {
      ++cuts;
      on_cut(i);
      restart(i);
    }
  }
  return cuts;
}

}  // namespace pipegrasp::evaluate

#include "evaluate/layered_path.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <tuple>

namespace pipegrasp::evaluate {
namespace {

TEST(LayeredPath, OnePassEqualsDijkstraPerStartVertex) {
  std::mt19937_64 random(193);
  std::uniform_int_distribution<int> layer_count(2, 12), layer_size(1, 9);
  std::uniform_real_distribution<double> cost(0.0, 10.0), chance(0.0, 1.0);
  int without_path = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<int> begin{0};
    const int layers = layer_count(random);
    for (int i = 0; i < layers; ++i) begin.push_back(begin.back() + layer_size(random));
    const double cut = chance(random) * 0.6;  // share of unusable edges
    std::vector<double> vertex(static_cast<std::size_t>(begin.back()));
    for (double& v : vertex) v = cost(random);
    std::vector<double> edge_costs(static_cast<std::size_t>(begin.back() * 9));
    std::vector<char> edge_ok(edge_costs.size());
    for (std::size_t e = 0; e < edge_costs.size(); ++e) {
      edge_costs[e] = cost(random);
      edge_ok[e] = chance(random) >= cut;
    }
    auto vertex_cost = [&](int i, int v) { return vertex[static_cast<std::size_t>(begin[static_cast<std::size_t>(i)] + v)]; };
    auto key = [&](int i, int u, int v) { return static_cast<std::size_t>((begin[static_cast<std::size_t>(i)] + v) * 9 + u); };
    auto edge_cost = [&](int i, int u, int v) { return edge_costs[key(i, u, v)]; };
    auto usable = [&](int i, int u, int v) { return edge_ok[key(i, u, v)] != 0; };

    LayeredPathWorkspace workspace;
    std::vector<int> fast_path(static_cast<std::size_t>(layers), -1), reference_path;
    const double fast = shortest_layered_path(begin, vertex_cost, edge_cost, usable, workspace, fast_path);
    const double reference = dijkstra_layered_path(begin, vertex_cost, edge_cost, usable, reference_path);
    ASSERT_EQ(fast, reference) << "trial " << trial;
    if (fast == kInfinity) {
      ++without_path;
      continue;
    }
    // The returned path is valid and costs what was returned.
    double sum = 0;
    for (int i = 1; i < layers; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      ASSERT_TRUE(usable(i, fast_path[ui - 1], fast_path[ui]));
      sum = sum + edge_cost(i, fast_path[ui - 1], fast_path[ui]) + vertex_cost(i, fast_path[ui]);
    }
    EXPECT_EQ(sum, fast);
  }
  EXPECT_GT(without_path, 50);  // the random cuts do produce graphs with no path
  EXPECT_LT(without_path, 1500);
}

TEST(LayeredPath, TiesGoToTheLowestIndex) {
  const std::vector<int> begin{0, 2, 4};
  std::vector<int> path(2);
  LayeredPathWorkspace workspace;
  const double c = shortest_layered_path(
      begin, [](int, int) { return 1.0; }, [](int, int, int) { return 2.0; },
      [](int, int, int) { return true; }, workspace, path);
  EXPECT_EQ(c, 3.0);
  EXPECT_EQ(path, (std::vector<int>{0, 0}));
}


// A random layered graph whose vertices and edges pass or fail a check, for the lazy search.
struct CheckedGraph {
  std::vector<int> begin{0};
  std::vector<double> vertex;
  std::map<std::tuple<int, int, int>, double> edge_cost;
  std::vector<char> vertex_ok;
  std::map<std::tuple<int, int, int>, char> edge_ok;
  std::map<std::tuple<int, int>, int> vertex_checks;
  std::map<std::tuple<int, int, int>, int> edge_checks;

  CheckedGraph(std::mt19937_64& random, double fail_share) {
    std::uniform_int_distribution<int> layer_count(2, 10), layer_size(1, 7);
    std::uniform_real_distribution<double> cost(0.0, 10.0), chance(0.0, 1.0);
    const int layers = layer_count(random);
    for (int i = 0; i < layers; ++i) begin.push_back(begin.back() + layer_size(random));
    for (int v = 0; v < begin.back(); ++v) {
      vertex.push_back(cost(random));
      vertex_ok.push_back(chance(random) >= fail_share / 3);
    }
    for (int i = 1; i < layers; ++i) {
      for (int u = 0; u < width(i - 1); ++u) {
        for (int v = 0; v < width(i); ++v) {
          edge_cost[{i, u, v}] = cost(random);
          edge_ok[{i, u, v}] = chance(random) >= fail_share;
        }
      }
    }
  }
  int layers() const { return static_cast<int>(begin.size()) - 1; }
  int width(int i) const { return begin[static_cast<std::size_t>(i) + 1] - begin[static_cast<std::size_t>(i)]; }
  bool passes(int i, int v) const { return vertex_ok[static_cast<std::size_t>(begin[static_cast<std::size_t>(i)] + v)] != 0; }
  double vertex_cost(int i, int v) const { return vertex[static_cast<std::size_t>(begin[static_cast<std::size_t>(i)] + v)]; }
  // The oracle's graph: only what passes.
  bool usable(int i, int u, int v) const { return passes(i - 1, u) && passes(i, v) && edge_ok.at({i, u, v}) != 0; }
};

double lazy(CheckedGraph& g, LazyGraph& graph, std::vector<int>& path, const std::function<bool(double)>& stop,
            bool* stopped) {
  LayeredPathWorkspace workspace;
  path.assign(static_cast<std::size_t>(g.layers()), -1);
  graph.reset(g.begin);
  return lazy_layered_search(
      graph, [&](int i, int v) { return g.vertex_cost(i, v); },
      [&](int i, int u, int v) { return g.edge_cost.at({i, u, v}); },
      [&](std::size_t i, int v) {
        ++g.vertex_checks[{static_cast<int>(i), v}];
        return g.passes(static_cast<int>(i), v);
      },
      [&](std::size_t i, int u, int v) {
        ++g.edge_checks[{static_cast<int>(i), u, v}];
        return g.edge_ok.at({static_cast<int>(i), u, v}) != 0;
      },
      stop, workspace, path, stopped);
}

TEST(LazySearch, FindsTheCheapestPathThroughWhatPassesCheckingEachThingOnce) {
  std::mt19937_64 random(211);
  int without_path = 0, checked_vertices = 0, all_vertices = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    CheckedGraph g(random, 0.5 * (trial % 5) / 4.0);
    LazyGraph graph;
    std::vector<int> path;
    const double cost = lazy(g, graph, path, [](double) { return false; }, nullptr);
    std::vector<int> reference_path;
    const double reference = dijkstra_layered_path(
        g.begin, [&](int i, int v) { return g.vertex_cost(i, v); },
        [&](int i, int u, int v) { return g.edge_cost.at({i, u, v}); },
        [&](int i, int u, int v) { return g.usable(i, u, v); }, reference_path);
    ASSERT_EQ(cost, reference) << "trial " << trial;
    for (const auto& [key, n] : g.vertex_checks) {
      ASSERT_EQ(n, 1);
    }
    for (const auto& [key, n] : g.edge_checks) {
      ASSERT_EQ(n, 1);
    }
    checked_vertices += static_cast<int>(g.vertex_checks.size());
    all_vertices += g.begin.back();
    if (cost == kInfinity) {
      ++without_path;
      continue;
    }
    for (int i = 0; i < g.layers(); ++i) {
      ASSERT_TRUE(g.passes(i, path[static_cast<std::size_t>(i)]));
      ASSERT_EQ(graph.vertex(static_cast<std::size_t>(i), path[static_cast<std::size_t>(i)]), CheckState::passes);
      if (i > 0) {
        ASSERT_TRUE(g.usable(i, path[static_cast<std::size_t>(i) - 1], path[static_cast<std::size_t>(i)]));
      }
    }
  }
  EXPECT_GT(without_path, 100);
  EXPECT_LT(without_path, 1800);
  EXPECT_LT(checked_vertices, all_vertices);  // lazy: not every vertex is checked
}

TEST(LazySearch, ChecksOnlyThePathWhenTheCheapestPasses) {
  std::mt19937_64 random(5);
  CheckedGraph g(random, 0.0);
  LazyGraph graph;
  std::vector<int> path;
  (void)lazy(g, graph, path, [](double) { return false; }, nullptr);
  EXPECT_EQ(g.vertex_checks.size(), static_cast<std::size_t>(g.layers()));
  EXPECT_EQ(g.edge_checks.size(), static_cast<std::size_t>(g.layers() - 1));
}

TEST(LazySearch, StopsAtTheFirstSearchWhoseBoundReachesTheCutoff) {
  // Two layers of two: the cheap edge 0 → 0 (cost 1) fails, the next, 1 → 1, costs 5.
  CheckedGraph g = [] {
    std::mt19937_64 random(1);
    CheckedGraph graph(random, 0.0);
    graph.begin = {0, 2, 4};
    graph.vertex.assign(4, 0.0);
    graph.vertex_ok.assign(4, 1);
    graph.edge_cost = {{{1, 0, 0}, 1.0}, {{1, 0, 1}, 9.0}, {{1, 1, 0}, 9.0}, {{1, 1, 1}, 5.0}};
    graph.edge_ok = {{{1, 0, 0}, 0}, {{1, 0, 1}, 1}, {{1, 1, 0}, 1}, {{1, 1, 1}, 1}};
    return graph;
  }();
  LazyGraph graph;
  std::vector<int> path;
  bool stopped = false;
  EXPECT_EQ(lazy(g, graph, path, [](double c) { return c >= 4.0; }, &stopped), 5.0);
  EXPECT_TRUE(stopped);
  EXPECT_EQ(g.edge_checks.size(), 1u);  // only 0 → 0 was checked before the bound stopped it
  EXPECT_EQ(lazy(g, graph, path, [](double c) { return c >= 6.0; }, &stopped), 5.0);
  EXPECT_FALSE(stopped);
  EXPECT_EQ(path, (std::vector<int>{1, 1}));
}

TEST(LazySearch, CutLayersAreWhereReachabilityDies) {
  // Four layers of two; every edge 1 → 2 fails, and vertex (3, 0) fails.
  std::mt19937_64 random(1);
  CheckedGraph g(random, 0.0);
  g.begin = {0, 2, 4, 6, 8};
  g.vertex.assign(8, 1.0);
  g.vertex_ok.assign(8, 1);
  g.vertex_ok[6] = 0;
  g.edge_cost.clear();
  g.edge_ok.clear();
  for (int i = 1; i < 4; ++i) {
    for (int u = 0; u < 2; ++u) {
      for (int v = 0; v < 2; ++v) {
        g.edge_cost[{i, u, v}] = 1.0;
        g.edge_ok[{i, u, v}] = i != 2;
      }
    }
  }
  LazyGraph graph;
  std::vector<int> path;
  EXPECT_EQ(lazy(g, graph, path, [](double) { return false; }, nullptr), kInfinity);
  for (int i = 0; i < 4; ++i) {
    for (int v = 0; v < 2; ++v) graph.vertex_passes(static_cast<std::size_t>(i), v, [&](std::size_t, int) { return g.passes(i, v); });
  }
  std::vector<std::size_t> cut;
  std::vector<std::uint8_t> reachable;
  const int cuts = count_cut_layers(
      graph, [&](std::size_t i, int u, int v) { return g.edge_ok.at({static_cast<int>(i), u, v}) != 0; },
      [&](std::size_t i) { cut.push_back(i); }, reachable);
  EXPECT_EQ(cuts, 1);
  EXPECT_EQ(cut, (std::vector<std::size_t>{2}));
  // Reachability restarts at layer 2: layer 3 is reached through vertex (3, 1).
  EXPECT_EQ(reachable[7], 1);
  EXPECT_EQ(reachable[6], 0);
}

}  // namespace
}  // namespace pipegrasp::evaluate

#include "evaluate/layered_path.hpp"

#include <gtest/gtest.h>

#include <random>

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

}  // namespace
}  // namespace pipegrasp::evaluate

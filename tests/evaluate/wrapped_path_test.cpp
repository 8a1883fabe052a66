// shortest_wrapped_path against the dense pass (shortest_layered_path) over every turn variant, on
// random graphs built as solve_ik builds its layers: the same cost to the bit, the same path.
#include "evaluate/wrapped_path.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "core/pose.hpp"
#include "kinematics/types.hpp"

namespace pipegrasp::evaluate {
namespace {

using kinematics::Joints;
using kinematics::SolutionTurns;

// Layers of random branches, each the product of 1 … 3 values per joint 2π apart, as
// kinematics::solve_ik emits them. Coarse angles (multiples of 0.25 rad) make ties common.
struct RandomGraph {
  std::vector<int> begin{0};
  std::vector<Joints> q;
  std::vector<SolutionTurns> turns;
  std::vector<double> branch_cost;  // per global branch
  std::vector<int> branch_of;       // per vertex: global branch

  RandomGraph(std::mt19937_64& random, bool coarse, bool truncate) {
    std::uniform_int_distribution<int> layer_count(2, 6), branch_count(1, 4), turn_count(1, 3);
    std::uniform_int_distribution<int> quarter(-12, 12);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), cost(0.0, 3.0);
    const int layers = layer_count(random);
    for (int i = 0; i < layers; ++i) {
      const int branches = branch_count(random);
      for (int b = 0; b < branches; ++b) {
        std::array<int, kinematics::kArmJoints> n{};
        std::array<double, kinematics::kArmJoints> base{};
        for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) {
          n[j] = j == 2 ? 1 : turn_count(random);
          base[j] = coarse ? 0.25 * quarter(random) : angle(random);
        }
        branch_cost.push_back(coarse ? 0.5 * std::floor(2 * cost(random)) : cost(random));
        std::array<int, kinematics::kArmJoints> t{};
        int emitted = 0;
        const int limit = truncate && b + 1 == branches ? 5 : 1 << 30;  // a truncated last branch
        for (;;) {
          Joints v(kinematics::kArmJoints);
          SolutionTurns st;
          st.branch = static_cast<std::uint8_t>(b);
          for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) {
            v[j] = base[j] - kTwoPi + kTwoPi * t[j];
            st.turn[j] = static_cast<std::uint8_t>(t[j]);
          }
          q.push_back(v);
          turns.push_back(st);
          branch_of.push_back(static_cast<int>(branch_cost.size()) - 1);
          if (++emitted == limit) break;
          int j = static_cast<int>(kinematics::kArmJoints) - 1;
          while (j >= 0 && ++t[static_cast<std::size_t>(j)] == n[static_cast<std::size_t>(j)]) t[static_cast<std::size_t>(j--)] = 0;
          if (j < 0) break;
        }
      }
      begin.push_back(static_cast<int>(q.size()));
    }
  }
  std::size_t layers() const { return begin.size() - 1; }
  const Joints& vertex(int i, int v) const { return q[static_cast<std::size_t>(begin[static_cast<std::size_t>(i)] + v)]; }
  double vertex_cost(int i, int v) const {
    return branch_cost[static_cast<std::size_t>(branch_of[static_cast<std::size_t>(begin[static_cast<std::size_t>(i)] + v)])];
  }
};

// The dense pass on the same graph, with the wrapped graph's verdicts.
double dense(const RandomGraph& g, const WrappedGraph& graph, double weight, std::vector<int>& path) {
  LayeredPathWorkspace ws;
  path.assign(g.layers(), -1);
  return shortest_layered_path(
      g.begin, [&](int i, int v) { return g.vertex_cost(i, v); },
      [&](int i, int u, int v) { return weight * kinematics::squared_distance(g.vertex(i - 1, u), g.vertex(i, v)); },
      [&](int i, int u, int v) {
        const auto ui = static_cast<std::size_t>(i);
        if (graph.vertex(ui - 1, u) == CheckState::fails || graph.vertex(ui, v) == CheckState::fails) return false;
        const auto& a = g.turns[static_cast<std::size_t>(g.begin[ui - 1] + u)];
        const auto& b = g.turns[static_cast<std::size_t>(g.begin[ui] + v)];
        std::array<int, kinematics::kArmJoints> tu{}, tv{};
        for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) {
          tu[j] = a.turn[j];
          tv[j] = b.turn[j];
        }
        return graph.edge_state(ui, a.branch, b.branch, tu, tv) != CheckState::fails;
      },
      ws, path);
}

TEST(WrappedPath, EqualsTheDensePassOverEveryVariant) {
  std::mt19937_64 random(20);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  int ties = 0, without_path = 0, skipping = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const bool coarse = trial % 2 == 0;
    RandomGraph g(random, coarse, trial % 7 == 3);
    WrappedGraph graph;
    graph.reset(g.begin, g.q, g.turns);
    // Some branches and some edge motions fail.
    const double cut = 0.3 * chance(random);
    for (std::size_t i = 0; i < g.layers(); ++i) {
      for (int v = 0; v < graph.width(i); ++v) graph.vertex_passes(i, v, [&](std::size_t, int) { return chance(random) > cut / 3; });
    }
    for (std::size_t i = 1; i < g.layers(); ++i) {
      for (int u = 0; u < graph.width(i - 1); ++u) {
        for (int v = 0; v < graph.width(i); ++v) {
          if (chance(random) < 0.2) graph.edge_passes(i, u, v, [&](std::size_t, int, int) { return chance(random) > cut; });
        }
      }
    }
    const double weight = coarse ? 0.5 : chance(random);
    std::vector<int> reference_path, path(g.layers(), -1);
    const double reference = dense(g, graph, weight, reference_path);
    WrappedPathWorkspace ws;
    const double cost = shortest_wrapped_path(graph, g.branch_cost, weight, ws, path);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(cost), std::bit_cast<std::uint64_t>(reference)) << "trial " << trial;
    // The bounded search, which skips the vertices no cheapest path can pass.
    WrappedPathWorkspace bounded_ws;
    std::vector<int> bounded_path(g.layers(), -1);
    const double bounded = shortest_wrapped_path_bounded(graph, g.branch_cost, weight, bounded_ws, bounded_path);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(bounded), std::bit_cast<std::uint64_t>(reference)) << "trial " << trial;
    if (cost == kInfinity) {
      ++without_path;
      continue;
    }
    ASSERT_EQ(path, reference_path) << "trial " << trial;
    ASSERT_EQ(bounded_path, reference_path) << "trial " << trial;
    for (std::size_t v = 0; v < ws.cost.size(); ++v) {
      if (ws.cost[v] != kInfinity && bounded_ws.cost[v] == kInfinity) {
        ++skipping;
        break;
      }
    }
    // Ties: another last vertex of the same cost.
    for (int v = 0; v < graph.width(g.layers() - 1); ++v) {
      if (v != path.back() && ws.cost[static_cast<std::size_t>(g.begin[g.layers() - 1] + v)] == cost) {
        ++ties;
        break;
      }
    }
  }
  EXPECT_GT(ties, 50);  // the coarse graphs do test the tie-breaking
  EXPECT_GT(skipping, 300);  // the bounded search did skip vertices
  EXPECT_GT(without_path, 10);
  EXPECT_LT(without_path, 1000);
}

TEST(WrappedPath, LazySearchFromTheChangedLayerEqualsTheDenseLazySearch) {
  std::mt19937_64 random(25);
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  for (int trial = 0; trial < 600; ++trial) {
    RandomGraph g(random, trial % 2 == 0, false);
    // A verdict per branch and per motion, drawn once: what a collision check would say.
    std::map<std::pair<std::size_t, int>, bool> vertex_verdict;
    std::map<std::vector<int>, bool> edge_verdict;
    const double cut = 0.5 * chance(random);
    auto motion = [&](std::size_t i, int u, int v) {
      const auto& a = g.turns[static_cast<std::size_t>(g.begin[i - 1] + u)];
      const auto& b = g.turns[static_cast<std::size_t>(g.begin[i] + v)];
      std::vector<int> key{static_cast<int>(i), a.branch, b.branch};
      for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) key.push_back(b.turn[j] - a.turn[j]);
      return key;
    };
    auto vertex_ok = [&](std::size_t i, int v) {
      const auto key = std::make_pair(i, static_cast<int>(g.turns[static_cast<std::size_t>(g.begin[i] + v)].branch));
      if (!vertex_verdict.count(key)) vertex_verdict[key] = chance(random) > cut / 2;
      return vertex_verdict[key];
    };
    auto edge_ok = [&](std::size_t i, int u, int v) {
      const auto key = motion(i, u, v);
      if (!edge_verdict.count(key)) edge_verdict[key] = chance(random) > cut;
      return edge_verdict[key];
    };
    const double weight = 0.5;
    auto never = [](double) { return false; };

    LazyGraph dense_graph;
    dense_graph.reset(g.begin);
    LayeredPathWorkspace dense_ws;
    std::vector<int> reference_path(g.layers(), -1);
    const double reference = lazy_layered_search(
        dense_graph, [&](int i, int v) { return g.vertex_cost(i, v); },
        [&](int i, int u, int v) { return weight * kinematics::squared_distance(g.vertex(i - 1, u), g.vertex(i, v)); },
        vertex_ok, edge_ok, never, dense_ws, reference_path, nullptr);

    WrappedGraph graph;
    graph.reset(g.begin, g.q, g.turns);
    WrappedPathWorkspace ws;
    std::vector<int> path(g.layers(), -1);
    int searches = 0;
    // Every other trial starts with the bounded search: its skipped costs must not be reused.
    auto search = [&](std::span<int> p, std::size_t first_layer) {
      if (++searches == 1 && trial % 2 == 1) return shortest_wrapped_path_bounded(graph, g.branch_cost, weight, ws, p);
      return shortest_wrapped_path(graph, g.branch_cost, weight, ws, p, first_layer);
    };
    int vertex_checks = 0, edge_checks = 0;
    const double cost = lazy_search(
        graph, search, [&](std::size_t i, int v) { ++vertex_checks; return vertex_ok(i, v); },
        [&](std::size_t i, int u, int v) { ++edge_checks; return edge_ok(i, u, v); }, never, path, nullptr);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(cost), std::bit_cast<std::uint64_t>(reference)) << "trial " << trial;
    if (cost != kInfinity) {
      ASSERT_EQ(path, reference_path) << "trial " << trial;
    }
    // Shared: never more checks than branches and motions.
    EXPECT_LE(vertex_checks, static_cast<int>(vertex_verdict.size()));
    EXPECT_LE(edge_checks, static_cast<int>(edge_verdict.size()));
  }
}

}  // namespace
}  // namespace pipegrasp::evaluate

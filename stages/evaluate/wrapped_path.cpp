#include "evaluate/wrapped_path.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstdint>
#include <limits>

namespace pipegrasp::evaluate {
namespace {

constexpr std::size_t kJoints = kinematics::kArmJoints;
constexpr std::size_t kTurns = kinematics::kMaxTurnVariants;
using Turns = std::array<int, kJoints>;

// Why the bounds are exact. An edge u → v costs fl(c_u + fl(w·S)), S the squared differences
// d_0 … d_5 summed left to right in floating point, then a rail's carriage term d_6 (0 without
// one: x + 0 is x), as joint_motion_term sums them. Rounding is monotone, so replacing c_u by a lower
// cost, or any d_j by a lower one, never raises the result. A subtree whose joints 0 … k are
// fixed has the partial sum P_k of its edges exactly, and each later d_j is at least m_j, the
// least squared difference over the subtree's values of joint j; so its edges cost at least
// fl(c_min + fl(w·B)) for any B ≤ the floating-point sum of P_k, m_{k+1} … m_5. The sum of
// nonnegative terms in any order is within (1 ± 6ε) of the exact one, so B = fl(P_k + R)·(1 − 1e-12),
// R the m_j summed from the right, is such a B.
constexpr double kSlack = 1.0 - 1e-12;

using Source = detail::WrappedSource;

// The search for one target vertex (layer i, local branch b, turns tv): the lowest (cost, index)
// over the edges into it, as the dense pass's strict < over increasing indices finds it, and a
// bound below which no other edge into it costs (every other edge it saw, every subtree, source
// and group it skipped on a bound): while the best edge stays usable and costs less than that,
// it stays the best whatever happens to the others, which only ever get dearer or go.
struct Scan {
  const WrappedGraph& graph;
  std::size_t layer;
  int target_branch;
  const Turns& tv;
  double weight;
  bool check_edges;
  double best = kInfinity;
  int best_parent = -1;
  double runner_up = kInfinity;
  Turns tu{};
  std::array<double, kJoints + 1> rest{};  // Σ_{j ≥ k} nearest of the current source
  const Source* source = nullptr;

  // Level k of the tree (joints 0 … k − 1 fixed); a template so that the levels unroll.
  template <std::size_t k>
  void descend(std::size_t prefix, double partial) {
    const TurnBranch& from = *source->branch;
    const int n = from.turns[k];
    const double* level = source->tree + source->level[k];
    if constexpr (k + 1 == kJoints) {
      for (int t = 0; t < n; ++t) {
        const std::size_t offset = prefix * static_cast<std::size_t>(n) + static_cast<std::size_t>(t);
        const double reach = level[offset];
        if (reach == kInfinity) continue;
        const double c = reach + weight * ((partial + source->square(k, t, tv[k])) + source->carriage_square);
        const int u = source->first + static_cast<int>(offset);
        if (c < best || (c == best && u < best_parent)) {
          tu[k] = t;
          if (check_edges &&
              graph.edge_state(layer, source->local, target_branch, tu, tv) == CheckState::fails) {
            continue;
          }
          runner_up = std::min(runner_up, best);
          best = c;
          best_parent = u;
        } else {
          runner_up = std::min(runner_up, c);
        }
      }
    } else {
      std::array<double, kTurns> bound, sum;
      std::array<int, kTurns> order;
      for (int t = 0; t < n; ++t) {
        const double low = level[prefix * static_cast<std::size_t>(n) + static_cast<std::size_t>(t)];
        sum[static_cast<std::size_t>(t)] = partial + source->square(k, t, tv[k]);
        bound[static_cast<std::size_t>(t)] =
            low == kInfinity ? kInfinity : low + weight * ((sum[static_cast<std::size_t>(t)] + rest[k + 1]) * kSlack);
        order[static_cast<std::size_t>(t)] = t;
      }
      for (int a = 1; a < n; ++a) {  // insertion sort of at most kTurns
        for (int c = a; c > 0 && bound[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])] <
                                     bound[static_cast<std::size_t>(order[static_cast<std::size_t>(c) - 1])];
             --c) {
          std::swap(order[static_cast<std::size_t>(c)], order[static_cast<std::size_t>(c) - 1]);
        }
      }
      for (int o = 0; o < n; ++o) {
        const int t = order[static_cast<std::size_t>(o)];
        const double b = bound[static_cast<std::size_t>(t)];
        if (b == kInfinity || b > best) {
          runner_up = std::min(runner_up, b);
          break;
        }
        tu[k] = t;
        descend<k + 1>(prefix * static_cast<std::size_t>(n) + static_cast<std::size_t>(t), sum[static_cast<std::size_t>(t)]);
      }
    }
  }
};

// Σ_j (a_j − b_j)² plus the carriage's term of the edge u → v into layer i, summed as Scan
// sums it.
double edge_motion(const WrappedGraph& graph, std::size_t i, int u, int v, double carriage_m_per_rad) {
  const kinematics::SolutionTurns& tu = graph.turns_of(i - 1, u);
  const kinematics::SolutionTurns& tv = graph.turns_of(i, v);
  const TurnBranch& a = graph.branches(i - 1)[tu.branch];
  const TurnBranch& b = graph.branches(i)[tv.branch];
  double partial = 0.0;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const double d = a.value[j][static_cast<std::size_t>(tu.turn[j])] - b.value[j][static_cast<std::size_t>(tv.turn[j])];
    partial = partial + d * d;
  }
  const double d = (a.carriage_m - b.carriage_m) / carriage_m_per_rad;
  return partial + d * d;
}

// The subtree minima of the previous layer's branches: level k of branch B holds, per prefix of
// turns (t_0 … t_k), the lowest cost over the variants that start with it (∞ when none is
// reachable or the branch fails).
void build_trees(const WrappedGraph& graph, std::size_t i, WrappedPathWorkspace& ws) {
  std::vector<Source>& sources = ws.sources;
  const std::span<const TurnBranch> branches = graph.branches(i);
  const int layer_first = graph.layers()[i];
  sources.resize(branches.size());
  std::size_t size = 0;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    Source& s = sources[b];
    s.branch = &branches[b];
    s.local = static_cast<int>(b);
    s.first = layer_first + branches[b].first;
    std::size_t nodes = 1;
    for (std::size_t k = 0; k < kJoints; ++k) {
      nodes *= static_cast<std::size_t>(branches[b].turns[k]);
      s.level[k] = size;
      size += nodes;
    }
  }
  ws.subtree.resize(size);
  for (std::size_t b = 0; b < branches.size(); ++b) {
    Source& s = sources[b];
    const TurnBranch& branch = *s.branch;
    double* tree = ws.subtree.data();
    const bool fails = graph.branch_state(i, s.local) == CheckState::fails;
    std::size_t count = 1;
    for (std::size_t k = 0; k < kJoints; ++k) count *= static_cast<std::size_t>(branch.turns[k]);
    double* leaf = tree + s.level[kJoints - 1];
    double lowest = kInfinity;  // kept out of memory: `leaf` might alias s.lowest
    if (fails) {
      std::fill_n(leaf, count, kInfinity);
    } else {
      const double* cost = ws.cost.data() + s.first;
      const auto present = static_cast<std::size_t>(branch.count);
      for (std::size_t o = 0; o < present; ++o) {
        leaf[o] = cost[o];
        lowest = std::min(lowest, cost[o]);
      }
      std::fill(leaf + present, leaf + count, kInfinity);
    }
    s.lowest = lowest;
    if (lowest == kInfinity) continue;  // no edge from it is ever scanned
    for (std::size_t k = kJoints - 1; k-- > 0;) {
      const auto n = static_cast<std::size_t>(branch.turns[k + 1]);
      const double* below = tree + s.level[k + 1];
      double* here = tree + s.level[k];
      count /= n;
      for (std::size_t p = 0; p < count; ++p) {
        double low = below[p * n];
        for (std::size_t t = 1; t < n; ++t) low = std::min(low, below[p * n + t]);
        here[p] = low;
      }
    }
  }
  for (Source& s : sources) s.tree = ws.subtree.data();
}

// The previous layer's sources grouped by carriage position (consecutive branches share one:
// the IK graph lists a layer's branches position by position), with each group's lowest cost.
void build_groups(WrappedPathWorkspace& ws) {
  ws.groups.clear();
  for (std::size_t b = 0; b < ws.sources.size(); ++b) {
    const double carriage_m = ws.sources[b].branch->carriage_m;
    if (ws.groups.empty() || ws.groups.back().carriage_m != carriage_m) ws.groups.push_back({b, b, carriage_m, kInfinity});
    auto& group = ws.groups.back();
    group.end = b + 1;
    group.lowest = std::min(group.lowest, ws.sources[b].lowest);
  }
  ws.group_filled.assign(ws.groups.size(), 0);
  ws.group_bound.resize(ws.groups.size());
  ws.group_order.resize(ws.groups.size());
}

// Sources [begin, end) of layer i − 1 as seen from layer i's local branch `target`: their pair
// blocks (per joint j the squares (a − b)² at [t_a][t_b], then after all joints the least per
// t_b), made on first use, and the carriage's term.
void fill_squares(const WrappedGraph& graph, std::size_t i, int target, double carriage_m_per_rad,
                  WrappedPathWorkspace& ws, std::size_t begin, std::size_t end) {
  const TurnBranch& to = graph.branches(i)[static_cast<std::size_t>(target)];
  for (std::size_t b = begin; b < end; ++b) {
    Source& s = ws.sources[b];
    if (s.lowest == kInfinity) continue;  // never scanned
    std::size_t size = 0;
    for (std::size_t j = 0; j < kJoints; ++j) {
      s.square_offset[j] = size;
      s.target_turns[j] = to.turns[j];
      size += static_cast<std::size_t>(s.branch->turns[j] * to.turns[j]);
    }
    for (std::size_t j = 0; j < kJoints; ++j) {
      s.nearest_offset[j] = size;
      size += static_cast<std::size_t>(to.turns[j]);
    }
    const std::size_t pair = graph.pair_index(i, s.local, target);
    s.squares = ws.pair_squares.find(pair);
    if (!s.squares) {
      double* block = ws.pair_squares.make(pair, size);
      for (std::size_t j = 0; j < kJoints; ++j) {
        for (int tb = 0; tb < to.turns[j]; ++tb) {
          double low = kInfinity;
          for (int ta = 0; ta < s.branch->turns[j]; ++ta) {
            const double d = s.branch->value[j][static_cast<std::size_t>(ta)] - to.value[j][static_cast<std::size_t>(tb)];
            const double dd = d * d;
            block[s.square_offset[j] + static_cast<std::size_t>(ta * to.turns[j] + tb)] = dd;
            low = std::min(low, dd);
          }
          block[s.nearest_offset[j] + static_cast<std::size_t>(tb)] = low;
        }
      }
      s.squares = block;
    }
    const double d = (s.branch->carriage_m - to.carriage_m) / carriage_m_per_rad;
    s.carriage_square = d * d;
  }
}

}  // namespace

void detail::PairSquares::bind(const WrappedGraph& graph) {
  if (generation_ == graph.generation()) return;
  generation_ = graph.generation();
  if (++stamp_now_ == 0) {  // the stamps wrapped round: none may look current
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_now_ = 1;
  }
  if (stamp_.size() < graph.pair_count()) {
    stamp_.resize(graph.pair_count(), 0);
    block_.resize(graph.pair_count(), nullptr);
  }
  chunk_ = 0;
  used_ = 0;
}

double* detail::PairSquares::make(std::size_t pair, std::size_t size) {
  assert(size <= kChunk);
  if (chunk_ < chunks_.size() && used_ + size > kChunk) {
    ++chunk_;
    used_ = 0;
  }
  if (chunk_ == chunks_.size()) chunks_.push_back(std::make_unique<double[]>(kChunk));
  double* block = chunks_[chunk_].get() + used_;
  used_ += size;
  stamp_[pair] = stamp_now_;
  block_[pair] = block;
  return block;
}

namespace {
// Unique over every graph of the process, so that a workspace never takes another graph's
// blocks for this one's.
std::uint64_t next_generation() {
  static std::atomic<std::uint64_t> last_generation{0};
  return last_generation.fetch_add(1, std::memory_order_relaxed) + 1;
}
}  // namespace

void WrappedGraph::reset(std::span<const int> layer_begin, std::span<const kinematics::Joints> vertices,
                         std::span<const kinematics::SolutionTurns> turns) {
  generation_ = next_generation();
  layers_ = layer_begin;
  turns_ = turns;
  const std::size_t n = layer_begin.size() - 1;
  branches_.clear();
  branch_begin_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    branch_begin_[i] = branches_.size();
    for (int v = layer_begin[i]; v < layer_begin[i + 1];) {
      const auto first = static_cast<std::size_t>(v);
      assert(turns[first].branch == branches_.size() - branch_begin_[i]);
      int end = v + 1;
      while (end < layer_begin[i + 1] && turns[static_cast<std::size_t>(end)].branch == turns[first].branch) ++end;
      TurnBranch branch;
      branch.first = v - layer_begin[i];
      branch.count = end - v;
      v = end;
      if (vertices[first].size() > kJoints) branch.carriage_m = vertices[first][kJoints];
      // solve_ik lists a branch's variants as the product of its joints' values, the last joint
      // fastest (a truncated branch: a prefix of that product), so joint j's value at turn t is
      // first met at offset t·stride_j, where joint j has turn t.
      int stride = 1;
      for (std::size_t j = kJoints; j-- > 0;) {
        branch.stride[j] = stride;
        int t = 0;
        do {
          branch.value[j][static_cast<std::size_t>(t)] = vertices[first + static_cast<std::size_t>(t * stride)][j];
          ++t;
        } while (t * stride < branch.count && turns[first + static_cast<std::size_t>(t * stride)].turn[j] == t);
        branch.turns[j] = t;
        stride *= t;
      }
#ifndef NDEBUG
      for (int o = 0; o < branch.count; ++o) {
        int offset = 0;
        for (std::size_t j = 0; j < kJoints; ++j) offset += turns[first + static_cast<std::size_t>(o)].turn[j] * branch.stride[j];
        assert(offset == o);
      }
#endif
      branches_.push_back(branch);
    }
  }
  branch_begin_[n] = branches_.size();
  clear_checks();
}

void WrappedGraph::reset(std::span<const int> layer_begin, std::span<const kinematics::SolutionTurns> turns,
                         std::vector<TurnBranch>& branches, std::vector<std::size_t>& branch_begin) {
  generation_ = next_generation();
  layers_ = layer_begin;
  turns_ = turns;
  branches_.swap(branches);
  branch_begin_.swap(branch_begin);
  assert(branch_begin_.size() == layer_begin.size());
  clear_checks();
}

void WrappedGraph::clear_checks() {
  const std::size_t n = layers_.size() - 1;
  branch_state_.assign(branches_.size(), CheckState::unknown);

  for (const std::size_t index : checked_) edge_[index] = CheckState::unknown;
  checked_.clear();
  failing_edges_.assign(n, 0);
  pairs_.clear();
  pair_begin_.assign(n, 0);
  std::size_t edges = 0;
  for (std::size_t i = 1; i < n; ++i) {
    pair_begin_[i] = pairs_.size();
    for (const TurnBranch& a : branches(i - 1)) {
      for (const TurnBranch& b : branches(i)) {
        PairLayout pair;
        pair.offset = edges;
        std::size_t stride = 1;
        for (std::size_t j = kJoints; j-- > 0;) {
          pair.shift[j] = a.turns[j] - 1;
          pair.stride[j] = stride;
          stride *= static_cast<std::size_t>(a.turns[j] + b.turns[j] - 1);
        }
        edges += stride;
        pairs_.push_back(pair);
      }
    }
  }
  if (edge_.size() < edges) edge_.resize(edges, CheckState::unknown);
}

std::size_t WrappedGraph::edge_index(std::size_t i, int u, int v) const noexcept {
  const auto& from = turns_[static_cast<std::size_t>(layers_[i - 1] + u)];
  const auto& to = turns_[static_cast<std::size_t>(layers_[i] + v)];
  const PairLayout& pair = pairs_[pair_begin_[i] + from.branch * branches(i).size() + to.branch];
  std::size_t index = pair.offset;
  for (std::size_t j = 0; j < kJoints; ++j) {
    index += static_cast<std::size_t>(to.turn[j] - from.turn[j] + pair.shift[j]) * pair.stride[j];
  }
  return index;
}

namespace {

// The least cost of an edge from the sources (layer i − 1's branches) into local branch b of
// layer i: least_motion's terms are at most every such edge's, so no edge into one of its
// variants costs less.
double lowest_edge_cost(const WrappedGraph& graph, std::span<const Source> sources,
                        const WrappedPathWorkspace::BranchBounds& bounds, std::size_t i, std::size_t b, double weight) {
  const std::size_t width = graph.branches(i).size();
  const double* motion = bounds.least_motion.data() + bounds.motion_begin[i];
  double low = kInfinity;
  for (const Source& s : sources) {
    if (s.lowest == kInfinity) continue;
    low = std::min(low, s.lowest + weight * motion[static_cast<std::size_t>(s.local) * width + b]);
  }
  return low;
}

// The group's bound for any variant of the target branch `to` (its squares filled): each
// joint's term at its least over the target's turns.
double group_bound_of(const WrappedPathWorkspace& ws, const WrappedPathWorkspace::CarriageGroup& group,
                      const TurnBranch& to, double weight) {
  double low = kInfinity;
  for (std::size_t k = group.begin; k < group.end; ++k) {
    const Source& s = ws.sources[k];
    if (s.lowest == kInfinity) continue;
    double rest = s.carriage_square;
    for (std::size_t j = kJoints; j-- > 0;) {
      double least = s.nearest(j, 0);
      for (int tb = 1; tb < to.turns[j]; ++tb) least = std::min(least, s.nearest(j, tb));
      rest += least;
    }
    low = std::min(low, s.lowest + weight * (rest * kSlack));
  }
  return low;
}

// shortest_wrapped_path's pass. With `bounds`, an edge into a variant of global branch g whose
// cost is at or above bounds->useless_from[g] is taken for none (see prepare_bounds): the scan
// starts with it as its best candidate, and a whole branch none of whose edges can be cheaper
// is skipped.
double wrapped_pass(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                    WrappedPathWorkspace& ws, std::span<int> path, std::size_t first_layer, double carriage_m_per_rad,
                    const WrappedPathWorkspace::BranchBounds* bounds) {
  assert(weight >= 0);
  const std::span<const int> layers = graph.layers();
  const std::size_t n = graph.layer_count();
  const auto total = static_cast<std::size_t>(layers[n]);
  const bool incremental = first_layer > 0 && ws.cost.size() == total && !ws.costs_skipped;
  ws.costs_skipped = bounds != nullptr;
  if (!incremental) {
    // Layer 0 starts the paths; the pass sets every later vertex, searched or skipped.
    ws.cost.resize(total);
    ws.parent.resize(total);
    std::fill(ws.cost.begin(), ws.cost.begin() + layers[1], 0.0);
    std::fill(ws.parent.begin(), ws.parent.begin() + layers[1], -1);
    first_layer = 1;
  }
  // What a later incremental pass reads; a bounded pass's costs are never reused.
  const bool keep_for_increments = bounds == nullptr;
  if (keep_for_increments) {
    ws.changed.assign(total, 0);
    ws.runner_up.resize(total);
  }
  ws.pair_squares.bind(graph);
  for (std::size_t i = first_layer; i < n; ++i) {
    const bool check_edges = graph.has_failing_edge(i);
    const int begin = layers[i];
    auto set = [&](std::size_t v, double cost, int parent) {
      if (keep_for_increments) ws.changed[v] = ws.cost[v] != cost;
      ws.cost[v] = cost;
      ws.parent[v] = parent;
    };
    ws.stale.assign(static_cast<std::size_t>(graph.width(i)), incremental ? 0 : 1);
    bool any_stale = !incremental;
    if (incremental) {
      for (int v = 0; v < graph.width(i); ++v) {
        const auto vg = static_cast<std::size_t>(begin + v);
        const int u = ws.parent[vg];
        if (u < 0) continue;  // no path reached it, and none can now
        const int ul = u - layers[i - 1];
        bool stale = graph.vertex(i, v) == CheckState::fails ||
                     (check_edges && graph.edge(i, ul, v) == CheckState::fails);
        if (!stale && ws.changed[static_cast<std::size_t>(u)]) {
          // The same edge at its predecessor's new cost, as the scan computes it.
          const double c = ws.cost[static_cast<std::size_t>(u)] +
                           weight * edge_motion(graph, i, ul, v, carriage_m_per_rad);
          if (c < ws.runner_up[vg]) {
            set(vg, c + branch_cost[graph.branch_begin(i) + graph.branch_of(i, v)], u);
          } else {
            stale = true;
          }
        }
        ws.stale[static_cast<std::size_t>(v)] = stale;
        any_stale = any_stale || stale;
      }
    }
    if (!any_stale) continue;
    build_trees(graph, i - 1, ws);
    build_groups(ws);
    const std::span<const TurnBranch> targets = graph.branches(i);
    for (std::size_t b = 0; b < targets.size(); ++b) {
      const TurnBranch& to = targets[b];
      const int to_first = begin + to.first;
      if (std::none_of(ws.stale.begin() + to.first, ws.stale.begin() + to.first + to.count,
                       [](std::uint8_t stale) { return stale != 0; })) {
        continue;
      }
      const double vertex = branch_cost[graph.branch_begin(i) + b];
      const double useless_from = bounds ? bounds->useless_from[graph.branch_begin(i) + b] : kInfinity;
      if (graph.branch_state(i, static_cast<int>(b)) == CheckState::fails ||
          (bounds && !(lowest_edge_cost(graph, ws.sources, *bounds, i, b, weight) < useless_from))) {
        for (int o = 0; o < to.count; ++o) set(static_cast<std::size_t>(to_first + o), kInfinity, -1);
        continue;
      }
      // Carriage positions nearest in cost first: every edge from a group costs at least its
      // lowest cost plus w times the carriage's term (the arm's terms are ≥ 0 and rounding is
      // monotone), so the groups past the best candidate are never filled in. Without a rail
      // there is one group.
      std::fill(ws.group_filled.begin(), ws.group_filled.end(), 0);
      for (std::size_t g = 0; g < ws.groups.size(); ++g) {
        const double d = (ws.groups[g].carriage_m - to.carriage_m) / carriage_m_per_rad;
        ws.group_order[g] = {ws.groups[g].lowest == kInfinity ? kInfinity : ws.groups[g].lowest + weight * (d * d), g};
      }
      if (ws.groups.size() > 1) {
        std::sort(ws.group_order.begin(), ws.group_order.end(),
                  [](const auto& a, const auto& c) { return a.first < c.first || (a.first == c.first && a.second < c.second); });
      }
      Turns tv{};
      auto& order = ws.source_order;
      order.resize(ws.sources.size());
      for (int o = 0; o < to.count; ++o) {
        if (o > 0) {  // the next variant: the turns counted up, the last joint fastest (TurnBranch::stride)
          std::size_t j = kJoints - 1;
          while (++tv[j] == to.turns[j]) tv[j--] = 0;
        }
        if (!ws.stale[static_cast<std::size_t>(to.first + o)]) continue;
        Scan scan{graph, i, static_cast<int>(b), tv, weight, check_edges, useless_from};
        for (const auto& [group_bound, g] : ws.group_order) {
          if (group_bound == kInfinity || group_bound > scan.best) {
            scan.runner_up = std::min(scan.runner_up, group_bound);
            break;
          }
          const auto& group = ws.groups[g];
          if (!ws.group_filled[g]) {
            ws.group_filled[g] = 1;
            fill_squares(graph, i, static_cast<int>(b), carriage_m_per_rad, ws, group.begin, group.end);
            ws.group_bound[g] = group_bound_of(ws, group, to, weight);
          }
          if (ws.group_bound[g] > scan.best) {
            scan.runner_up = std::min(scan.runner_up, ws.group_bound[g]);
            continue;
          }
          std::size_t ordered = 0;
          for (std::size_t k = group.begin; k < group.end; ++k) {
            const Source& s = ws.sources[k];
            if (s.lowest == kInfinity) continue;
            double rest = s.carriage_square;
            for (std::size_t j = kJoints; j-- > 0;) rest += s.nearest(j, tv[j]);
            const double bound = s.lowest + weight * (rest * kSlack);
            if (bound > scan.best) {  // never scanned: scan.best only falls
              scan.runner_up = std::min(scan.runner_up, bound);
              continue;
            }
            order[ordered++] = {bound, &s};
          }
          std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(ordered),
                    [](const auto& a, const auto& c) { return a.first < c.first; });
          for (std::size_t k = 0; k < ordered; ++k) {
            if (order[k].first > scan.best) {
              scan.runner_up = std::min(scan.runner_up, order[k].first);
              break;
            }
            scan.source = order[k].second;
            scan.rest[kJoints] = scan.source->carriage_square;
            for (std::size_t j = kJoints; j-- > 0;) {
              scan.rest[j] = scan.source->nearest(j, tv[j]) + scan.rest[j + 1];
            }
            scan.descend<0>(0, 0.0);
          }
        }
        const auto v = static_cast<std::size_t>(to_first + o);
        if (keep_for_increments) ws.runner_up[v] = scan.runner_up;
        if (scan.best_parent >= 0) {
          set(v, scan.best + vertex, scan.best_parent);
        } else {
          set(v, kInfinity, -1);
        }
      }
    }
  }
  int best_end = -1;
  double best = kInfinity;
  for (int v = layers[n - 1]; v < layers[n]; ++v) {
    if (graph.vertex(n - 1, v - layers[n - 1]) == CheckState::fails) continue;
    if (ws.cost[static_cast<std::size_t>(v)] < best) {
      best = ws.cost[static_cast<std::size_t>(v)];
      best_end = v;
    }
  }
  if (best_end < 0) return kInfinity;
  int v = best_end;
  for (std::size_t i = n; i-- > 0;) {
    path[i] = v - layers[i];
    v = ws.parent[static_cast<std::size_t>(v)];
  }
  return best;
}

// The least Σ_j (a_j − b_j)² over the turn variants of branches a and b, joint by joint, plus the
// carriage's term: summed as Scan sums an edge's terms, from terms each at most that edge's, so
// (rounding being monotone) at most the computed sum of every edge between the two branches.
double least_motion(const TurnBranch& a, const TurnBranch& b, double carriage_m_per_rad) {
  double sum = 0;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const auto& u = a.value[j];
    const auto& v = b.value[j];
    const auto square = [&](std::size_t ta, std::size_t tb) { return (u[ta] - v[tb]) * (u[ta] - v[tb]); };
    double low = kInfinity;
    if (a.turns[j] == 1 && b.turns[j] == 1) {  // the common cases unrolled
      low = square(0, 0);
    } else if (a.turns[j] == 2 && b.turns[j] == 2) {
      low = std::min(std::min(square(0, 0), square(0, 1)), std::min(square(1, 0), square(1, 1)));
    } else {
      for (int ta = 0; ta < a.turns[j]; ++ta) {
        for (int tb = 0; tb < b.turns[j]; ++tb) low = std::min(low, square(static_cast<std::size_t>(ta), static_cast<std::size_t>(tb)));
      }
    }
    sum += low;
  }
  const double d = (a.carriage_m - b.carriage_m) / carriage_m_per_rad;
  return sum + d * d;
}

// One path of the graph and its cost as the forward pass computes it (an upper bound on the
// cheapest): the branches the branch graph's cheapest path to the end visits from the best
// first branch, and along them each joint's turns by the cheapest turn sequence of that joint
// alone. kInfinity when that path is not in the graph (a truncated branch lacks the variant, or
// an edge on it is known to fail).
double path_along_branches(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                           double carriage_m_per_rad, WrappedPathWorkspace::BranchBounds& bounds) {
  const std::size_t n = graph.layer_count();
  auto& sequence = bounds.sequence;
  sequence.resize(n);
  std::size_t first = 0;
  for (std::size_t b = 1; b < graph.branches(0).size(); ++b) {
    if (bounds.to_go[b] < bounds.to_go[first]) first = b;
  }
  if (bounds.to_go[first] == kInfinity) return kInfinity;
  sequence[0] = static_cast<int>(first);
  for (std::size_t i = 1; i < n; ++i) {
    sequence[i] = bounds.next[graph.branch_begin(i - 1) + static_cast<std::size_t>(sequence[i - 1])];
  }
  auto branch = [&](std::size_t i) -> const TurnBranch& { return graph.branches(i)[static_cast<std::size_t>(sequence[i])]; };
  // Each joint's cheapest turns: a forward pass over at most kTurns values per layer, then back.
  auto& from = bounds.turn_from;
  from.resize(n);
  auto& turns = bounds.turns;
  turns.resize(n);
  for (std::size_t j = 0; j < kJoints; ++j) {
    std::array<double, kTurns> cost{}, next{};
    for (std::size_t i = 1; i < n; ++i) {
      const TurnBranch &a = branch(i - 1), &b = branch(i);
      for (int tb = 0; tb < b.turns[j]; ++tb) {
        next[static_cast<std::size_t>(tb)] = kInfinity;
        for (int ta = 0; ta < a.turns[j]; ++ta) {
          const double d = a.value[j][static_cast<std::size_t>(ta)] - b.value[j][static_cast<std::size_t>(tb)];
          const double c = cost[static_cast<std::size_t>(ta)] + d * d;
          if (c < next[static_cast<std::size_t>(tb)]) {
            next[static_cast<std::size_t>(tb)] = c;
            from[i][j][static_cast<std::size_t>(tb)] = static_cast<std::int8_t>(ta);
          }
        }
      }
      cost = next;
    }
    int t = 0;
    for (int tb = 1; tb < branch(n - 1).turns[j]; ++tb) {
      if (cost[static_cast<std::size_t>(tb)] < cost[static_cast<std::size_t>(t)]) t = tb;
    }
    for (std::size_t i = n; i-- > 0;) {
      turns[i][j] = t;
      if (i > 0) t = from[i][j][static_cast<std::size_t>(t)];
    }
  }
  // The path's cost as wrapped_pass adds it up.
  double cost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TurnBranch& b = branch(i);
    int offset = 0;
    for (std::size_t j = 0; j < kJoints; ++j) offset += turns[i][j] * b.stride[j];
    if (offset >= b.count) return kInfinity;
    if (i == 0) continue;
    const TurnBranch& a = branch(i - 1);
    if (graph.has_failing_edge(i) &&
        graph.edge_state(i, sequence[i - 1], sequence[i], turns[i - 1], turns[i]) == CheckState::fails) {
      return kInfinity;
    }
    double sum = 0;
    for (std::size_t j = 0; j < kJoints; ++j) {
      const double d = a.value[j][static_cast<std::size_t>(turns[i - 1][j])] - b.value[j][static_cast<std::size_t>(turns[i][j])];
      sum += d * d;
    }
    const double d = (a.carriage_m - b.carriage_m) / carriage_m_per_rad;
    cost = (cost + weight * (sum + d * d)) + branch_cost[graph.branch_begin(i) + static_cast<std::size_t>(sequence[i])];
  }
  return cost;
}

// Why skipping is exact. A path's cost is the forward pass's chain of rounded additions, the
// cheapest path's cost F the least of them (rounding is monotone, so the pass's minimum per
// vertex is the least over the paths to it). Every quantity below is a sum of nonnegative terms
// (vertex costs are checked to be), so a computed one is within a factor (1 ± ε)^m of the exact
// one, m the depth of its operations: at most 2n + 16 for a path of n layers. With
// δ = (8n + 64)ε:
// - to_go[g] is at most (1 + δ) times the exact cost of any way on from a variant of branch g
//   (a shortest path over the branch graph whose edges cost w·least_motion: its terms are no
//   more than those of any path, whatever turns it takes);
// - U = (1 + δ)·(a path's computed cost) ≥ F, however that cost was summed;
// - useless_from = U(1 + 4δ) − (vertex cost + to_go)(1 − δ), computed: an edge into the branch
//   that costs c ≥ useless_from lies only on paths whose cost is at least
//   (c + vertex cost + the exact way on)(1 − ε)^m > U ≥ F (expanding the roundings, the margin
//   4δ covers those of U, of the subtraction and the path's; U > 0 is required for "> U").
// Such a path is not a cheapest one, so no vertex of a cheapest path loses its cost or its
// parent: the cost, the path and the tie-breaking are shortest_wrapped_path's.
bool prepare_bounds(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                    double carriage_m_per_rad, WrappedPathWorkspace::BranchBounds& bounds) {
  const std::size_t n = graph.layer_count();
  if (n < 2) return false;
  for (std::size_t g = graph.branch_begin(1); g < graph.branch_begin(n); ++g) {
    if (!(branch_cost[g] >= 0)) return false;
  }
  bounds.motion_begin.resize(n);
  bounds.least_motion.clear();
  for (std::size_t i = 1; i < n; ++i) {
    bounds.motion_begin[i] = bounds.least_motion.size();
    for (const TurnBranch& a : graph.branches(i - 1)) {
      for (const TurnBranch& b : graph.branches(i)) bounds.least_motion.push_back(least_motion(a, b, carriage_m_per_rad));
    }
  }
  const std::size_t branches = graph.branch_begin(n);
  bounds.to_go.assign(branches, kInfinity);
  bounds.next.assign(branches, -1);
  for (std::size_t b = 0; b < graph.branches(n - 1).size(); ++b) {
    if (graph.branch_state(n - 1, static_cast<int>(b)) != CheckState::fails) bounds.to_go[graph.branch_begin(n - 1) + b] = 0;
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    const std::size_t width = graph.branches(i + 1).size();
    for (std::size_t a = 0; a < graph.branches(i).size(); ++a) {
      if (graph.branch_state(i, static_cast<int>(a)) == CheckState::fails) continue;
      double& to_go = bounds.to_go[graph.branch_begin(i) + a];
      for (std::size_t b = 0; b < width; ++b) {
        const std::size_t g = graph.branch_begin(i + 1) + b;
        const double c = weight * bounds.least_motion[bounds.motion_begin[i + 1] + a * width + b] + (branch_cost[g] + bounds.to_go[g]);
        if (c < to_go) {
          to_go = c;
          bounds.next[graph.branch_begin(i) + a] = static_cast<int>(b);
        }
      }
    }
  }
  const double delta = static_cast<double>(8 * n + 64) * std::numeric_limits<double>::epsilon();
  const double upper = path_along_branches(graph, branch_cost, weight, carriage_m_per_rad, bounds) * (1 + delta);
  if (!(upper > 0 && upper < kInfinity)) return false;
  bounds.useless_from.assign(branches, kInfinity);
  for (std::size_t g = graph.branch_begin(1); g < branches; ++g) {
    bounds.useless_from[g] = upper * (1 + 4 * delta) - (branch_cost[g] + bounds.to_go[g]) * (1 - delta);
  }
  return true;
}

}  // namespace

double shortest_wrapped_path(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                             WrappedPathWorkspace& ws, std::span<int> path, std::size_t first_layer,
                             double carriage_m_per_rad) {
  return wrapped_pass(graph, branch_cost, weight, ws, path, first_layer, carriage_m_per_rad, nullptr);
}

double shortest_wrapped_path_bounded(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                                     WrappedPathWorkspace& ws, std::span<int> path, double carriage_m_per_rad) {
  assert(weight >= 0);
  const bool bounded = prepare_bounds(graph, branch_cost, weight, carriage_m_per_rad, ws.bounds);
  return wrapped_pass(graph, branch_cost, weight, ws, path, 0, carriage_m_per_rad, bounded ? &ws.bounds : nullptr);
}

}  // namespace pipegrasp::evaluate

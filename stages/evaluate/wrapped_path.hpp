#pragma once
// The IK graph when joints turn more than once (layered_path.hpp's graph, built from
// kinematics::solve_ik): every turn variant of an IK solution (the same robot pose with joints a
// whole number of turns further round) is a vertex of its own, because the path chooses the
// wrap, but everything that depends on the pose alone is shared by the variants.
// - A vertex's collision check is its branch's: the variants of one analytic branch are the same
//   geometry. A vertex cost is given per branch.
// - An edge's check (the swept motion) is shared by the edges between the same two branches whose
//   ends differ by the same turns, joint by joint: (u + 2πk_u → v + 2πk_v) is the motion
//   (u → v + 2π(k_v − k_u)) moved a whole turn, the same motion of the same links.
// - shortest_wrapped_path finds the path of shortest_layered_path with the edge cost
//   w·Σ_j (a_j − b_j)² (evaluate/objectives.hpp's O1, a rail's carriage one more term that is
//   constant per branch pair): the same
//   optimum to the bit, the same path and the same tie-breaking (the lowest vertex index in each
//   layer), without scanning all k² edges of a layer pair. The squared differences are separable
//   by joint and a branch's variants are the product of per-joint values, so it searches, per
//   target vertex, a tree over the predecessor layer (branch, then each joint's turn) with exact
//   lower bounds in floating point: a subtree is skipped only when its bound exceeds the best
//   candidate so far, and a bound never exceeds the computed cost of any edge below it (see
//   wrapped_path.cpp). On the UR10e's Pipe1 (8 branches of 32 variants per waypoint) it costs
//   about 1,100 instructions per target vertex, against 256 edges for the dense pass.
// - shortest_wrapped_path_bounded, for a search no incremental one follows (the lower bound,
//   and an evaluation's first search: when its path passes every check,
//   nothing else is searched), first solves the branch graph (≤ 8 branches a layer, an edge the
//   least motion over the two branches' turns) backwards and takes one path along it as an
//   upper bound, then leaves out every vertex no cheapest path can reach: on that Pipe1 about 28
//   of 256 vertices a layer are searched.
// WrappedGraph keeps the checks a lazy search (layered_path.hpp's lazy_search) makes with
// LazyGraph's interface, so count_cut_layers and lazy_search take either.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "evaluate/layered_path.hpp"
#include "kinematics/ik.hpp"

namespace pipegrasp::evaluate {

/// One analytic branch of a layer and its turn variants: the product of `turns[j]` values per
/// arm joint, in solve_ik's order.
struct TurnBranch {
  int first = 0;  ///< local index of its first variant in the layer
  int count = 0;  ///< variants present: the whole product unless the IK buffer was truncated
  std::array<int, kinematics::kArmJoints> turns{};   ///< n_j, values of joint j
  std::array<int, kinematics::kArmJoints> stride{};  ///< local index step per turn of joint j
  /// Joint j's value at turn t (rad), t < turns[j].
  std::array<std::array<double, kinematics::kMaxTurnVariants>, kinematics::kArmJoints> value{};
  /// The carriage position (joint 6, m) of all its variants, for a robot on a rail; else 0.
  double carriage_m = 0;
};

/// The checks made on one IK graph, shared by turn variants. Reused between graphs: reset()
/// keeps its storage and clears only what was checked, so a warm graph does not allocate.
class WrappedGraph {
 public:
  /// The graph of the layers `layer_begin` (as shortest_layered_path takes them) whose vertex
  /// k (global index) is `vertices[k]`, turn variant `turns[k]`; nothing checked. The spans must
  /// stay valid while the graph is used.
  void reset(std::span<const int> layer_begin, std::span<const kinematics::Joints> vertices,
             std::span<const kinematics::SolutionTurns> turns);
  /// The same graph given by its branches instead of its vertices' values: layer i's are
  /// branches[branch_begin[i] … branch_begin[i + 1]), laid out as reset() finds them. Takes
  /// `branches` and `branch_begin` by swapping them with its own storage (so neither side
  /// allocates once warm); the caller's vectors come back holding unspecified values.
  void reset(std::span<const int> layer_begin, std::span<const kinematics::SolutionTurns> turns,
             std::vector<TurnBranch>& branches, std::vector<std::size_t>& branch_begin);

  std::span<const int> layers() const noexcept { return layers_; }
  std::size_t layer_count() const noexcept { return layers_.size() - 1; }
  int width(std::size_t i) const noexcept { return layers_[i + 1] - layers_[i]; }
  /// Layer i's branches; global branch index = branch_begin(i) + local index.
  std::span<const TurnBranch> branches(std::size_t i) const noexcept {
    return std::span<const TurnBranch>(branches_).subspan(branch_begin_[i], branch_begin_[i + 1] - branch_begin_[i]);
  }
  std::size_t branch_begin(std::size_t i) const noexcept { return branch_begin_[i]; }
  /// Vertex v of layer i's branch (local index) and turns.
  const kinematics::SolutionTurns& turns_of(std::size_t i, int v) const noexcept {
    return turns_[static_cast<std::size_t>(layers_[i] + v)];
  }
  int branch_of(std::size_t i, int v) const noexcept { return turns_of(i, v).branch; }
  /// What is known of vertex v of layer i: its branch's check.
  CheckState vertex(std::size_t i, int v) const noexcept { return branch_state_[branch_index(i, v)]; }
  /// What is known of layer i's local branch b.
  CheckState branch_state(std::size_t i, int b) const noexcept { return branch_state_[branch_begin_[i] + static_cast<std::size_t>(b)]; }
  /// Whether some edge into layer i is known to fail.
  bool has_failing_edge(std::size_t i) const noexcept { return failing_edges_[i] > 0; }
  /// Index of the pair (local branch a of layer i − 1, local branch b of layer i) among the
  /// graph's branch pairs, < pair_count().
  std::size_t pair_index(std::size_t i, int a, int b) const noexcept {
    return pair_begin_[i] + static_cast<std::size_t>(a) * branches(i).size() + static_cast<std::size_t>(b);
  }
  std::size_t pair_count() const noexcept { return pairs_.size(); }
  /// Changes on every reset() and differs between graphs: what a workspace derived from the
  /// branches stays valid while it does.
  std::uint64_t generation() const noexcept { return generation_; }
  /// What is known of the edge u → v into layer i (i ≥ 1): its motion's check.
  CheckState edge(std::size_t i, int u, int v) const noexcept { return edge_[edge_index(i, u, v)]; }
  /// What is known of the edges from local branch a of layer i − 1 at turns tu to local branch b
  /// of layer i at turns tv.
  CheckState edge_state(std::size_t i, int a, int b, const std::array<int, kinematics::kArmJoints>& tu,
                        const std::array<int, kinematics::kArmJoints>& tv) const noexcept {
    const PairLayout& pair = pairs_[pair_begin_[i] + static_cast<std::size_t>(a) * branches(i).size() + static_cast<std::size_t>(b)];
    std::size_t index = pair.offset;
    for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) {
      index += static_cast<std::size_t>(tv[j] - tu[j] + pair.shift[j]) * pair.stride[j];
    }
    return edge_[index];
  }

  /// Whether vertex v of layer i passes; checks it with check(i, v) → bool unless its branch is
  /// known.
  template <typename Check>
  bool vertex_passes(std::size_t i, int v, Check&& check) {
    CheckState& state = branch_state_[branch_index(i, v)];
    if (state == CheckState::unknown) state = check(i, v) ? CheckState::passes : CheckState::fails;
    return state == CheckState::passes;
  }
  /// Whether edge u → v into layer i passes; checks it with check(i, u, v) → bool unless an edge
  /// of the same motion is known.
  template <typename Check>
  bool edge_passes(std::size_t i, int u, int v, Check&& check) {
    const std::size_t index = edge_index(i, u, v);
    CheckState& state = edge_[index];
    if (state == CheckState::unknown) {
      state = check(i, u, v) ? CheckState::passes : CheckState::fails;
      checked_.push_back(index);
      if (state == CheckState::fails) ++failing_edges_[i];
    }
    return state == CheckState::passes;
  }

 private:
  // The edges between two branches, by the turns joint j of the target is ahead of the source:
  // tv_j − tu_j ∈ [−shift_j, n_v,j − 1], index offset + Σ_j (tv_j − tu_j + shift_j)·stride_j.
  struct PairLayout {
    std::size_t offset = 0;
    std::array<int, kinematics::kArmJoints> shift{};
    std::array<std::size_t, kinematics::kArmJoints> stride{};
  };
  std::size_t branch_index(std::size_t i, int v) const noexcept {
    const auto k = static_cast<std::size_t>(layers_[i] + v);
    return branch_begin_[i] + turns_[k].branch;
  }
  std::size_t edge_index(std::size_t i, int u, int v) const noexcept;
  // What both resets do once the branches are known: nothing checked, the pair layouts.
  void clear_checks();

  std::span<const int> layers_;
  std::span<const kinematics::SolutionTurns> turns_;
  std::vector<TurnBranch> branches_;
  std::vector<std::size_t> branch_begin_;  // per layer, plus the end
  std::vector<CheckState> branch_state_;   // per global branch
  std::vector<PairLayout> pairs_;          // per layer pair, (a, b) row-major
  std::vector<std::size_t> pair_begin_;    // per layer i ≥ 1
  std::vector<CheckState> edge_;           // per edge motion; unknown except at checked_
  std::vector<std::size_t> checked_;
  std::vector<int> failing_edges_;         // per layer i ≥ 1
  std::uint64_t generation_ = 0;
};

namespace detail {
/// One branch of the previous layer as the search for one target branch sees it.
struct WrappedSource {
  const TurnBranch* branch = nullptr;
  int local = 0;                    ///< its local branch index
  int first = 0;                    ///< global index of its first variant
  const double* tree = nullptr;     ///< its subtree minima, level k (joints 0 … k fixed) at tree + level[k]
  std::array<std::size_t, kinematics::kArmJoints> level{};
  /// (a − b)² of joint j's values a at turn t_a and the target branch's b at t_b.
  double square(std::size_t j, int ta, int tb) const noexcept {
    return squares[square_offset[j] + static_cast<std::size_t>(ta * target_turns[j] + tb)];
  }
  /// min over t_a of (a − b)² for joint j at the target's turn t_b.
  double nearest(std::size_t j, int tb) const noexcept { return squares[nearest_offset[j] + static_cast<std::size_t>(tb)]; }
  const double* squares = nullptr;  ///< its pair block (see fill_squares)
  std::array<std::size_t, kinematics::kArmJoints> square_offset{}, nearest_offset{};
  std::array<int, kinematics::kArmJoints> target_turns{};
  double carriage_square = 0;       ///< ((s_a − s_b) / scale)²: the carriage's term, the same for all variants
  double lowest = kInfinity;        ///< the lowest cost of its variants
};

/// The squared joint differences of branch pairs, computed once per pair while one graph is
/// searched: they depend on the branches' values alone, and a lazy search asks for the same
/// pairs again after every failed check. Blocks live in chunks that are kept between graphs, so
/// pointers to them stay valid and a warm memo does not allocate.
class PairSquares {
 public:
  /// Forget every block unless they were made for `graph` as it is (its generation).
  void bind(const WrappedGraph& graph);
  /// The block of pair `pair`, nullptr when not made yet.
  const double* find(std::size_t pair) const noexcept {
    return stamp_[pair] == stamp_now_ ? block_[pair] : nullptr;
  }
  /// A new block of `size` doubles for pair `pair` (size ≤ kChunk).
  double* make(std::size_t pair, std::size_t size);

 private:
  static constexpr std::size_t kChunk = 1 << 15;
  std::uint64_t generation_ = 0;  // graph generations start at 1
  std::uint32_t stamp_now_ = 0;
  std::vector<std::uint32_t> stamp_;  // per pair: the binding its block belongs to
  std::vector<double*> block_;
  std::vector<std::unique_ptr<double[]>> chunks_;
  std::size_t chunk_ = 0, used_ = 0;  // the chunk being filled and how much of it is used
};
}  // namespace detail

/// Scratch for shortest_wrapped_path, reused between calls (no allocation once grown).
struct WrappedPathWorkspace {
  std::vector<double> cost;       ///< best cost to each vertex, by global vertex index
  std::vector<int> parent;        ///< previous vertex (global index) on that best path
  std::vector<std::uint8_t> changed;  ///< per global vertex: its cost changed in this call
  std::vector<double> runner_up;      ///< per global vertex: no edge but its best costs less (Scan)
  std::vector<std::uint8_t> stale;    ///< per vertex of the layer being searched: to recompute
  std::vector<double> subtree;    ///< the previous layer's lowest cost per (branch, turns prefix)
  detail::PairSquares pair_squares;
  std::vector<detail::WrappedSource> sources;
  std::vector<std::pair<double, const detail::WrappedSource*>> source_order;
  /// The previous layer's branches by carriage position (one group without a rail): the range
  /// of sources at one position, its carriage position and the lowest cost of its variants.
  struct CarriageGroup {
    std::size_t begin = 0, end = 0;
    double carriage_m = 0;
    double lowest = kInfinity;
  };
  std::vector<CarriageGroup> groups;
  std::vector<std::pair<double, std::size_t>> group_order;  ///< (bound, group) for one target branch
  std::vector<std::uint8_t> group_filled;                   ///< squares filled for the target branch
  std::vector<double> group_bound;  ///< once filled: the least cost of an edge from the group into the target branch
  /// shortest_wrapped_path_bounded's bounds on the branch graph (a layer's analytic branches).
  struct BranchBounds {
    std::vector<double> least_motion;      ///< per layer pair (a, b) row-major: least edge term between the branches
    std::vector<std::size_t> motion_begin;  ///< per layer i ≥ 1: its pairs' first index
    std::vector<double> to_go;              ///< per global branch: the cheapest way on over the branch graph
    std::vector<int> next;                  ///< per global branch: the local branch that way goes to
    std::vector<double> useless_from;       ///< per global branch: an edge into it this dear is on no cheapest path
    std::vector<int> sequence;              ///< the upper bound's path: its local branch per layer
    std::vector<std::array<int, kinematics::kArmJoints>> turns;  ///< and its turns per layer
    std::vector<std::array<std::array<std::int8_t, kinematics::kMaxTurnVariants>, kinematics::kArmJoints>> turn_from;
  };
  BranchBounds bounds;
  /// Whether the last pass skipped vertices (shortest_wrapped_path_bounded): a later pass
  /// starts from layer 1 whatever first_layer it is given.
  bool costs_skipped = false;
};

/// The cheapest path of `graph` through vertices and edges not known to fail, with vertex cost
/// branch_cost[g] for every variant of global branch g (layer 0's are not counted) and edge cost
/// weight · joint_motion_term(u, v) (objectives.hpp; weight ≥ 0, the carriage's travel at
/// carriage_m_per_rad): exactly shortest_layered_path's result (cost, path, ties) on the same graph. Layers before `first_layer` keep their costs
/// from the previous call with `ws` (pass 0 the first time, and whenever the graph was reset):
/// a lazy search that just dropped a vertex or an edge of layer i only recomputes from there,
/// and there only the vertices whose best edge was dropped or whose best predecessor's cost
/// changed. That is exact because checks only ever drop vertices and edges: every other
/// candidate's cost stayed or rose, so a best edge that is still there stays best, ties included
/// (it had the lowest index among the equal ones, and their set can only shrink).
/// Returns kInfinity (path untouched) when no path exists.
double shortest_wrapped_path(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                             WrappedPathWorkspace& ws, std::span<int> path, std::size_t first_layer = 0,
                             double carriage_m_per_rad = 1.0);

/// shortest_wrapped_path(…, first_layer = 0, …)'s result (cost, path, ties), faster when the
/// layers hold many turn variants: the cheapest path over the branch graph (a layer's analytic
/// branches, an edge the least motion over their variants) bounds from below what any vertex
/// can still add, a path along it bounds the optimum from above, and a vertex whose every edge in
/// is too dear for a cheapest path is skipped (its cost left at kInfinity; see wrapped_path.cpp
/// for why that is exact). For a single search: `ws`'s costs do not serve a later
/// shortest_wrapped_path from a later layer (it starts from the first).
double shortest_wrapped_path_bounded(const WrappedGraph& graph, std::span<const double> branch_cost, double weight,
                                     WrappedPathWorkspace& ws, std::span<int> path, double carriage_m_per_rad = 1.0);

}  // namespace pipegrasp::evaluate

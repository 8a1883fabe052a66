#pragma once
// The Pareto front of the whole grasp grid over the objectives (O1, O2, O3).
//
// A grasp's objective vector is that of its evaluation (evaluate::GraspScore::objectives): O1
// and O3 along the one path the evaluator chooses, the cheapest collision-free path for the
// weighted sum w1·O1 + w3·O3, and O2 of its position. So a grasp appears on the front with the
// compromise the weights pick among its own paths; another path of the same grasp, with less
// O1 and more O3, is not a point of its own. The front is every feasible grasp whose vector no
// other feasible grasp's vector dominates (a dominates b: a ≤ b in every objective and a < b in
// one); grasps with equal vectors are all on it.
//
// Bounds keep it affordable. Phase 1 computes every grasp's per-objective lower bounds
// (evaluate::objective_lower_bounds: O1 the cheapest path for O1 alone and O3 the least term per
// waypoint, both over the IK graph of all solutions without collision checks; O2 exact), and
// drops the grasps with an unreachable waypoint. Phase 2 visits the rest in increasing order of
// w·bounds, in blocks: a grasp whose bound vector some member of the front so far dominates is
// dominated by that member whatever its path (its vector is at least its bounds, and strictly
// above the member in one objective) and is skipped; every other grasp is evaluated and kept on
// the front unless dominated. Dominance is transitive, so the front is exactly the one of every
// grasp's evaluated vector (a test compares it with that brute force).
//
// Determinism: blocks are fixed slices of the bound order, every grasp of a block is tested
// against the front of the block's start, and results merge in bound order, so the front and
// every count are the same for any number of threads.

#include <cstdint>
#include <vector>

#include "evaluate/evaluator.hpp"
#include "optimise/exhaustive.hpp"

namespace pipegrasp::optimise {

struct ParetoSettings {
  int threads = 2;
  int block_size = 128;
};

struct ParetoResult {
  /// The non-dominated grasps, lowest weighted total first (then grid index).
  std::vector<RankedGrasp> front;
  std::uint64_t grid_size = 0;
  std::uint64_t reachable = 0;    ///< grasps with an IK solution at every waypoint
  std::uint64_t evaluated = 0;    ///< reachable grasps evaluated
  std::uint64_t feasible = 0;     ///< of those, feasible
  std::uint64_t skipped = 0;      ///< reachable grasps whose bounds a front member dominated
};

/// Whether objective vector a dominates b: a ≤ b in every objective, a < b in at least one.
bool dominates(const evaluate::ObjectiveVector& a, const evaluate::ObjectiveVector& b) noexcept;

/// The Pareto front of `problem`'s grid.
ParetoResult pareto_front(const evaluate::Problem& problem, const ParetoSettings& settings);

}  // namespace pipegrasp::optimise

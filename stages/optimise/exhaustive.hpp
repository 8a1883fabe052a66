#pragma once
// Exhaustive search of the whole grasp grid: the certified optimum the metaheuristics are
// measured against (paper §6.1's "known optimal cost").
//
// Sound bounding keeps it affordable. Phase 1 computes, for every grasp, the lower bound of
// evaluate::lower_bound (IK only, no collision checks); grasps with an unreachable waypoint are
// infeasible and drop out (the bound stops at the first such waypoint, most of a grid's grasps
// after one IK solve). Phase 2 evaluates the rest in increasing order of their bound, in
// blocks; a grasp whose bound exceeds (1 + near_optimum) × the best total found so far cannot
// be the optimum nor near it and is not evaluated, and phase 2 stops at the first block whose
// smallest bound does. So every grasp within near_optimum of the optimum is evaluated in full
// and listed. Phase 2 (and the survey) only asks whether a grasp is feasible and its total: an
// infeasible grasp's evaluation ends as soon as no collision-free path is left, without
// counting its violations (EvaluationOptions::feasibility_only). Before the first feasible grasp
// there is no cutoff and the evaluations check every vertex first
// (EvaluationOptions::check_vertices_first), which changes no outcome and so no count.
//
// Determinism: blocks are fixed slices of the bound order, every grasp of a block is evaluated
// with the incumbent from the block's start, and results merge in grid order — so the result
// and every count are the same for any number of threads.
//
// Survey (optional, slow): every reachable grasp is evaluated without bounds, to count the
// feasible share of the grid and its connected regions. Two feasible grid grasps are
// neighbours when they share section and θ and differ by one step in len or in φ (φ wraps
// around), or sit at the ends of two sections that meet at a node with the same φ and θ
// indices; regions are counted with θ merged (θ = 0° and 180° of one position and angle are
// one region).

#include <cstdint>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::optimise {

/// Bump when exhaustive() gives another result or other counts for the same problem and
/// settings, so that stored searches are not reused (pipeline/order_run.cpp keys them by it).
inline constexpr int kExhaustiveVersion = 1;

struct ExhaustiveSettings {
  int threads = 2;
  double near_optimum = 0.001;  ///< list every grasp within this share of the optimum (0.1%)
  int block_size = 64;
  bool survey = false;
};

struct RankedGrasp {
  frame::GridGrasp grasp;
  evaluate::GraspScore score;
};

struct ExhaustiveResult {
  bool found = false;  ///< a feasible grasp exists
  RankedGrasp best;
  std::vector<RankedGrasp> near_optimal;  ///< within near_optimum of best, best first
  std::uint64_t grid_size = 0;
  std::uint64_t reachable = 0;         ///< grasps with an IK solution at every waypoint
  std::uint64_t full_evaluations = 0;  ///< evaluated with edges checked
  std::uint64_t bounded = 0;           ///< stopped by the cutoff inside evaluate
  // Survey only.
  bool surveyed = false;
  std::uint64_t feasible = 0;
  std::vector<std::uint64_t> region_sizes;  ///< feasible regions, largest first
};

/// Runs the exhaustive search on `problem`'s grid.
ExhaustiveResult exhaustive(const evaluate::Problem& problem, const ExhaustiveSettings& settings);

}  // namespace pipegrasp::optimise

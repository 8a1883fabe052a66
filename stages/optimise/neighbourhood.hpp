#pragma once
// The discrete search space of the optimisers and the Bees Algorithm's local search moves
// (paper §5.2, strategies Str1, Str2, Str3).
//
// A grasp is a frame::GridGrasp: section S, len as a grid index along S (len = i·len_step from
// S's start node), φ as a grid index on the periodic circle [−180°, 180°) and θ ∈ {0, 1}.
// All distances here are in grid steps; because one len step is the same length on every
// section, a step count means the same millimetres whichever section it is measured on.

#include <cstdint>
#include <string_view>

#include "frame/pipe_frame.hpp"
#include "optimise/random.hpp"

namespace pipegrasp::optimise {

/// The Bees Algorithm's local search strategies of §5.2.
enum class Strategy {
  str1,  ///< S and len vary independently; len is clamped to the new section's limits.
  str2,  ///< S never changes; len is clamped to the section's limits.
  str3,  ///< S changes only when len runs off an end: the move continues on a connected section.
  /// Str3's moves, steered by lower bounds (optimise::BatchBounder): scouts and recruits that
  /// cannot matter are not evaluated, and the best site's nearest grid neighbours are searched
  /// exactly. The Bees Algorithm's own extension, not the paper's (run_bees).
  str4,
};

/// "str1" | "str2" | "str3" | "str4"; throws std::invalid_argument for anything else.
Strategy parse_strategy(std::string_view name);

/// The largest len index on `section` (its grid holds 0 … last_len_index).
inline int last_len_index(const frame::GraspGrid& grid, int section) {
  return grid.len_count(section) - 1;
}

/// `len_index` clamped to section's grid.
int clamp_len(const frame::GraspGrid& grid, int section, long long len_index);

/// φ index reduced onto [0, phi_count): φ is an angle, so −1 is the last index.
int wrap_phi(const frame::GraspGrid& grid, long long phi_index);

/// A grasp drawn uniformly from the whole grid: every grid grasp is equally likely, so a
/// section is chosen in proportion to its number of len positions (its length).
frame::GridGrasp random_grasp(const frame::GraspGrid& grid, Random& random);

/// An explicit local-search displacement from a site, in grid steps.
struct LocalMove {
  int d_section = 0;  ///< added to the section index (Str1 only; ignored by Str2 and Str3)
  int d_len = 0;      ///< added to the len index
  int d_phi = 0;      ///< added to the φ index, wrapping around the circle
  bool flip = false;  ///< toggles θ
};

/// Applies `move` to `site` under `strategy`:
///  - Str1: S' = clamp(S + d_section, first, last section) (sections by index, as the paper's
///    example "S3 with S-size 4 gives S1–S5"), len' = clamp(len + d_len) on S'.
///  - Str2: S' = S, len' = clamp(len + d_len) on S.
///  - Str3: S' = S while len + d_len lies on the section. When it passes the start node by o
///    steps, the grasp continues on a section chosen uniformly from PipeFrame::neighbours(S,
///    at start): o steps from that section's start node if the section starts at the shared
///    node, or L' − o from its start if it ends there (L' its length in steps; the paper's
///    "len −10 on S3 gives L(S2) − 10 on S2"). Past the end node likewise with
///    neighbours(S, at end). A free end (no neighbour) clamps, as Str2. When o also runs past
///    the far end of the neighbour, len is clamped there: one move crosses at most one node.
/// φ and θ are treated alike by every strategy. `random` is drawn from only by Str3, and only
/// when a move crosses a node with more than one neighbour.
frame::GridGrasp apply_move(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                            const frame::GridGrasp& site, const LocalMove& move,
                            Strategy strategy, Random& random);

/// The half-widths, in steps, of a Bees Algorithm neighbourhood of relative size `ngh`
/// around `site`. The paper defines the neighbourhood size as a proportion of the interval
/// each variable is defined on, and its example (S3, size 4 → S1…S5) makes the size the full
/// width of a hyperrectangle centred on the site; so each half-width is ngh·range/2:
///  - len: range = the site's section length in steps; at least 1 step, so that a shrunken
///    neighbourhood still reaches the adjacent grid positions;
///  - φ: range = the full circle (phi_count steps); at least 1 step;
///  - S (Str1 only): range = number of sections − 1, rounded to the nearest integer, but at
///    least 1 (when the pipe has two sections or more): with 0, Str1 would be Str2, which the
///    paper's results set apart from it. Str2 and Str3 use 0.
/// θ is binary and has no width: it flips with probability flip_probability = min(ngh, 0.5),
/// so a shrinking neighbourhood also settles θ, and a wide one (≥ 0.5) draws it at random.
struct NeighbourhoodSize {
  int section = 0;
  int len = 1;
  int phi = 1;
  double flip_probability = 0;
};
NeighbourhoodSize neighbourhood_size(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                     const frame::GridGrasp& site, double ngh, Strategy strategy);

/// One recruit of a Bees Algorithm site: a LocalMove drawn uniformly from the neighbourhood
/// (each displacement an integer uniform in [−half-width, +half-width], θ flipped with the
/// flip probability), applied with apply_move.
frame::GridGrasp local_search_grasp(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                    const frame::GridGrasp& site, double ngh, Strategy strategy,
                                    Random& random);

/// The TCP position of a grid grasp on the pipe, in millimetres in the pipe frame.
Eigen::Vector3d grasp_point_mm(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                               const frame::GridGrasp& g);

}  // namespace pipegrasp::optimise

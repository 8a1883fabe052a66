#pragma once
// Deformation of the gripped pipe under its own weight, and objective O2 (paper §3.3.3.2).
//
// Statics is linear, so for one grasp position the stiffness K is factored once (CHOLMOD,
// simplicial) and solved for unit gravity (1 m/s²) along each pipe-frame axis: U_x, U_y, U_z.
// The displacement for any gravity g_p in the pipe frame is g_p,x U_x + g_p,y U_y + g_p,z U_z;
// at waypoint i, g_p = R_p,iᵀ · gravity_world. One factorisation therefore serves every
// waypoint, and since the clamp does not depend on φ or θ, every grasp at that position.
//
// Threading. FeaModel is immutable and may be shared by any number of threads. A
// DeformationWorkspace is scratch for one thread at a time (it is not thread-safe; give each
// thread its own). DeformationMemo is thread-safe and is meant to be shared by all threads of
// one run, each passing its own workspace.
//
// Allocation. A workspace caches, per topology key (see beam_model.hpp), the sparsity pattern,
// CHOLMOD's symbolic analysis and the right-hand-side/solution buffers. A warm evaluation at a
// position whose key was seen before therefore only rebuilds the model into reused vectors,
// refills K's values, refactors numerically and solves: it does not allocate (checked by
// tests/fea/fea_alloc_test.cpp). A new key costs a pattern build and an AMD ordering on top
// (about twice a warm evaluation).
//
// Units. Displacements in metres and radians, gravity in m/s²; maxDeform and O2 in mm, as the
// paper reports them.
//
// Errors. A K that CHOLMOD finds not positive definite (a zero or negative pivot; it cannot
// happen for a connected, clamped frame of positive constants, but is guarded anyway) and a
// non-finite solution throw FeaError; no displacement is ever returned from such a factor.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "fea/beam_model.hpp"

namespace pipegrasp::fea {

/// The FEA could not produce a trustworthy displacement (not positive definite, non-finite).
class FeaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DeformationWorkspace;

/// The three unit-gravity solutions of one grasp position. It is a view into the workspace
/// that produced it and stays valid until that workspace solves again.
class UnitGravityResponse {
 public:
  const BeamModel& model() const noexcept { return *model_; }
  int node_count() const noexcept { return static_cast<int>(model_->nodes.size()); }

  /// Displacement of `node` (a model node index, see beam_model.hpp), [u (m), θ (rad)] in the
  /// pipe frame, under gravity `g_pipe` (m/s², pipe frame). Zero for the clamped node. Throws
  /// std::out_of_range for a bad index.
  Eigen::Matrix<double, 6, 1> displacement(int node, const Eigen::Vector3d& g_pipe) const;
  /// Column k: displacement of `node` under 1 m/s² along pipe axis k.
  Eigen::Matrix<double, 6, 3> unit_displacements(int node) const;
  /// All nodes' displacements under `g_pipe`: 6 × N, column m for node m.
  Eigen::Matrix<double, 6, Eigen::Dynamic> displacements(const Eigen::Vector3d& g_pipe) const;
  /// The largest translational displacement norm over all nodes under `g_pipe` (m).
  double max_translation_m(const Eigen::Vector3d& g_pipe) const;

 private:
  friend class DeformationWorkspace;
  const BeamModel* model_ = nullptr;
  const int* dof_of_node_ = nullptr;  ///< first DOF of each node, −1 for the clamped node
  const double* x_ = nullptr;         ///< n × 3, column-major: the three solutions
  int n_ = 0;                         ///< free DOF
};

/// Per-thread scratch: a CHOLMOD common, the model being solved, and a bounded cache of
/// sparsity patterns with their symbolic factorisations (cleared when it exceeds
/// kMaxPatterns entries; at 25 mm elements a run needs about L_total / 25 mm + 2 · sections).
/// It stays usable after any exception it throws. Moving it keeps earlier responses valid.
class DeformationWorkspace {
 public:
  static constexpr std::size_t kMaxPatterns = 512;

  DeformationWorkspace();
  ~DeformationWorkspace();
  DeformationWorkspace(DeformationWorkspace&&) noexcept;
  DeformationWorkspace& operator=(DeformationWorkspace&&) noexcept;
  DeformationWorkspace(const DeformationWorkspace&) = delete;
  DeformationWorkspace& operator=(const DeformationWorkspace&) = delete;

  /// Builds, factors and solves grasp position (section, len_m) for the three unit gravity
  /// directions. Throws std::out_of_range for a bad position (see build_beam_model) and
  /// FeaError if K is not positive definite.
  const UnitGravityResponse& solve(const FeaModel& model, int section, double len_m);
  /// Same for a model built by the caller (copied into the workspace). Its topology key is
  /// trusted only when model_uid ≠ 0; otherwise pattern and analysis are rebuilt. Throws
  /// std::invalid_argument for bad node indices.
  const UnitGravityResponse& solve(const BeamModel& model);

  /// A check, not the hot path: factors K for (section, len_m) and solves once with the load
  /// of gravity `g_pipe` itself. Returns the 6N displacement vector (clamped node zero).
  Eigen::VectorXd solve_direct(const FeaModel& model, int section, double len_m,
                               const Eigen::Vector3d& g_pipe);

  /// Counters (since construction) for tests and benchmarks.
  std::uint64_t symbolic_analyses() const noexcept;
  std::uint64_t numeric_factorisations() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Gravity at waypoint i in the pipe frame is R_p,iᵀ · gravity_world. Fills out_mm[i] with
/// maxDeform_i (mm) for every waypoint i = 0 … n (out_mm.size() must equal
/// pipe_orientations.size(); throws std::invalid_argument otherwise) and returns
/// O2 = Σ_{i≥1} maxDeform_i (mm): waypoint 0 rests on the fixture and is excluded, as in the
/// paper. pipe_orientations[i] is R_p,i, the rotation world ← pipe at waypoint i.
double max_deformations_mm(const UnitGravityResponse& response,
                           std::span<const Eigen::Matrix3d> pipe_orientations,
                           const Eigen::Vector3d& gravity_world, std::span<double> out_mm);

struct PositionDeformation {
  std::vector<double> max_deform_mm;  ///< per waypoint, index 0 included (not in O2)
  double o2_mm = 0;                   ///< Σ_{i≥1} max_deform_mm[i]
};

/// Solves position (section, len_m) and evaluates every waypoint (allocates the result).
PositionDeformation deformation(const FeaModel& model, int section, double len_m,
                                std::span<const Eigen::Matrix3d> pipe_orientations,
                                DeformationWorkspace& workspace);

/// The subdivided model at rest and displaced under gravity g_pipe (pipe frame), for drawing.
struct DisplacedShape {
  std::vector<Eigen::Vector3d> rest_m;       ///< node positions, pipe frame
  std::vector<Eigen::Vector3d> displaced_m;  ///< rest + scale · u
  std::vector<std::array<int, 2>> elements;  ///< node pairs
  int clamped_node = 0;
  double max_translation_m = 0;  ///< unscaled
};
DisplacedShape displaced_shape(const FeaModel& model, int section, double len_m,
                               const Eigen::Vector3d& g_pipe, DeformationWorkspace& workspace,
                               double scale = 1.0);

/// Bump whenever a change to the FEA can change any PositionDeformation (element formulation,
/// subdivision, loads, the maxDeform or O2 sums). It is part of the key under which the memo
/// cache stores deformations, so stale stored results can never be reused.
inline constexpr int kDeformationVersion = 1;

/// One entry of a DeformationMemo, as snapshot() copies it.
struct MemoEntry {
  int section = 0;
  double len_m = 0;
  PositionDeformation deformation;
  bool computed = false;  ///< computed by get() in this memo, not added by insert()
};

/// Memo of PositionDeformation by grasp position for one run (one FeaModel, one trajectory).
/// Keyed by (section, exact len_m bits): grid positions len = index · step are reproduced
/// exactly, so a grasp grid hits it for every φ, θ. Thread-safe: lookups take a shared lock;
/// a miss is computed outside the lock with the caller's workspace (two threads may both
/// compute the same position; both get bit-identical values and the first insert wins).
/// Entries are never evicted, so returned references stay valid for the memo's lifetime.
/// The FeaModel must outlive the memo.
///
/// Preloading. insert() adds results computed earlier (by the memo cache, for an identical
/// model and trajectory), so that get() returns them without solving; snapshot() lists what the
/// memo holds, with the entries get() computed marked, so that a caller can store exactly
/// those. Results stay bit-identical as long as inserted values are earlier get() results of
/// the same model and orientations: the caller vouches for that (the cache key does).
class DeformationMemo {
 public:
  DeformationMemo(const FeaModel& model, std::vector<Eigen::Matrix3d> pipe_orientations);

  const PositionDeformation& get(int section, double len_m, DeformationWorkspace& workspace);
  double o2_mm(int section, double len_m, DeformationWorkspace& workspace) {
    return get(section, len_m, workspace).o2_mm;
  }
  /// Adds `value` for position (section, len_m) unless the memo holds that position already
  /// (then the held value is kept, as get() would have returned it). Returns whether it was
  /// added. Throws std::invalid_argument when value.max_deform_mm does not have one entry per
  /// waypoint, or section is not a section of the model (std::out_of_range); it does not solve.
  bool insert(int section, double len_m, PositionDeformation value);
  /// A copy of every entry, sorted by section, then len. Takes the shared lock while copying,
  /// so other threads may go on evaluating; an entry they add meanwhile may be missing.
  std::vector<MemoEntry> snapshot() const;

  /// Waypoints per result (the trajectory's length).
  std::size_t waypoint_count() const noexcept { return orientations_.size(); }
  /// Gravity in the pipe frame at `waypoint`: R_p,iᵀ · gravity_world (m/s²).
  Eigen::Vector3d gravity_in_pipe(std::size_t waypoint) const;
  /// displaced_shape() of position (section, len_m) under the gravity of `waypoint`.
  DisplacedShape displaced_shape_at(int section, double len_m, std::size_t waypoint,
                                    DeformationWorkspace& workspace, double scale = 1.0) const;
  std::size_t size() const;
  std::uint64_t hits() const;
  /// get() calls that solved (a position solved by two threads at once counts twice).
  std::uint64_t misses() const;

 private:
  struct Key {
    int section;
    std::uint64_t len_bits;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept;
  };
  struct Entry {
    PositionDeformation value;
    bool computed;
  };
  static Key key_of(int section, double len_m) noexcept;
  const FeaModel* model_;
  std::vector<Eigen::Matrix3d> orientations_;
  mutable std::shared_mutex mutex_;
  std::unordered_map<Key, Entry, KeyHash> entries_;
  std::atomic<std::uint64_t> hits_{0}, misses_{0};
};

}  // namespace pipegrasp::fea

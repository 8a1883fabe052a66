#pragma once
// The pipe as a finite-element frame for one grasp position (paper §3.3.3.2).
//
// A grasp position (S, len) turns the PipeFrame into a BeamModel: a node is inserted at the
// grasp point (splitting section S in two), every section (or part of S) is divided into equal
// tube elements no longer than FeaSettings::max_element_m, and the grasp node is the clamped
// node. The elements are Euler–Bernoulli beams, or with FeaSettings::shear Timoshenko beams:
// the same element with the shear flexibility of the tube added (Przemieniecki's element,
// Φ = 12EI / (κGA·L²)), whose nodal values are exact for uniform loads as well. The shear
// coefficient κ is Cowper's (1966) for a hollow circle, κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² +
// (20+12ν)m²) with m = d/D and ν = E/(2G) − 1 from the material's own constants: for a thin
// tube (m → 1) it tends to 2(1+ν)/(4+3ν), 0.537 for copper, near the thin-wall A_s = A/2. Everything is SI and in the pipe frame: metres, newtons, pascals,
// kilograms, radians, m/s².
//
// The node numbering is deterministic, so that two grasp positions with the same topology key
// (section, elements before the grasp, elements after it) have the same sparsity pattern and
// can share one symbolic factorisation:
//   * model nodes 0 … N−1 are the PipeFrame's nodes, in the frame's order;
//   * then, section by section in the frame's order, the section's interior nodes from its
//     start node to its end node; for the grasp section the grasp node is one of them when the
//     grasp lies strictly inside the section.
// A grasp within kNodeSnap_m of a section end is taken at that end node: no element shorter
// than that is ever created (it would only make K ill-conditioned).
//
// This header also has the reference (slow, allocating) assembly of the full, unclamped K and
// load vector, used by tests and checks; the hot path lives in deformation.hpp.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/pose.hpp"
#include "frame/pipe_frame.hpp"

namespace pipegrasp::fea {

/// A grasp closer than this to a section end (m) is taken at that end node.
inline constexpr double kNodeSnap_m = 1e-6;

struct FeaSettings {
  /// Longest element (m). Sections are split into ceil(L / max_element_m) equal elements.
  /// Consistent loads make Euler–Bernoulli nodal values exact for any subdivision; finer
  /// elements only sample the deflected shape (and its maximum) between the frame's nodes.
  double max_element_m = 0.025;
  /// Gravity in the world frame (m/s²); the pipe frame sees R_p,iᵀ · gravity_world.
  Eigen::Vector3d gravity_world{0.0, 0.0, -kStandardGravity};
  /// Adds the tubes' shear deformation (Timoshenko beams); off, the beams are Euler–Bernoulli.
  bool shear = false;
};

/// Section constants of a straight circular tube element.
struct TubeProperties {
  double ea_n = 0;                  ///< E·A
  double ei_nm2 = 0;                ///< E·I, I = I_y = I_z = π(D⁴ − d⁴)/64
  double gj_nm2 = 0;                ///< G·J, J = 2I (circular tube)
  double mass_per_length_kg_m = 0;  ///< ρ·A
  /// κ·G·A, the shear rigidity; infinite: rigid in shear (Euler–Bernoulli, the default).
  double shear_rigidity_n = std::numeric_limits<double>::infinity();
};

/// Cowper's shear coefficient κ of a hollow circular section with inner/outer diameter ratio
/// `diameter_ratio` (0: solid) and Poisson's ratio `poisson`.
double shear_coefficient(double diameter_ratio, double poisson);

/// Tube constants of a PipeFrame section (its outer/inner diameter and material); with
/// `shear`, its shear rigidity κGA (otherwise infinite).
TubeProperties tube_properties(const frame::PipeFrame& frame, int section, bool shear = false);

struct BeamElement {
  int node_a = 0, node_b = 0;
  TubeProperties props;
  /// Elements with the same group have the same length, direction and properties, so they
  /// share one element matrix. A hand-built model may give every element its own group.
  int group = 0;
};

/// A clamped frame of tube elements. Built by build_beam_model, or by hand (tests).
struct BeamModel {
  std::vector<Eigen::Vector3d> nodes;  ///< m, pipe frame
  std::vector<BeamElement> elements;
  int clamped_node = 0;  ///< all 6 DOF of this node are fixed
  /// Together with model_uid: {section, elements of S before the grasp, elements after it}.
  /// Equal (model_uid, topology_key) guarantee equal topology and so equal sparsity.
  /// model_uid 0 gives no guarantee (a hand-built model).
  std::array<int, 3> topology_key{-1, 0, 0};
  std::uint64_t model_uid = 0;
};

/// Immutable per-pipe data for the FEA, shared (read-only) by all threads.
class FeaModel {
 public:
  /// Copies what the FEA needs from `frame` (which need not outlive the FeaModel). Throws
  /// std::invalid_argument if settings.max_element_m is not a positive finite number.
  explicit FeaModel(const frame::PipeFrame& frame, FeaSettings settings = {});

  const FeaSettings& settings() const noexcept { return settings_; }
  int section_count() const noexcept { return static_cast<int>(sections_.size()); }
  int frame_node_count() const noexcept { return static_cast<int>(nodes_.size()); }
  double section_length_m(int section) const;
  double total_mass_kg() const noexcept { return total_mass_kg_; }
  /// Process-unique, non-zero id of this model's content (copies share it): lets a workspace
  /// used with several pipes tell their sparsity patterns apart.
  std::uint64_t uid() const noexcept { return uid_; }

  struct SectionData {
    int from = 0, to = 0;
    double length_m = 0;
    TubeProperties props;
    int elements = 1;  ///< elements of the undivided section
  };
  const SectionData& section(int index) const {
    return sections_.at(static_cast<std::size_t>(index));
  }
  const std::vector<Eigen::Vector3d>& frame_nodes() const noexcept { return nodes_; }
  /// Elements for a span of length `length_m`: ceil(length / max_element), at least 1.
  int elements_for(double length_m) const;

 private:
  FeaSettings settings_;
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<SectionData> sections_;
  double total_mass_kg_ = 0;
  std::uint64_t uid_ = 0;
};

/// Fills `out` (reusing its capacity, so a warm call does not allocate) with the model of
/// grasp position (section, len_m), len_m measured from the section's start node. Throws
/// std::out_of_range for a section index out of range or len_m outside [0, L] by more than
/// kNodeSnap_m (or not finite).
void build_beam_model(const FeaModel& model, int section, double len_m, BeamModel& out);
BeamModel build_beam_model(const FeaModel& model, int section, double len_m);

/// Element stiffness in the pipe frame, DOF order [u_a, θ_a, u_b, θ_b] (3 each). For a tube
/// (I_y = I_z) it does not depend on the element's roll about its axis, so no reference
/// vector is needed. Requires a ≠ b.
Eigen::Matrix<double, 12, 12> element_stiffness(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                const TubeProperties& props);

/// Consistent nodal loads of the element's own weight under gravity `g` (m/s², pipe frame):
/// F = wL/2 at each end, end moments ±(L²/12) ê × w with w = ρA·g (also the Timoshenko
/// element's: a clamped–clamped beam's end moments under a uniform load do not depend on its
/// shear rigidity). Same DOF order as above.
Eigen::Matrix<double, 12, 1> element_gravity_load(const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b,
                                                  const TubeProperties& props,
                                                  const Eigen::Vector3d& g);

/// Reference assembly: the full 6N × 6N stiffness (both triangles, no clamp), DOF 6m … 6m+5
/// = [u, θ] of node m. Allocates; for tests and checks.
Eigen::SparseMatrix<double> assemble_full_stiffness(const BeamModel& model);
/// Reference assembly of the full 6N load vector for gravity `g` (pipe frame, m/s²).
Eigen::VectorXd assemble_full_gravity_load(const BeamModel& model, const Eigen::Vector3d& g);

}  // namespace pipegrasp::fea

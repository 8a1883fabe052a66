#pragma once
// The pipe assembly as a frame of straight sections between nodes (paper §3.2), and the grasp
// parametrisation of §3.3.1.
//
// Units: SI inside (metres, kilograms, pascals, radians). Node positions are in the pipe frame,
// the frame in which the trajectory's pipe poses A_p,i place the pipe in the world.
//
// Grasp frame convention. A grasp g = {S, len, φ, θ} puts the gripper's TCP on the centreline
// of section S, at distance len from S's start node (`from`). Let ê be the unit vector from
// S's start node to its end node. The reference direction r₀ is the pipe frame's +y axis
// projected onto the plane perpendicular to ê and normalised; for a section parallel to the
// pipe frame's y axis (|ê × ŷ| < 1e-9) it is the pipe frame's +z axis instead. The approach
// direction is r₀ turned by φ about ê (right hand):
//     a(φ) = cos φ · r₀ + sin φ · (ê × r₀).
// The TCP frame B_e^P then is
//     z_tcp = a            the approach: from the gripper towards the pipe centreline,
//     x_tcp = ê  (θ = 0°)  along the section; x_tcp = −ê for θ = 180°,
//     y_tcp = z_tcp × x_tcp, the direction in which the fingers close.
// So φ = 0 on a section along the pipe's x axis means the gripper approaches along +y (it sits
// on the −y side of the pipe); on a section along the pipe's y axis, along +z.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/input_error.hpp"

namespace pipegrasp::frame {

struct Material {
  std::string name;
  double density_kg_m3 = 0;
  double youngs_modulus_pa = 0;
  double shear_modulus_pa = 0;
};

struct Node {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< metres, pipe frame
};

/// Where an item of a PipeSpec came from, so that validation errors name it.
struct Origin {
  SourceLocation where;
  std::string path;  ///< field path, e.g. "pipe.sections[3]"
};

struct SectionSpec {
  std::string id;
  std::string from, to;          ///< node ids
  double outer_diameter_m = 0;
  double inner_diameter_m = 0;
  std::string material;          ///< material name
  Origin origin;
};

/// Input to PipeFrame::build: what an order file says about the pipe, not yet validated.
struct PipeSpec {
  std::vector<Material> materials;
  std::vector<Origin> material_origins;  ///< parallel to materials (may be empty)
  std::vector<Node> nodes;
  std::vector<Origin> node_origins;      ///< parallel to nodes (may be empty)
  std::vector<SectionSpec> sections;
  Origin origin;                         ///< of the pipe as a whole
};

struct Section {
  std::string id;
  int from = 0, to = 0;  ///< node indices
  int material = 0;      ///< material index
  double outer_diameter_m = 0;
  double inner_diameter_m = 0;
  double length_m = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit, from → to
  double area_m2 = 0;                 ///< π(D² − d²)/4
  double second_moment_m4 = 0;        ///< I_y = I_z = π(D⁴ − d⁴)/64
  double mass_per_length_kg_m = 0;    ///< ρ·A
};

/// One end of a section that meets a node.
struct SectionEnd {
  int section = 0;
  bool at_start = true;  ///< the node is the section's start (`from`) node
};

/// An immutable, validated pipe frame.
class PipeFrame {
 public:
  /// Validates `spec` and builds the frame. Throws InputError (at the offending item's origin)
  /// for: no sections; unknown node or material; duplicate node, section or material id;
  /// non-finite or non-positive constants or diameters; OD ≤ ID; zero-length sections (shorter
  /// than 1 µm); two sections between the same pair of nodes; a node no section uses; a
  /// disconnected frame; sections that overlap (non-adjacent centrelines closer than the sum
  /// of their outer radii, or adjacent sections folding back on each other within 1°).
  static PipeFrame build(const PipeSpec& spec);

  const std::vector<Node>& nodes() const noexcept { return nodes_; }
  const std::vector<Section>& sections() const noexcept { return sections_; }
  const std::vector<Material>& materials() const noexcept { return materials_; }
  const Section& section(int index) const { return sections_.at(static_cast<std::size_t>(index)); }
  /// Index of the section with this id, or -1.
  int section_index(const std::string& id) const;

  /// Every section end at node `node`.
  std::span<const SectionEnd> ends_at_node(int node) const;
  /// The other sections that meet section `section` at its start (or end) node: where a
  /// local search that runs off that end of the section may continue (the paper's Str3).
  std::span<const SectionEnd> neighbours(int section, bool at_start) const;

  double total_mass_kg() const;
  /// The centre of mass of the tubes in the pipe frame (m): each section's mass at its middle.
  Eigen::Vector3d centre_of_mass_m() const;
  /// Point on the centreline of `section` at distance `len_m` from its start node.
  Eigen::Vector3d point_on(int section, double len_m) const;

 private:
  std::vector<Material> materials_;
  std::vector<Node> nodes_;
  std::vector<Section> sections_;
  std::vector<std::vector<SectionEnd>> ends_at_node_;
  std::vector<std::vector<SectionEnd>> neighbours_at_start_, neighbours_at_end_;
};

/// A grasp: section index, position along it (m), grasp angle φ (rad), flip θ ∈ {0, π}.
struct Grasp {
  int section = 0;
  double len_m = 0;
  double phi_rad = 0;
  bool flipped = false;  ///< θ = 180°
};

/// The TCP pose B_e^P(g) in the pipe frame (see the convention at the top of this header).
Eigen::Isometry3d grasp_pose(const PipeFrame& frame, const Grasp& grasp);

/// Grasp approach direction reference r₀ for a section (unit, perpendicular to the section).
Eigen::Vector3d grasp_reference_direction(const Eigen::Vector3d& section_direction);

/// A grasp on the discrete search grid, by integer indices.
struct GridGrasp {
  int section = 0;
  int len_index = 0;    ///< len = len_index · len_step
  int phi_index = 0;    ///< φ = −180° + phi_index · φ_step
  int theta_index = 0;  ///< 0: θ = 0°, 1: θ = 180°
  bool operator==(const GridGrasp&) const = default;
};

/// The discrete grasp grid: per section len ∈ {0, step, …} up to the section's length
/// (inclusive when it is a multiple of the step), φ ∈ [−180°, 180°) in steps, θ ∈ {0°, 180°}.
/// Grid indices enumerate sections in order, then len, then φ, then θ.
class GraspGrid {
 public:
  GraspGrid(const PipeFrame& frame, double len_step_mm, double phi_step_deg);

  std::uint64_t size() const noexcept { return size_; }
  int len_count(int section) const { return len_counts_.at(static_cast<std::size_t>(section)); }
  int phi_count() const noexcept { return phi_count_; }
  double len_step_mm() const noexcept { return len_step_mm_; }
  double phi_step_deg() const noexcept { return phi_step_deg_; }

  std::uint64_t index_of(const GridGrasp& g) const;
  GridGrasp at(std::uint64_t index) const;

  /// Grasp positions (section, len): what a grasp's deformation depends on, independent of φ
  /// and θ. Positions are numbered like the grid, sections in order, then len, so
  /// position_index(g) = index_of(g) / (2 · phi_count()), and 0 ≤ it < position_count().
  std::uint64_t position_count() const noexcept { return position_count_; }
  std::uint64_t position_index(const GridGrasp& g) const;
  /// The grasp position of index `index` < position_count(), as a grid grasp with φ and θ
  /// indices 0. Throws std::out_of_range otherwise.
  GridGrasp position_at(std::uint64_t index) const;
  /// The grid position on `section` whose len is exactly `len_m` (the same bits grasp() gives
  /// it), as position_at() returns positions; nothing when no grid position has that len.
  std::optional<GridGrasp> position_of(int section, double len_m) const;
  double len_mm(const GridGrasp& g) const { return g.len_index * len_step_mm_; }
  double phi_deg(const GridGrasp& g) const { return -180.0 + g.phi_index * phi_step_deg_; }
  Grasp grasp(const GridGrasp& g) const;
  /// "S4:79:-155:180": section id, len mm, φ deg, θ deg.
  std::string label(const PipeFrame& frame, const GridGrasp& g) const;

 private:
  double len_step_mm_;
  double phi_step_deg_;
  int phi_count_;
  std::vector<int> len_counts_;
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint64_t> position_offsets_;
  std::uint64_t size_ = 0;
  std::uint64_t position_count_ = 0;
};

}  // namespace pipegrasp::frame

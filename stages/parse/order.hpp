#pragma once
// An order: one pipe assembly, one robot, one cell, one pipe trajectory and the settings of
// the search. Loaded from a YAML file that schemas/order.schema.yaml describes; immutable.
//
// Every field below comes from the order file; where the file leaves one out, the loader fills
// in the schema's default, which is also the default value written here (tests hold the two
// together), so that code building settings itself gets what an order file gets. Units are SI
// unless the name says otherwise.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/document.hpp"
#include "frame/pipe_frame.hpp"

namespace pipegrasp::parse {

/// grid: the discrete grasp grid (frame::GraspGrid).
struct GridSettings {
  double len_step_mm = 1;   ///< step of len along a section (mm, > 0)
  double phi_step_deg = 1;  ///< step of the grasp angle φ over [−180°, 180°) (degrees, > 0)
};

/// How the order weighs the objectives (evaluate/objectives.hpp defines them): weights stated
/// by name, or derived from an AHP pairwise comparison matrix (see ahp.hpp) whose rows and
/// columns follow the objectives' order. Exactly one of the two is given.
struct ObjectiveSettings {
  /// objective.weights: each objective's key and weight (≥ 0, at least one > 0), in the file's
  /// order; empty when the weights come from `ahp`.
  std::vector<std::pair<std::string, double>> named_weights;
  /// objective.ahp: the comparison matrix, when the weights come from one.
  std::optional<Eigen::MatrixXd> ahp;
  /// The matrix's weights (principal eigenvector, normalised to sum 1), in its row order.
  std::vector<double> ahp_weights;
  double ahp_consistency_ratio = 0;  ///< CR of the matrix (< 0.1)
};

/// optimiser.bees: the Bees Algorithm's parameters (paper Table 2; optimise/optimiser.hpp).
struct BeesSettings {
  int ns = 34;     ///< scout bees: grasps generated per iteration
  int ne = 1;      ///< elite sites (≤ nb)
  int nb = 4;      ///< best sites (≤ ns)
  int nre = 10;    ///< bees recruited by each elite site
  int nrb = 3;     ///< bees recruited by each other best site
  int stlim = 10;  ///< iterations without improvement before a site is abandoned
  // The paper gives neither the initial neighbourhood nor the shrink factor. These two came
  // out of a sweep (neighbourhood 0.05–1, shrink 0.5–0.9, stlim 5–20) over the nine Table 5
  // sets with Str3 on the three paper pipes, on seeds outside the benchmark's (1001–1020,
  // checked on 3001–3020): 96.3% of runs reach the optimum on both, against 92.8% and 93.7%
  // with 0.1 and 0.8.
  double neighbourhood = 0.2;  ///< a new site's neighbourhood, as a share of each variable's range (0, 1]
  double shrink = 0.7;         ///< factor on a site's neighbourhood after an iteration without improvement (0, 1]
};

/// optimiser.ga: the genetic algorithm's parameters (paper §6.1).
struct GaSettings {
  int population = 34;         ///< individuals per generation (≥ 2)
  double mutation_rate = 0.2;  ///< probability that a gene mutates [0, 1]
};

/// optimiser.pso: particle swarm optimisation's parameters (paper §6.1).
struct PsoSettings {
  int population = 34;        ///< particles (≥ 2)
  double connectivity = 0.1;  ///< share of the swarm in each particle's neighbourhood (0, 1]
};

/// optimiser: which search runs, and its parameters.
struct OptimiserSettings {
  std::string algorithm = "bees";  ///< bees | ga | pso | exhaustive
  std::string strategy = "str3";   ///< the Bees Algorithm's local search: str1 | str2 | str3 | str4
  std::uint32_t seed = 1;          ///< of the run's one random generator
  int max_iterations = 45;         ///< iterations at most (the first is the initial population)
  /// Stop once the best grasp is within 0.1% of this total (optimise::reaches_target).
  std::optional<double> target_cost;
  BeesSettings bees;
  GaSettings ga;
  PsoSettings pso;
};

/// collision: what counts as collision-free (collision/collision_model.hpp).
struct CollisionSettings {
  double safety_distance_m = 0.010;  ///< the least distance between checked bodies (m, ≥ 0)
  /// The largest motion of any joint between the states checked along a segment (rad, > 0): 1°.
  double max_joint_step_rad = 0.017453292519943295;
};

/// fea: the beam model of the pipe (fea/beam_model.hpp).
struct FeaSettings {
  double max_element_m = 0.025;  ///< sections are cut into beam elements no longer than this (m, > 0)
  bool shear = false;            ///< Timoshenko instead of Euler–Bernoulli beams (fea/beam_model.hpp)
};

/// approach: the straight approach before the grasp and retreat after the release
/// (evaluate/approach.hpp).
struct ApproachSettings {
  double distance_m = 0.100;  ///< from the pre-grasp pose to the grasp along the approach axis (m, ≥ 0)
  bool checked = true;        ///< a failed approach or retreat counts in Cost(C)
};

/// carriage: how the rail's carriage moves (orders on a cell with a rail; collision/cell.hpp).
struct CarriageSettings {
  bool free = false;    ///< chosen per waypoint (free) or standing at locked_m
  double locked_m = 0;  ///< the carriage's position when locked (m)
  double step_m = 0.200;            ///< free: the spacing of the positions searched (m, > 0)
  double metres_per_radian = 1.0;   ///< free: carriage travel counted as one radian in O1 (m, > 0)
  double max_step_m = 0.010;        ///< free: the largest carriage motion between checked states (m, > 0)
};

struct Order {
  std::string id;                     ///< a safe file name: results go to OUT/<id>/
  std::filesystem::path file;         ///< the order file, as given
  std::filesystem::path allowed_root; ///< references resolve inside this tree
  std::filesystem::path robot_file;   ///< canonical, inside allowed_root
  std::filesystem::path cell_file;    ///< canonical, inside allowed_root
  frame::PipeFrame pipe;              ///< the validated pipe frame
  std::vector<Eigen::Isometry3d> trajectory;  ///< A_p,i: world ← pipe, metres; waypoint 0 on the fixture
  GridSettings grid;
  ObjectiveSettings objective;
  OptimiserSettings optimiser;
  CollisionSettings collision;
  FeaSettings fea;
  ApproachSettings approach;
  CarriageSettings carriage;
  frame::Origin carriage_origin;  ///< where `carriage` is written (or the root, by default)
  std::vector<std::string> export_formats;  ///< program formats and "report", each once, in the file's order
  std::vector<frame::Origin> export_origins;  ///< where each of export_formats is written
  frame::Origin sections_origin;              ///< where pipe.sections is written
};

/// Reads and validates an order file. References to the robot and cell files are resolved
/// relative to the order and must lie inside `explicit_root` when given, otherwise inside the
/// nearest enclosing `jobs` directory (or the order's own directory when there is none).
/// Throws InputError (file, line, column, field path, what was expected) for any bad input;
/// the pipe frame is validated as PipeFrame::build describes.
Order load_order(const std::filesystem::path& file, const std::filesystem::path& explicit_root = {});

/// The same from a parsed, schema-valid document.
Order read_order(const Document& doc, const std::filesystem::path& allowed_root);

}  // namespace pipegrasp::parse

#pragma once
// An order: one pipe assembly, one robot, one cell, one pipe trajectory and the settings of
// the search. Loaded from a YAML file that schemas/order.schema.yaml describes; immutable.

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

struct GridSettings {
  double len_step_mm = 1;
  double phi_step_deg = 1;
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

struct BeesSettings {
  int ns = 34, ne = 1, nb = 4, nre = 10, nrb = 3, stlim = 10;
  // The paper gives neither the initial neighbourhood nor the shrink factor. These two came
  // out of a sweep (neighbourhood 0.05–1, shrink 0.5–0.9, stlim 5–20) over the nine Table 5
  // sets with Str3 on the three paper pipes, on seeds outside the benchmark's (1001–1020,
  // checked on 3001–3020): 96.3% of runs reach the optimum on both, against 92.8% and 93.7%
  // with 0.1 and 0.8.
  double neighbourhood = 0.2;
  double shrink = 0.7;
};
struct GaSettings {
  int population = 34;
  double mutation_rate = 0.2;
};
struct PsoSettings {
  int population = 34;
  double connectivity = 0.1;
};

struct OptimiserSettings {
  std::string algorithm = "bees";  ///< bees | ga | pso | exhaustive
  std::string strategy = "str3";   ///< str1 | str2 | str3 (bees only)
  std::uint32_t seed = 1;
  int max_iterations = 45;
  std::optional<double> target_cost;
  BeesSettings bees;
  GaSettings ga;
  PsoSettings pso;
};

struct CollisionSettings {
  double safety_distance_m = 0.010;
  double max_joint_step_rad = 0.017453292519943295;  ///< 1°
};

struct FeaSettings {
  double max_element_m = 0.025;
};

struct ApproachSettings {
  double distance_m = 0.100;
  bool checked = true;
};

struct Order {
  std::string id;
  std::filesystem::path file;         ///< the order file, as given
  std::filesystem::path allowed_root; ///< references resolve inside this tree
  std::filesystem::path robot_file;   ///< canonical, inside allowed_root
  std::filesystem::path cell_file;    ///< canonical, inside allowed_root
  frame::PipeFrame pipe;
  std::vector<Eigen::Isometry3d> trajectory;  ///< A_p,i: world ← pipe, metres
  GridSettings grid;
  ObjectiveSettings objective;
  OptimiserSettings optimiser;
  CollisionSettings collision;
  FeaSettings fea;
  ApproachSettings approach;
  std::vector<std::string> export_formats;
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

#pragma once
// Everything a command needs for one order: the order, its cell and robot, and the
// evaluation problem built from them.

#include <filesystem>
#include <memory>
#include <string>

#include "collision/cell.hpp"
#include "evaluate/evaluator.hpp"
#include "kinematics/robot.hpp"
#include "parse/order.hpp"

namespace pipegrasp::cli {

struct OrderContext {
  parse::Order order;
  std::unique_ptr<collision::Cell> cell;
  std::unique_ptr<kinematics::Robot> robot;
  std::unique_ptr<evaluate::Problem> problem;
};

/// Loads an order and what it references, and checks that they fit together before any work:
/// every program format in `export:` is one the robot's controller runs (the vendor's, with a
/// gripper output the controller has); the gripper closes on at least one section of the pipe;
/// and no part of the robot that no joint moves (its base) is within the safety distance of a
/// cell obstacle, which would fail every configuration. InputError, at the offending field, on
/// bad input.
OrderContext load_order_context(const std::filesystem::path& file, const std::filesystem::path& root);

/// Parses "S4:79:-155:180" (section id, len mm, φ deg, θ deg) into a grid grasp of `grid`.
/// Throws InputError naming `option` when the text is malformed or off the grid.
frame::GridGrasp parse_grasp_label(const std::string& text, const frame::PipeFrame& pipe,
                                   const frame::GraspGrid& grid, const std::string& option);

/// Writes `contents` to `file` through a temporary file and a rename, so that readers never
/// see a partial file. Creates the parent directories.
void write_file_atomically(const std::filesystem::path& file, const std::string& contents);

}  // namespace pipegrasp::cli

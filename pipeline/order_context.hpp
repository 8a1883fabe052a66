#pragma once
// Everything a command needs for one order: the order, its cell and robot, and the
// evaluation problem built from them. Also how a command writes its outputs: checked before
// any work, written atomically, an order's files published together.

#include <filesystem>
#include <functional>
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

/// The cell and the robot an order references. When the referenced file is not a document of
/// that kind at all (InputError::Scope::file or syntax: a URDF named as the robot, a directory,
/// a binary file), the InputError names the order's `cell` or `robot` field, with the
/// referenced file's own message after it; other problems are reported in the referenced file.
collision::Cell load_order_cell(const parse::Order& order);
kinematics::Robot load_order_robot(const parse::Order& order, const collision::Cell& cell);

/// Parses "S4:79:-155:180" (section id, len mm, φ deg, θ deg) into a grid grasp of `grid`.
/// Throws InputError naming `option` when the text is malformed or off the grid.
frame::GridGrasp parse_grasp_label(const std::string& text, const frame::PipeFrame& pipe,
                                   const frame::GraspGrid& grid, const std::string& option);

/// Makes sure that `dir` is, or can be made, a directory that files can be written in, before
/// any work is done: creates it, writes and removes a 64 KiB probe. Throws InputError naming
/// `option` (bad input, exit status 2) when `dir` is a file, or its file system is read-only,
/// full, or forbids writing; directories it created for the check are removed again then.
void check_output_directory(const std::filesystem::path& dir, const std::string& option);

/// Writes `contents` to `file` through a temporary file in the same directory
/// (`.<name>.tmp-<host>-<pid>`), flushed to disk and renamed over `file`, so that readers
/// never see a partial file. Creates the parent directories. Throws std::runtime_error naming
/// the file and the system's reason (e.g. "No space left on device"); the temporary is removed.
void write_file_atomically(const std::filesystem::path& file, const std::string& contents);

/// Removes the temporaries of write_file_atomically() in `dir` (not below it) that a process
/// of this host left behind when it was killed: those whose process no longer runs.
/// Temporaries of other hosts (a shared file system) are left alone. Returns how many it
/// removed; a directory that cannot be read has none.
int remove_stale_temporaries(const std::filesystem::path& dir);

/// Publishes one order's outputs so that its result.json is never beside programs of another
/// run: removes the old `result_file` first, then runs `write_outputs` (the programs and
/// report), then writes `result_text` to `result_file` atomically, last, which marks the order
/// done. A process killed in between leaves the new programs without a result.json, which a
/// rerun redoes.
void publish_order_outputs(const std::filesystem::path& result_file, const std::string& result_text,
                           const std::function<void()>& write_outputs);

}  // namespace pipegrasp::cli

#pragma once
// What a grasp evaluation reads of an order, gathered once: the pipe, its trajectory and every
// setting of the evaluation. A Problem keeps these settings (not the order), so an order's other
// fields (id, optimiser, exports, comments) cannot reach an evaluation; and write_key() below,
// which every cache key of evaluations is built from, is the one list of what does.

#include <vector>

#include <Eigen/Geometry>

#include "core/key_writer.hpp"
#include "evaluate/objectives.hpp"
#include "frame/pipe_frame.hpp"
#include "parse/order.hpp"

namespace pipegrasp::evaluate {

struct ProblemSettings {
  /// The pipe assembly (its frame model, SI units).
  frame::PipeFrame pipe;
  /// A_p,i: the pipe's pose in the world at each waypoint (m), waypoint 0 on the fixture.
  std::vector<Eigen::Isometry3d> trajectory;
  /// The grasp grid's steps (len in mm, φ in degrees).
  parse::GridSettings grid;
  /// w_k of each objective (objectives.hpp), after AHP when the order gives a matrix.
  ObjectiveVector weights;
  /// The safety distance and the largest joint step between checked states.
  parse::CollisionSettings collision;
  /// The largest beam element of the FEA.
  parse::FeaSettings fea;
  /// The approach and retreat distance, and whether their checks count in Cost(C).
  parse::ApproachSettings approach;
  /// Where the rail's carriage stands, or how a free one is searched (cells with a rail).
  parse::CarriageSettings carriage;
};

/// The settings of `order` (its weights through weights_of()).
ProblemSettings problem_settings(const parse::Order& order);

/// Writes every field of `settings` into `key`, labelled, in a fixed order: the part of a grasp
/// evaluation's cache key that comes from the order. Exact doubles, so any change of a field's
/// value changes the key.
void write_key(const ProblemSettings& settings, KeyWriter& key);

/// Writes the pipe as the frame model holds it (materials' constants, node positions, sections'
/// end nodes, material and diameters): what both the evaluations' and the deformations' keys
/// need of it.
void write_pipe_key(const frame::PipeFrame& pipe, KeyWriter& key);

}  // namespace pipegrasp::evaluate

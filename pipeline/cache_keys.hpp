#pragma once
// Cache keys for grasp evaluations, and the value format of a cached GraspScore.
//
// The context key is a ContentHasher digest of a canonical serialisation of everything a grasp
// evaluation depends on, in a fixed, labelled order:
//   key format version, evaluate::kEvaluatorVersion;
//   the robot file's and its URDF's contents (robots carry no meshes: the loader refuses mesh
//   collision geometry, so there are no further files), the cell file's contents and the
//   contents of every mesh it references (in obstacle order, with the obstacle's name);
//   the pipe as the parsed frame holds it (materials' constants, node positions, sections'
//   end nodes, material and diameters, all as exact doubles) — not the order file's text, so
//   the order id, optimiser, seed, export formats, description and comments do not change it;
//   the trajectory (each pose's 4 × 4 matrix, exact doubles); the safety distance; the joint
//   step resolution; the FEA maximum element size; the weights after AHP (exact doubles); the
//   grid steps; the approach distance and whether approaches are checked (a failed approach or
//   retreat counts in Cost(C)); and the single-IK flag.
// Anything else in the order (id, description, optimiser, export) does not reach the evaluator.
// Paths never enter the key, so moving the jobs tree keeps the cache valid.
//
// A record's index is the grasp's GraspGrid::index_of, which is well defined because the grid
// steps and the pipe's sections are part of the context.
//
// O2 results are not stored separately (RecordKind::deformation is unused): one FEA per grasp
// position costs about a millisecond and is memoised per process by fea::DeformationMemo, and
// a stored grasp evaluation already contains its O2.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "collision/cell.hpp"
#include "evaluate/evaluator.hpp"
#include "kinematics/robot.hpp"
#include "parse/order.hpp"

namespace pipegrasp::cli {

/// The context key of `order` evaluated with `robot` and `cell` (see the file comment). Reads
/// the robot, URDF, cell and mesh files; throws std::runtime_error when one cannot be read.
/// `evaluator_version` exists so that tests can show a version bump changes the key.
std::string context_key(const parse::Order& order, const kinematics::Robot& robot,
                        const collision::Cell& cell, bool single_ik,
                        int evaluator_version = evaluate::kEvaluatorVersion);

/// Size in bytes of an encoded GraspScore.
inline constexpr std::size_t kEncodedScoreBytes = 41;

/// The cache value of a score: a format byte (1), constraint_cost as a 64-bit little-endian
/// integer, then total, joint_motion, deformation_mm and manipulability as the little-endian
/// bytes of their IEEE-754 bit patterns. Exact: decode(encode(s)) equals s bit for bit.
std::string encode_score(const evaluate::GraspScore& score);
/// The score of a cache value, or nothing when the bytes are not an encode_score() value (a
/// value of another format is then re-evaluated rather than trusted).
std::optional<evaluate::GraspScore> decode_score(std::string_view bytes);

}  // namespace pipegrasp::cli

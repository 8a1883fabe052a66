#pragma once
// Cache keys of the two kinds of record in the memo cache, complete grasp evaluations and O2
// results per grasp position, and the deformation record's format. (The evaluation record's
// format lives with the evaluator: evaluate/evaluation_record.hpp.)
//
// Grasp evaluations. The context key is a ContentHasher digest of a canonical serialisation
// of everything a grasp evaluation depends on, in a fixed, labelled order:
//   key format version, the record format (evaluate::kEvaluationRecordFormat),
//   evaluate::kEvaluatorVersion; the robot file's and its URDF's contents (robots carry no
//   meshes: the loader refuses mesh collision geometry, so there are no further files), the
//   cell file's contents and the contents of every mesh it references (in obstacle order, with
//   the obstacle's name); every field of the problem's evaluate::ProblemSettings, as
//   evaluate::write_key() writes them (the pipe as the parsed frame holds it — not the order
//   file's text, so the order id, optimiser, seed, export formats, description and comments do
//   not change it —, the trajectory, the safety distance, the joint step resolution, the FEA
//   maximum element size, the weights after AHP, the grid steps, the approach distance and
//   whether approaches are checked); and the single-IK flag.
// Paths never enter the key, so moving the jobs tree keeps the cache valid. A record's index
// is the grasp's GraspGrid::index_of, which is well defined because the grid steps and the
// pipe's sections are part of the context.
//
// Deformations. O2 does not depend on the robot, the cell, φ or θ, so its context holds only
// what the FEA reads: key format, fea::kDeformationVersion, the pipe as above, the FEA
// settings the problem was built with (maximum element size, gravity), the trajectory's
// orientations R_p,i (not its positions: gravity in the pipe frame depends on the rotation
// only) and the len grid step. A record's index is the grasp position's
// GraspGrid::position_index, well defined because the pipe and the len step are in the key.
// An order on another robot or cell, or with other weights or safety settings, thus reuses
// the deformations of the same pipe along the same trajectory.
//
// Deformation record, format 1: byte 0 format (1); bytes 1–2 n, unsigned 16 bit; then o2_mm
// and the n values max_deform_mm[0 … n − 1], little-endian IEEE-754 doubles (11 + 8n bytes).
// A decoder accepts exactly what the encoder writes; anything else decodes as nothing (a miss).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "evaluate/evaluation_record.hpp"
#include "fea/deformation.hpp"

namespace pipegrasp::cli {

/// The context key of `problem`'s grasp evaluations (see the file comment). Reads the robot,
/// URDF, cell and mesh files; throws std::runtime_error when one cannot be read.
/// `evaluator_version` exists so that tests can show a version bump changes the key.
std::string context_key(const evaluate::Problem& problem, bool single_ik,
                        int evaluator_version = evaluate::kEvaluatorVersion);

/// The context key of `problem`'s deformations (see the file comment). `deformation_version`
/// exists so that tests can show a version bump changes the key.
std::string deformation_context_key(const evaluate::Problem& problem,
                                    int deformation_version = fea::kDeformationVersion);

/// The format byte of deformation records.
inline constexpr std::uint8_t kDeformationRecordFormat = 1;

/// The record of one position's deformation. Throws std::invalid_argument for more than 65535
/// waypoints.
std::string encode_deformation(const fea::PositionDeformation& deformation);
/// The deformation a record holds, or nothing when `bytes` is not a format-1 record of
/// `waypoint_count` waypoints.
std::optional<fea::PositionDeformation> decode_deformation(std::string_view bytes,
                                                           std::size_t waypoint_count);

}  // namespace pipegrasp::cli

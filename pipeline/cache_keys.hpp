#pragma once
// Cache keys and value formats of the two kinds of record in the memo cache: complete grasp
// evaluations and O2 results per grasp position.
//
// Grasp evaluations. The context key is a ContentHasher digest of a canonical serialisation
// of everything a grasp evaluation depends on, in a fixed, labelled order:
//   key format version, the record format (kEvaluationRecordFormat), evaluate::kEvaluatorVersion;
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
// Value formats. Every value starts with a format byte; integers and doubles are little-endian
// whatever the host (doubles as the bytes of their IEEE-754 bit pattern, so they are exact:
// −0, subnormals and NaN payloads survive). A decoder accepts exactly the bytes its encoder
// writes for some input — the right format byte, no unknown flag, the length that the header
// implies, status codes in range, zero padding bits — and anything else (a truncated value,
// garbage, a record of another format) decodes as nothing, which the caller treats as a miss
// and evaluates afresh. A format change must change the format byte and (through
// kEvaluationRecordFormat or the key format) the context key, because the store keeps the
// first value written under a key: a new-format value could never replace an old one.
//
// Grasp evaluation record, format 2 (n waypoints):
//   byte 0      format, 2
//   byte 1      flags: bit 0 objectives present, bit 1 path present, bit 2 waypoint statuses
//               present, bit 3 cut flags present, bit 4 approach failed; bits 5–7 zero
//   bytes 2–5   constraint cost, unsigned 32 bit
//   bytes 6–7   n, unsigned 16 bit
//   then        [path]     n × 6 joint values (rad), doubles
//               [statuses] ⌈n / 4⌉ bytes, 2 bits per waypoint (waypoint i at bits 2·(i mod 4)
//                          of byte i / 4): 0 ok, 1 unreachable, 2 colliding
//               [cut]      ⌈(n − 1) / 8⌉ bytes, 1 bit per segment (segment i at bit i mod 8 of
//                          byte i / 8)
//               [objectives] total, joint_motion, deformation_mm, manipulability, doubles
// Absent statuses mean every waypoint is ok; absent objectives mean the infeasible defaults
// (total = GraspScore::kInfinityCost, the others +0), which is what every infeasible grasp
// has. The path is present for feasible grasps only, so with the paper's 11-waypoint
// trajectories an infeasible record takes 8 to 13 bytes and a feasible one 568.
//
// Deformation record, format 1: byte 0 format (1); bytes 1–2 n, unsigned 16 bit; then o2_mm
// and the n values max_deform_mm[0 … n − 1], doubles (11 + 8n bytes).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "collision/cell.hpp"
#include "evaluate/evaluator.hpp"
#include "fea/deformation.hpp"
#include "kinematics/robot.hpp"
#include "parse/order.hpp"

namespace pipegrasp::cli {

/// The context key of `order` evaluated with `robot` and `cell` (see the file comment). Reads
/// the robot, URDF, cell and mesh files; throws std::runtime_error when one cannot be read.
/// `evaluator_version` exists so that tests can show a version bump changes the key.
std::string context_key(const parse::Order& order, const kinematics::Robot& robot,
                        const collision::Cell& cell, bool single_ik,
                        int evaluator_version = evaluate::kEvaluatorVersion);

/// The context key of `problem`'s deformations (see the file comment). `deformation_version`
/// exists so that tests can show a version bump changes the key.
std::string deformation_context_key(const evaluate::Problem& problem,
                                    int deformation_version = fea::kDeformationVersion);

/// The format byte of grasp evaluation records; part of the grasp context key.
inline constexpr std::uint8_t kEvaluationRecordFormat = 2;
/// The format byte of deformation records.
inline constexpr std::uint8_t kDeformationRecordFormat = 1;

/// A grasp evaluation as the cache holds it: the score and what last_detail() showed.
struct CachedEvaluation {
  evaluate::GraspScore score;
  std::vector<kinematics::Joints> path;               ///< per waypoint; empty unless feasible
  std::vector<evaluate::WaypointStatus> waypoints;    ///< per waypoint
  std::vector<std::uint8_t> cut_segments;             ///< per segment, 0 or 1; empty: not examined
  bool approach_failed = false;
  /// A view of this record as an EvaluationDetail (valid while the record lives).
  evaluate::EvaluationDetail detail() const noexcept;
};

/// The record of an evaluation with `score` and `detail`. Throws std::invalid_argument when the
/// detail is inconsistent (more than 65535 waypoints, a path or cut flags of the wrong length)
/// or the constraint cost is negative.
std::string encode_evaluation(const evaluate::GraspScore& score, const evaluate::EvaluationDetail& detail);
/// The same record in two steps, for an evaluator that sees the detail and the score at
/// different moments: begin writes everything the detail holds into `out` (replacing its
/// contents, reusing its capacity), finish adds what the score holds. Same preconditions.
void begin_evaluation_record(const evaluate::EvaluationDetail& detail, std::string& out);
void finish_evaluation_record(const evaluate::GraspScore& score, std::string& out);

/// The evaluation a record holds, or nothing when `bytes` is not a format-2 record.
std::optional<CachedEvaluation> decode_evaluation(std::string_view bytes);
/// Only the score of a record, without allocating; nothing when `bytes` is not a format-2
/// record of `waypoint_count` waypoints (the whole record is checked, as decode_evaluation does).
std::optional<evaluate::GraspScore> decode_evaluation_score(std::string_view bytes,
                                                            std::size_t waypoint_count);

/// The record of one position's deformation. Throws std::invalid_argument for more than 65535
/// waypoints.
std::string encode_deformation(const fea::PositionDeformation& deformation);
/// The deformation a record holds, or nothing when `bytes` is not a format-1 record of
/// `waypoint_count` waypoints.
std::optional<fea::PositionDeformation> decode_deformation(std::string_view bytes,
                                                           std::size_t waypoint_count);

}  // namespace pipegrasp::cli

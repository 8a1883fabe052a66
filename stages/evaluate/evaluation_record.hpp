#pragma once
// The version of what evaluate() computes, and the record that stores one evaluation's outcome
// (its score and EvaluationDetail) in the memo cache. The record is derived from the types it
// stores: the objectives part is GraspScore's total and ObjectiveVector in kObjectives' order,
// the path Joints of the robot's joint count.
//
// Record format 2 (n waypoints, J joints per configuration). Integers and doubles are
// little-endian whatever the host (doubles as the bytes of their IEEE-754 bit pattern, so they
// are exact: −0, subnormals and NaN payloads survive):
//   byte 0      format, 2
//   byte 1      flags: bit 0 objectives present, bit 1 path present, bit 2 waypoint statuses
//               present, bit 3 cut flags present, bit 4 approach failed; bits 5–7 zero
//   bytes 2–5   constraint cost, unsigned 32 bit
//   bytes 6–7   n, unsigned 16 bit
//   then        [path]       n × J joint values, doubles
//               [statuses]   ⌈n / 4⌉ bytes, 2 bits per waypoint (waypoint i at bits
//                            2·(i mod 4) of byte i / 4): 0 ok, 1 unreachable, 2 colliding
//               [cut]        ⌈(n − 1) / 8⌉ bytes, 1 bit per segment (segment i at bit i mod 8
//                            of byte i / 8)
//               [objectives] total, then each objective's value, doubles
// Absent statuses mean every waypoint is ok; absent objectives mean the infeasible defaults
// (total = GraspScore::kInfinityCost, the objectives +0), which is what every infeasible grasp
// has. The path is present for feasible grasps only, so with the paper's 11-waypoint
// trajectories on a six-joint robot an infeasible record takes 8 to 13 bytes and a feasible one
// 568.
//
// A decoder accepts exactly the bytes its encoder writes for some input — the right format
// byte, no unknown flag, the length the header implies, status codes in range, zero padding
// bits — and anything else (a truncated value, garbage, a record of another format) decodes as
// nothing, which the caller treats as a miss and evaluates afresh. A change of the layout must
// change kEvaluationRecordFormat, which is part of every evaluation's cache key: the store keeps
// the first value written under a key, so a new-format value could never replace an old one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::evaluate {

/// Bump whenever a change to the evaluation can change any result: it is part of every cache
/// key, so stale cached evaluations can never be reused.
/// 2: approach and retreat checks count in Cost(C).
/// 3: the OPW closed form's sines and cosines from its vectors (solutions differ by rounding).
/// 4: the OPW closed form's arc tangents from glibc's atan (solutions differ by rounding).
inline constexpr int kEvaluatorVersion = 4;

/// The format byte of evaluation records; part of the evaluations' cache key.
inline constexpr std::uint8_t kEvaluationRecordFormat = 2;

/// An evaluation as a record holds it: the score and what last_detail() showed.
struct EvaluationRecord {
  GraspScore score;
  std::vector<kinematics::Joints> path;     ///< per waypoint; empty unless feasible
  std::vector<WaypointStatus> waypoints;    ///< per waypoint
  std::vector<std::uint8_t> cut_segments;   ///< per segment, 0 or 1; empty: not examined
  bool approach_failed = false;
  /// A view of this record as an EvaluationDetail (valid while the record lives).
  EvaluationDetail detail() const noexcept;
};

/// The record of an evaluation with `score` and `detail`. Throws std::invalid_argument when the
/// detail is inconsistent (more than 65535 waypoints, a path or cut flags of the wrong length,
/// path configurations of different joint counts) or the constraint cost is negative.
std::string encode_evaluation(const GraspScore& score, const EvaluationDetail& detail);
/// The same record in two steps, for an evaluator that sees the detail and the score at
/// different moments: begin writes everything the detail holds into `out` (replacing its
/// contents, reusing its capacity), finish adds what the score holds. Same preconditions.
void begin_evaluation_record(const EvaluationDetail& detail, std::string& out);
void finish_evaluation_record(const GraspScore& score, std::string& out);

/// The evaluation a record of configurations with `joint_count` joints holds, or nothing when
/// `bytes` is not such a record.
std::optional<EvaluationRecord> decode_evaluation(std::string_view bytes, std::size_t joint_count);
/// Only the score of a record, without allocating; nothing when `bytes` is not a record of
/// `waypoint_count` waypoints and `joint_count` joints (the whole record is checked, as
/// decode_evaluation does).
std::optional<GraspScore> decode_evaluation_score(std::string_view bytes, std::size_t waypoint_count,
                                                  std::size_t joint_count);

}  // namespace pipegrasp::evaluate

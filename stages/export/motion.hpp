#pragma once
// The whole robot job as the exporters see it: an ordered list of joint-space moves with the
// gripper events between them and a time stamp for each, in the URDF's joint values.
//
// The optimiser only decides the post-grasp path; a cell needs the complete job. A Motion is
//
//   [home] ─► pre_grasp ─► approach* ─► grasp [close] ─► carry* ─► release [open] ─► retreat+ ─► [home]
//
// - home: the robot's home pose (robot file's home_deg), when it has one: the first and the last
//   move, so that the job starts and ends where the cell expects the robot. The programs move
//   there at the programmed speed; the ROS trajectory and the CSV start there at t = 0 (the
//   caller must bring the robot to it first).
// - home on a rail: the carriage travels with the arm folded, so the job starts with home (the
//   carriage at home) then home beside the grasp (the carriage where the job starts), and ends
//   with home beside the release then home.
// - pre_grasp: exactly one, the first move without a home: the grasp pose retracted along the
//   approach axis. Without a home the robot gets there from wherever it stands, the ROS
//   trajectory and the CSV start there at t = 0.
// - approach: optional intermediate configurations on the straight line from the pre-grasp to
//   the grasp pose, so that the joint-interpolated motion stays close to that line.
// - grasp: exactly one; its configuration is the optimised path's first waypoint (the chosen IK
//   branch at waypoint 0). The gripper closes after the robot has stopped there.
// - carry: the optimised path's waypoints 1 … n−2, in order.
// - release: exactly one; the path's last waypoint. The gripper opens after the robot stopped.
// - retreat: at least one; configurations leaving the released pipe, the last one the end of
//   the job.
//
// Every move is a joint-interpolated motion from the previous move's target to its own; no
// exporter changes a target, so the program reaches exactly the configurations that planning
// checked. build_motion() assembles a Motion from those pieces and stamps the times.

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "kinematics/robot.hpp"
#include "kinematics/types.hpp"

namespace pipegrasp::exporter {

/// A motion that cannot be exported (bad structure, non-finite values, out of the controller's
/// limits, wrong vendor, unknown format, bad program name). what() is a complete sentence fit
/// for the user; the caller decides whether it is bad input or an internal error.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MoveKind { home, pre_grasp, approach, grasp, carry, release, retreat };
/// "home", "pre_grasp", "approach", … as in the enum; used in comments of the programs and messages.
std::string_view to_string(MoveKind kind) noexcept;

/// What the gripper does once the robot has stopped at a move's target.
enum class GripperAction { none, close, open };

struct Move {
  MoveKind kind = MoveKind::carry;
  kinematics::Joints q{};  ///< target configuration, URDF joint values (rad)
  /// close exactly on the grasp move, open exactly on the release move, none elsewhere.
  GripperAction gripper_after = GripperAction::none;
  /// When the robot arrives at q, from the start of the job (the first move's arrival is 0).
  double time_from_start_s = 0.0;
  /// How long the robot stands still at q after arriving (gripper closing or opening) before
  /// the next move starts; > 0 where the gripper acts, 0 elsewhere.
  double hold_s = 0.0;
};

/// Speeds and pauses shared by the time parametrisation and the vendor programs, so that the
/// time stamps and the programs describe the same motion.
struct MotionSettings {
  /// Fraction (0, 1] of each joint's URDF velocity limit used for the moves; the vendor programs
  /// program the same fraction as their axis speed override ($VEL_AXIS, VelSet, movej v).
  double speed_fraction = 0.25;
  /// Time (s, > 0) a joint takes to reach its cruise speed from rest: the acceleration of joint
  /// i is speed_fraction · v_max,i / acceleration_time_s.
  double acceleration_time_s = 0.25;
  /// Shortest duration (s, > 0) of one move, so that tiny moves still get strictly increasing
  /// time stamps and a controller never sees an impulsive command.
  double min_segment_s = 0.1;
  /// Time (s, > 0) the robot stands still while the gripper closes or opens.
  double gripper_dwell_s = 0.5;
  /// Blend radius (m, ≥ 0) on carry moves; 0 means an exact stop at every waypoint. Default 0
  /// because the planner checks the joint-interpolated segments between waypoints for
  /// collision; blending cuts the corners, which those checks do not cover. Grasp, release,
  /// pre-grasp, approach and retreat moves always stop exactly.
  double carry_blend_m = 0.0;
};

struct Motion {
  std::vector<Move> moves;
  MotionSettings settings;

  /// Arrival time of the last move (s); 0 for an empty motion.
  double duration_s() const noexcept;
};

/// The pieces of a job as planning produces them, all in URDF joint values (rad).
struct MotionPlan {
  /// The robot's home pose: the job's first and last move when set.
  std::optional<kinematics::Joints> home;
  kinematics::Joints pre_grasp{};
  /// Intermediate configurations of the straight approach, pre-grasp → grasp (may be empty).
  std::vector<kinematics::Joints> approach;
  /// The optimised joint path, one configuration per pipe waypoint, at least two:
  /// path.front() is the grasp, path.back() the release.
  std::vector<kinematics::Joints> path;
  /// The retreat after release, at least one configuration; the last one ends the job.
  std::vector<kinematics::Joints> retreat;
};

/// Assembles the Motion described at the top of this file from `plan` and stamps its times
/// with assign_times(). Throws ExportError when the path has fewer than two waypoints, the
/// retreat is empty, a value is not finite or `settings` is out of range.
Motion build_motion(const kinematics::Robot& robot, const MotionPlan& plan,
                    const MotionSettings& settings = {});

/// Duration (s) of the joint-interpolated move from `from` to `to`: every joint runs a
/// rest-to-rest trapezoidal profile with cruise speed v_i = speed_fraction · v_max,i (the URDF
/// velocity limit) and acceleration a_i = v_i / acceleration_time_s, i.e.
///   t_i = |Δq_i| / v_i + v_i / a_i      when |Δq_i| ≥ v_i² / a_i (the cruise speed is reached),
///   t_i = 2 · sqrt(|Δq_i| / a_i)        otherwise (triangular profile);
/// the move takes max(min_segment_s, max_i t_i), rounded up to a whole millisecond so that
/// time stamps are exact in milliseconds. Slower joints are synchronised to the slowest one
/// (scaled down), so no joint exceeds its fraction of the limit.
double segment_duration_s(const kinematics::Robot& robot, const kinematics::Joints& from,
                          const kinematics::Joints& to, const MotionSettings& settings);

/// Stamps time_from_start_s and hold_s of every move from motion.settings: the first move
/// (home or pre-grasp) arrives at 0; each later move arrives segment_duration_s() after the previous move's
/// arrival plus its hold; hold_s is gripper_dwell_s where the gripper acts and 0 elsewhere.
/// Deterministic: times are accumulated in whole milliseconds. Throws ExportError when the
/// settings are out of range.
void assign_times(const kinematics::Robot& robot, Motion& motion);

/// Checks the structure described at the top of this file, finite joint values, gripper events
/// on exactly the grasp and release moves, hold_s > 0 exactly there and strictly increasing
/// times (each arrival later than the previous arrival plus its hold). Throws ExportError naming
/// the first offending move (0-based index and kind).
void check_motion(const Motion& motion);

}  // namespace pipegrasp::exporter

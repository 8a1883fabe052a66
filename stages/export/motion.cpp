#include "export/motion.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace pipegrasp::exporter {

namespace {

using kinematics::Joints;

bool finite(const Joints& q) {
  for (double v : q) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string describe(std::size_t index, const Move& move) {
  return "move " + std::to_string(index) + " (" + std::string(to_string(move.kind)) + ")";
}

void check_settings(const MotionSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(s.speed_fraction) || s.speed_fraction > 1.0)
    throw ExportError("motion settings: speed_fraction must lie in (0, 1], got " +
                      std::to_string(s.speed_fraction));
  if (!positive(s.acceleration_time_s))
    throw ExportError("motion settings: acceleration_time_s must be > 0 s");
  if (!positive(s.min_segment_s)) throw ExportError("motion settings: min_segment_s must be > 0 s");
  if (!positive(s.gripper_dwell_s))
    throw ExportError("motion settings: gripper_dwell_s must be > 0 s (the gripper needs time)");
  if (!std::isfinite(s.carry_blend_m) || s.carry_blend_m < 0.0)
    throw ExportError("motion settings: carry_blend_m must be >= 0 m");
}

// Whole milliseconds, rounded up; the small slack keeps values that are already whole (up to
// floating-point noise) from gaining a millisecond.
std::int64_t ceil_ms(double seconds) {
  return static_cast<std::int64_t>(std::ceil(seconds * 1000.0 - 1e-6));
}

}  // namespace

std::string_view to_string(MoveKind kind) noexcept {
  switch (kind) {
    case MoveKind::home: return "home";
    case MoveKind::pre_grasp: return "pre_grasp";
    case MoveKind::approach: return "approach";
    case MoveKind::grasp: return "grasp";
    case MoveKind::carry: return "carry";
    case MoveKind::release: return "release";
    case MoveKind::retreat: return "retreat";
  }
  return "unknown";
}

double Motion::duration_s() const noexcept {
  return moves.empty() ? 0.0 : moves.back().time_from_start_s;
}

double segment_duration_s(const kinematics::Robot& robot, const Joints& from, const Joints& to,
                          const MotionSettings& settings) {
  check_settings(settings);
  double longest = settings.min_segment_s;
  for (std::size_t i = 0; i < robot.joint_count(); ++i) {
    const double distance = std::abs(to[i] - from[i]);
    const double v = settings.speed_fraction * robot.joints()[i].limit.max_velocity;
    const double a = v / settings.acceleration_time_s;
    const double t = distance >= v * v / a ? distance / v + v / a : 2.0 * std::sqrt(distance / a);
    if (t > longest) longest = t;
  }
  return static_cast<double>(ceil_ms(longest)) / 1000.0;
}

void assign_times(const kinematics::Robot& robot, Motion& motion) {
  check_settings(motion.settings);
  const std::int64_t dwell_ms = ceil_ms(motion.settings.gripper_dwell_s);
  std::int64_t arrival_ms = 0;
  for (std::size_t k = 0; k < motion.moves.size(); ++k) {
    Move& move = motion.moves[k];
    if (k > 0) {
      const Move& previous = motion.moves[k - 1];
      const double segment = segment_duration_s(robot, previous.q, move.q, motion.settings);
      arrival_ms += (previous.gripper_after != GripperAction::none ? dwell_ms : 0) +
                    static_cast<std::int64_t>(std::llround(segment * 1000.0));
    }
    move.time_from_start_s = static_cast<double>(arrival_ms) / 1000.0;
    move.hold_s =
        move.gripper_after != GripperAction::none ? static_cast<double>(dwell_ms) / 1000.0 : 0.0;
  }
}

Motion build_motion(const kinematics::Robot& robot, const MotionPlan& plan,
                    const MotionSettings& settings) {
  check_settings(settings);
  if (plan.path.size() < 2)
    throw ExportError(
        "motion plan: the path needs at least two waypoints (grasp and release), got " +
        std::to_string(plan.path.size()));
  if (plan.retreat.empty())
    throw ExportError("motion plan: the retreat needs at least one configuration");

  Motion motion;
  motion.settings = settings;
  auto add = [&](MoveKind kind, const Joints& q, GripperAction action = GripperAction::none) {
    motion.moves.push_back(Move{kind, q, action, 0.0, 0.0});
  };
  if (plan.home && plan.home->size() != plan.pre_grasp.size())
    throw ExportError("motion plan: the home pose has another number of joints than the job");
  // On a rail the carriage travels with the arm folded at home (evaluate/approach.hpp).
  const bool travels = plan.home && plan.home->size() > kinematics::kArmJoints;
  if (plan.home) add(MoveKind::home, *plan.home);
  if (travels) add(MoveKind::home, kinematics::with_external_axes_of(*plan.home, plan.pre_grasp));
  add(MoveKind::pre_grasp, plan.pre_grasp);
  for (const Joints& q : plan.approach) add(MoveKind::approach, q);
  add(MoveKind::grasp, plan.path.front(), GripperAction::close);
  for (std::size_t i = 1; i + 1 < plan.path.size(); ++i) add(MoveKind::carry, plan.path[i]);
  add(MoveKind::release, plan.path.back(), GripperAction::open);
  for (const Joints& q : plan.retreat) add(MoveKind::retreat, q);
  if (travels) add(MoveKind::home, kinematics::with_external_axes_of(*plan.home, plan.retreat.back()));
  if (plan.home) add(MoveKind::home, *plan.home);

  for (std::size_t k = 0; k < motion.moves.size(); ++k) {
    if (!finite(motion.moves[k].q))
      throw ExportError("motion plan: " + describe(k, motion.moves[k]) +
                        " has a non-finite joint value");
  }
  assign_times(robot, motion);
  return motion;
}

void check_motion(const Motion& motion) {
  check_settings(motion.settings);
  const auto& moves = motion.moves;
  if (moves.empty()) throw ExportError("motion: no moves");

  // Position in the fixed sequence [home], pre_grasp, approach*, grasp, carry*, release,
  // retreat+, [home]. Each kind's rank must not decrease, and the once-only kinds must not
  // repeat; the closing home ranks last.
  const bool homed = moves.front().kind == MoveKind::home;
  int counts[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int previous_rank = -1;
  // A robot on a rail has two homes at each end: home, then home beside the job (motion.hpp).
  auto rank = [&](std::size_t k, MoveKind kind) {
    switch (kind) {
      case MoveKind::home: return k == 0 || (previous_rank == 0 && k == 1) ? 0 : 7;
      case MoveKind::pre_grasp: return 1;
      case MoveKind::approach: return 2;
      case MoveKind::grasp: return 3;
      case MoveKind::carry: return 4;
      case MoveKind::release: return 5;
      case MoveKind::retreat: return 6;
    }
    return -1;
  };
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const Move& move = moves[k];
    const int r = rank(k, move.kind);
    if (r < 0) throw ExportError("motion: " + describe(k, move) + " has an unknown kind");
    if (k == 0 && move.kind != MoveKind::pre_grasp && move.kind != MoveKind::home)
      throw ExportError("motion: the first move must be the home or the pre_grasp, " + describe(k, move) +
                        " is not");
    if (r < previous_rank)
      throw ExportError("motion: " + describe(k, move) + " comes after a " +
                        std::string(to_string(moves[k - 1].kind)) +
                        " move; the order is home?, pre_grasp, approach*, grasp, carry*, release, "
                        "retreat+, home?");
    previous_rank = r;
    ++counts[r];
    const bool once = move.kind == MoveKind::pre_grasp || move.kind == MoveKind::grasp ||
                      move.kind == MoveKind::release;
    if ((once && counts[r] > 1) || (move.kind == MoveKind::home && counts[r] > 2))
      throw ExportError("motion: " + describe(k, move) + " is the " + (once ? "second" : "third") + " of its kind");

    const GripperAction expected = move.kind == MoveKind::grasp     ? GripperAction::close
                                   : move.kind == MoveKind::release ? GripperAction::open
                                                                    : GripperAction::none;
    if (move.gripper_after != expected)
      throw ExportError("motion: " + describe(k, move) +
                        " has the wrong gripper event (the gripper closes after the grasp and "
                        "opens after the release, nowhere else)");
    if (!finite(move.q))
      throw ExportError("motion: " + describe(k, move) + " has a non-finite joint value");
    if (!std::isfinite(move.time_from_start_s) || !std::isfinite(move.hold_s) || move.hold_s < 0.0)
      throw ExportError("motion: " + describe(k, move) + " has a non-finite time or hold");
    if ((expected != GripperAction::none) != (move.hold_s > 0.0))
      throw ExportError("motion: " + describe(k, move) +
                        (expected != GripperAction::none
                             ? " needs hold_s > 0 while the gripper acts"
                             : " holds although the gripper does not act"));
    if (k == 0 && move.time_from_start_s != 0.0)
      throw ExportError("motion: the first move's arrival must be at time 0");
    if (k > 0 && !(move.time_from_start_s > moves[k - 1].time_from_start_s + moves[k - 1].hold_s))
      throw ExportError("motion: " + describe(k, move) +
                        " does not arrive after the previous move's arrival and hold");
  }
  if (counts[1] != 1) throw ExportError("motion: there is no pre_grasp move");
  if (counts[3] != 1) throw ExportError("motion: there is no grasp move");
  if (counts[5] != 1) throw ExportError("motion: there is no release move");
  if (counts[6] < 1) throw ExportError("motion: there is no retreat move after the release");
  if (homed != (counts[7] >= 1) || counts[0] != counts[7])
    throw ExportError("motion: a job that starts at home ends there, and only then");
}

}  // namespace pipegrasp::exporter

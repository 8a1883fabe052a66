// The motion model and its time parametrisation.

#include "export/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace pipegrasp::exporter::test {
namespace {

using kinematics::Joints;

bool whole_ms(double t) { return std::abs(t * 1000.0 - std::round(t * 1000.0)) < 1e-9; }

TEST(ExportMotion, BuildsTheJobInOrder) {
  const auto& r = robot("abb_irb2400_10");
  const Motion m = known_motion(r);
  const std::vector<MoveKind> expected = {
      MoveKind::pre_grasp, MoveKind::approach, MoveKind::grasp,   MoveKind::carry,  MoveKind::carry,
      MoveKind::carry,     MoveKind::release,  MoveKind::retreat, MoveKind::retreat};
  ASSERT_EQ(m.moves.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(m.moves[k].kind, expected[k]) << k;
    const GripperAction action = k == 2   ? GripperAction::close
                                 : k == 6 ? GripperAction::open
                                          : GripperAction::none;
    EXPECT_EQ(m.moves[k].gripper_after, action) << k;
  }
  EXPECT_NO_THROW(check_motion(m));
}

TEST(ExportMotion, AHomedJobStartsAndEndsAtHome) {
  const auto& r = robot("ur10e");
  const Motion m = known_motion(r, {}, true);
  ASSERT_EQ(m.moves.size(), known_motion(r).moves.size() + 2);
  EXPECT_EQ(m.moves.front().kind, MoveKind::home);
  EXPECT_EQ(m.moves[1].kind, MoveKind::pre_grasp);
  EXPECT_EQ(m.moves.back().kind, MoveKind::home);
  EXPECT_EQ(m.moves.front().q, m.moves.back().q);
  EXPECT_EQ(m.moves.front().time_from_start_s, 0.0);
  EXPECT_GT(m.moves[1].time_from_start_s, 0.0);
}

TEST(ExportMotion, TimesStartAtZeroIncreaseAndHoldForTheGripper) {
  for (const char* name : {"abb_irb2400_10", "kuka_kr6_r700_sixx", "ur10e"}) {
    const auto& r = robot(name);
    const Motion m = known_motion(r);
    EXPECT_EQ(m.moves.front().time_from_start_s, 0.0);
    for (std::size_t k = 0; k < m.moves.size(); ++k) {
      const Move& move = m.moves[k];
      EXPECT_TRUE(whole_ms(move.time_from_start_s)) << name << " move " << k;
      EXPECT_DOUBLE_EQ(move.hold_s, move.gripper_after == GripperAction::none ? 0.0 : 0.5);
      if (k == 0) continue;
      const Move& previous = m.moves[k - 1];
      const double segment = move.time_from_start_s - previous.time_from_start_s - previous.hold_s;
      EXPECT_NEAR(segment, segment_duration_s(r, previous.q, move.q, m.settings), 1e-9);
      // Average joint speed over the segment stays within the fraction of every URDF limit.
      for (std::size_t i = 0; i < 6; ++i) {
        const double speed = std::abs(move.q[i] - previous.q[i]) / segment;
        EXPECT_LE(speed, m.settings.speed_fraction * r.joints()[i].limit.max_velocity + 1e-12)
            << name << " move " << k << " joint " << i;
      }
    }
    EXPECT_EQ(m.duration_s(), m.moves.back().time_from_start_s);
  }
}

TEST(ExportMotion, SegmentDurationFollowsTheTrapezoid) {
  const auto& r = robot("ur10e");  // joint 1: v_max = 2π/3 rad/s
  MotionSettings s;
  s.speed_fraction = 0.5;
  s.acceleration_time_s = 0.2;
  s.min_segment_s = 0.1;
  const Joints zero{};
  const double v = 0.5 * r.joints()[0].limit.max_velocity;
  const double a = v / 0.2;

  EXPECT_EQ(segment_duration_s(r, zero, zero, s), 0.1);  // the minimum

  Joints big = zero;
  big[0] = 2.0;  // reaches the cruise speed: |Δ| ≥ v²/a
  EXPECT_NEAR(segment_duration_s(r, zero, big, s), std::ceil((2.0 / v + v / a) * 1000.0) / 1000.0,
              1e-12);

  Joints small = zero;
  small[0] = 0.05;  // triangular profile
  const double triangular = 2.0 * std::sqrt(0.05 / a);
  EXPECT_NEAR(segment_duration_s(r, zero, small, s), std::ceil(triangular * 1000.0) / 1000.0,
              1e-12);

  // The slowest joint sets the duration, in both directions.
  Joints two = big;
  two[3] = -4.0;  // v_max = π rad/s
  const double v3 = 0.5 * r.joints()[3].limit.max_velocity;
  const double t3 = 4.0 / v3 + 0.2;
  EXPECT_NEAR(segment_duration_s(r, two, zero, s),
              std::ceil(std::max(t3, 2.0 / v + 0.2) * 1000.0) / 1000.0, 1e-12);
}

TEST(ExportMotion, RefusesBadSettingsAndPlans) {
  const auto& r = robot("ur10e");
  MotionPlan plan;
  plan.path = {r.zero_configuration(), Joints{0.1, 0, 0, 0, 0, 0}};
  plan.retreat = {Joints{0.2, 0, 0, 0, 0, 0}};
  EXPECT_NO_THROW(build_motion(r, plan));

  for (auto bad : {+[](MotionSettings& s) { s.speed_fraction = 0.0; },
                   +[](MotionSettings& s) { s.speed_fraction = 1.5; },
                   +[](MotionSettings& s) { s.acceleration_time_s = 0.0; },
                   +[](MotionSettings& s) { s.min_segment_s = -1.0; },
                   +[](MotionSettings& s) { s.gripper_dwell_s = 0.0; },
                   +[](MotionSettings& s) { s.carry_blend_m = NAN; }}) {
    MotionSettings s;
    bad(s);
    EXPECT_THROW(build_motion(r, plan, s), ExportError);
  }
  MotionPlan short_path = plan;
  short_path.path.pop_back();
  EXPECT_THROW(build_motion(r, short_path), ExportError);
  MotionPlan no_retreat = plan;
  no_retreat.retreat.clear();
  EXPECT_THROW(build_motion(r, no_retreat), ExportError);
  MotionPlan nan = plan;
  nan.path[1][2] = NAN;
  EXPECT_THROW(build_motion(r, nan), ExportError);
}

TEST(ExportMotion, CheckMotionNamesTheBrokenMove) {
  const auto& r = robot("kuka_kr6_r700_sixx");
  const Motion good = known_motion(r);
  auto message = [](const Motion& m) {
    try {
      check_motion(m);
    } catch (const ExportError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Motion m = good;
  m.moves.clear();
  EXPECT_EQ(message(m), "motion: no moves");

  m = good;
  m.moves.erase(m.moves.begin());
  EXPECT_NE(message(m).find("first move must be the home or the pre_grasp"), std::string::npos) << message(m);

  // A job that starts at home ends there, and home is only ever first or last.
  const Motion homed = known_motion(r, {}, true);
  EXPECT_EQ(message(homed), "no error");
  m = homed;
  m.moves.pop_back();
  EXPECT_EQ(message(m), "motion: a job that starts at home ends there, and only then");
  m = homed;
  m.moves.erase(m.moves.begin());
  assign_times(r, m);
  EXPECT_EQ(message(m), "motion: a job that starts at home ends there, and only then");
  m = homed;
  std::swap(m.moves[2], m.moves.back());  // home among the approach moves
  EXPECT_NE(message(m).find("comes after a home move"), std::string::npos) << message(m);

  m = good;
  std::swap(m.moves[3], m.moves[7]);  // a retreat among the carry moves
  EXPECT_NE(message(m).find("move 4 (carry) comes after a retreat"), std::string::npos)
      << message(m);

  m = good;
  m.moves[4].gripper_after = GripperAction::open;
  EXPECT_NE(message(m).find("move 4 (carry) has the wrong gripper event"), std::string::npos);

  m = good;
  m.moves[2].hold_s = 0.0;
  EXPECT_NE(message(m).find("move 2 (grasp) needs hold_s > 0"), std::string::npos);

  m = good;
  m.moves[5].time_from_start_s = m.moves[4].time_from_start_s;
  EXPECT_NE(message(m).find("move 5 (carry) does not arrive after"), std::string::npos);

  m = good;
  m.moves[6].q[0] = INFINITY;
  EXPECT_NE(message(m).find("move 6 (release) has a non-finite joint value"), std::string::npos);

  m = good;
  m.moves.pop_back();
  m.moves.pop_back();
  EXPECT_EQ(message(m), "motion: there is no retreat move after the release");

  m = good;
  m.moves.erase(m.moves.begin() + 2);  // no grasp
  EXPECT_NE(message(m), "no error");
}

}  // namespace
}  // namespace pipegrasp::exporter::test

// The closed forms on their own: round trips of the pure functions, including an OPW arm with a
// lateral offset b that no shipped robot has, and the eight branches of a generic pose.

#include "kinematics/analytic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/pose.hpp"
#include "test_support.hpp"

namespace pipegrasp::kinematics {
namespace {

// Round trip of random θ through forward and inverse; returns the smallest branch count seen.
void expect_round_trip(const AnalyticModel& m, int expected_branches, const char* what) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int with_all_branches = 0;
  for (int n = 0; n < 5000; ++n) {
    ArmJoints q;
    for (double& v : q) v = angle(rng);
    const Eigen::Isometry3d pose = analytic_forward(m, q);
    AnalyticSolutions sols;
    analytic_inverse(m, pose, sols);
    bool found = false;
    for (int s = 0; s < sols.count; ++s) {
      const ArmJoints& x = sols.q[static_cast<std::size_t>(s)];
      const Eigen::Isometry3d reached = analytic_forward(m, x);
      ASSERT_LE(test::position_error(reached, pose), 1e-9) << what;
      ASSERT_LE(test::rotation_error(reached, pose), 1e-9) << what;
      double d = 0;
      for (std::size_t i = 0; i < kArmJoints; ++i) d = std::max(d, std::fabs(wrap_to_pi(x[i] - q[i])));
      found = found || d < 1e-6;
    }
    EXPECT_TRUE(found) << what << " q = " << test::to_string(q);
    with_all_branches += sols.count == expected_branches;
  }
  EXPECT_GT(with_all_branches, 0) << what;
}

TEST(kinematics, OpwWithLateralOffsetRoundTrip) {
  OpwModel m;
  m.geometry = {0.15, -0.11, 0.07, 0.5, 0.6, 0.65, 0.1};
  m.sign = {1, -1, 1, -1, 1, 1};
  m.offset = {0.2, -kPi / 2, 0.0, 0.1, 0.0, -0.3};
  expect_round_trip(m, 8, "opw with b");
}

TEST(kinematics, UrClosedFormRoundTrip) {
  UrModel m;
  m.geometry = {0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655};
  expect_round_trip(m, 8, "ur10e");
}

TEST(kinematics, GenericPoseOfOpwRobotsHasEightBranches) {
  for (const char* name : {"abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx"}) {
    const Robot& r = test::shipped(name);
    const AnalyticModel& m = r.analytic_model();
    // A pose in the middle of the workspace, wrist centre near the base so that both shoulder
    // branches reach it, and the wrist well away from θ5 = 0.
    ArmJoints q{};
    const double theta[kArmJoints] = {0.3, -0.6, 1.8, 0.4, 0.8, -0.5};
    for (std::size_t i = 0; i < kArmJoints; ++i) {
      q[i] = (theta[i] + model_offsets(m)[i]) * model_signs(m)[i];
    }
    AnalyticSolutions sols;
    analytic_inverse(m, analytic_forward(m, q), sols);
    EXPECT_EQ(sols.count, 8) << name;
    for (int a = 0; a < sols.count; ++a) {
      for (int b = a + 1; b < sols.count; ++b) {
        double d = 0;
        for (std::size_t i = 0; i < kArmJoints; ++i) {
          d = std::max(d, std::fabs(wrap_to_pi(sols.q[static_cast<std::size_t>(a)][i] -
                                               sols.q[static_cast<std::size_t>(b)][i])));
        }
        EXPECT_GT(d, 1e-3) << name << ": branches " << a << " and " << b << " coincide";
      }
    }
  }
}

TEST(kinematics, WrapToPi) {
  EXPECT_DOUBLE_EQ(wrap_to_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_to_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_to_pi(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_to_pi(-7.0), -7.0 + 2 * kPi, 1e-12);
}

// lowest_turn_from's shortcuts within two turns of the bound give the division's result bit for
// bit; values drawn up to three turns either side, and next to each shortcut's edges.
TEST(kinematics, LowestTurnFromEqualsTheDivisionBitForBit) {
  const auto by_division = [](double q, double lower) { return q + kTwoPi * std::ceil((lower - q) / kTwoPi); };
  std::mt19937_64 rng(45);
  std::uniform_real_distribution<double> bound(-7.0, 7.0), offset(-3.0 * kTwoPi, 3.0 * kTwoPi);
  long checked = 0;
  for (int n = 0; n < 200000; ++n) {
    const double lower = bound(rng);
    double q = lower + offset(rng);
    if (n % 4 == 1) q = lower + kTwoPi * std::round(offset(rng) / kTwoPi) * (1.0 + 1e-12 * (n % 3 - 1));
    if (n % 4 == 2) q = std::nextafter(lower + kTwoPi * std::round(offset(rng) / kTwoPi), n % 8 < 4 ? -10.0 : 10.0);
    const double a = lowest_turn_from(q, lower), b = by_division(q, lower);
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "q " << q << " lower " << lower;
    ++checked;
  }
  EXPECT_EQ(checked, 200000);
}

// arc_tangent is std::atan2 to an ulp, over every quadrant and magnitudes from 1e-300 to 1e300,
// with its signed zeros; zeros, infinities and NaN exactly as std::atan2 (x = ±0 takes the
// complement of atan(x / y), y = ±0 the ratio).
TEST(kinematics, ArcTangentIsAtan2ToAnUlp) {
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-300.0, 300.0);
  for (int n = 0; n < 2000000; ++n) {
    double x = unit(rng), y = unit(rng);
    if (n % 4 == 1) {
      x *= std::pow(10.0, exponent(rng));
      y *= std::pow(10.0, exponent(rng));
    }
    if (n % 16 == 2) x = n % 32 == 2 ? -0.0 : 0.0;
    if (n % 16 == 3) y = n % 32 == 3 ? -0.0 : 0.0;
    const double got = arc_tangent(y, x), want = std::atan2(y, x);
    ASSERT_EQ(std::signbit(got), std::signbit(want)) << y << ", " << x;
    const double ulp = std::nextafter(std::fabs(want), 10.0) - std::fabs(want);
    ASSERT_LE(std::fabs(got - want), ulp) << y << ", " << x;
  }
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const double y : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
    for (const double x : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
      if (!(std::isinf(x) || std::isinf(y) || x == 0.0 || y == 0.0)) continue;
      const double got = arc_tangent(y, x), want = std::atan2(y, x);
      EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << y << ", " << x;
    }
  }
  EXPECT_TRUE(std::isnan(arc_tangent(nan, 1.0)));
  EXPECT_TRUE(std::isnan(arc_tangent(1.0, nan)));
}

TEST(kinematics, WrapToPiTakesTheLoopsStepsForAnyAngle) {
  const auto by_loops = [](double angle) {
    while (angle > kPi) angle -= kTwoPi;
    while (angle <= -kPi) angle += kTwoPi;
    return angle;
  };
  std::mt19937_64 rng(46);
  std::uniform_real_distribution<double> angle(-5.0 * kPi, 5.0 * kPi);
  for (int n = 0; n < 100000; ++n) {
    double a = angle(rng);
    if (n % 3 == 1) a = std::nextafter(kPi * std::round(a / kPi), n % 2 ? 10.0 : -10.0);
    if (n % 1000 == 2) a = n % 2000 == 2 ? -0.0 : 0.0;
    const double got = wrap_to_pi(a), want = by_loops(a);
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << a;
  }
}

}  // namespace
}  // namespace pipegrasp::kinematics

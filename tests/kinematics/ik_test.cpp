// All-solutions IK and the numeric single IK on the shipped robots.

#include "kinematics/ik.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "core/pose.hpp"
#include "test_support.hpp"

namespace pipegrasp::kinematics {
namespace {

using test::shipped;

constexpr double kTolerance = 1e-9;  // m and rad, for every solution

class IkTest : public ::testing::TestWithParam<std::string> {
 protected:
  const Robot& robot() const { return shipped(GetParam()); }

  // Every solution finite, within the limits and at the pose; returns the number of solutions.
  int expect_all_valid(const Eigen::Isometry3d& target, const std::string& what) {
    solve_ik(robot(), target, *solutions_);
    EXPECT_FALSE(solutions_->truncated) << what;
    for (int s = 0; s < solutions_->count; ++s) {
      const Joints& q = solutions_->q[static_cast<std::size_t>(s)];
      EXPECT_TRUE(test::all_finite(q)) << what;
      EXPECT_TRUE(robot().within_limits(q)) << what << " " << test::to_string(q);
      const Eigen::Isometry3d reached = robot().tcp_pose(q);
      EXPECT_LE(test::position_error(reached, target), kTolerance)
          << what << " " << test::to_string(q);
      EXPECT_LE(test::rotation_error(reached, target), kTolerance)
          << what << " " << test::to_string(q);
    }
    return solutions_->count;
  }

  // The configuration with θ_i = theta for joint i (model angle), others from q.
  Joints with_model_angle(Joints q, std::size_t i, double theta) const {
    const AnalyticModel& m = robot().analytic_model();
    q[i] = (theta + model_offsets(m)[i]) * model_signs(m)[i];
    return q;
  }

  std::unique_ptr<IkSolutions> solutions_ = std::make_unique<IkSolutions>();
};

TEST_P(IkTest, RoundTripOverTenThousandConfigurations) {
  const Robot& r = robot();
  std::mt19937_64 rng(20240301);
  int missing = 0, invalid = 0;
  double worst_position = 0.0, worst_rotation = 0.0;
  long total = 0;
  for (int n = 0; n < 10000; ++n) {
    const Joints q = test::random_joints(r, rng);
    const Eigen::Isometry3d target = r.tcp_pose(q);
    solve_ik(r, target, *solutions_);
    ASSERT_FALSE(solutions_->truncated);
    total += solutions_->count;
    bool found = false;
    for (int s = 0; s < solutions_->count; ++s) {
      const Joints& x = solutions_->q[static_cast<std::size_t>(s)];
      const Eigen::Isometry3d reached = r.tcp_pose(x);
      const double dp = test::position_error(reached, target);
      const double dr = test::rotation_error(reached, target);
      worst_position = std::max(worst_position, dp);
      worst_rotation = std::max(worst_rotation, dr);
      if (!(dp <= kTolerance && dr <= kTolerance && r.within_limits(x) && test::all_finite(x))) {
        if (invalid++ == 0)
          ADD_FAILURE() << "invalid solution " << test::to_string(x)
                        << " for q = " << test::to_string(q);
      }
      double distance = 0.0;
      for (std::size_t i = 0; i < kArmJoints; ++i) distance = std::max(distance, std::fabs(x[i] - q[i]));
      found = found || distance < 1e-6;
    }
    if (!found && missing++ == 0)
      ADD_FAILURE() << "q = " << test::to_string(q) << " is not among the " << solutions_->count
                    << " solutions";
  }
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(invalid, 0);
  RecordProperty("mean_solutions", std::to_string(static_cast<double>(total) / 10000.0));
  std::cout << GetParam() << ": mean " << static_cast<double>(total) / 10000.0
            << " solutions per pose, worst error " << worst_position << " m, " << worst_rotation
            << " rad\n";
}

TEST_P(IkTest, VariantsOfWideJointsAreAllReturned) {
  // A joint whose range exceeds 2π must appear at every value within its range that gives the
  // same pose (the Descartes #193 regression).
  const Robot& r = robot();
  std::mt19937_64 rng(21);
  for (std::size_t j = 0; j < kArmJoints; ++j) {
    const JointLimit& lim = r.joints()[j].limit;
    if (lim.upper - lim.lower <= 2 * kPi) continue;
    Joints q = test::random_joints(r, rng);
    q[j] = lim.lower + 0.1;  // q[j] + 2π is then inside the range as well
    Joints shifted = q;
    shifted[j] += 2 * kPi;
    ASSERT_TRUE(r.within_limits(shifted));
    solve_ik(r, r.tcp_pose(q), *solutions_);
    int hits = 0;
    for (int s = 0; s < solutions_->count; ++s) {
      double d0 = 0, d1 = 0;
      for (std::size_t i = 0; i < kArmJoints; ++i) {
        d0 = std::max(d0, std::fabs(solutions_->q[static_cast<std::size_t>(s)][i] - q[i]));
        d1 = std::max(d1, std::fabs(solutions_->q[static_cast<std::size_t>(s)][i] - shifted[i]));
      }
      hits += (d0 < 1e-6) + (d1 < 1e-6);
    }
    EXPECT_EQ(hits, 2) << r.joints()[j].name;
  }
}

TEST_P(IkTest, WristSingularity) {
  const Robot& r = robot();
  std::mt19937_64 rng(22);
  for (const double theta5 : {0.0, 1e-7, -1e-7, 1e-8, -1e-9, 1e-12, 5e-8}) {
    for (int n = 0; n < 200; ++n) {
      const Joints q = with_model_angle(test::random_joints(r, rng), 4, theta5);
      if (!r.within_limits(q)) continue;
      EXPECT_GE(expect_all_valid(r.tcp_pose(q), "θ5 = " + std::to_string(theta5)), 1);
    }
  }
}

// The elbow angle at which the arm is stretched: θ3 + ψ3 = 0 (OPW) or θ3 = 0 (UR).
double stretched_elbow(const AnalyticModel& m) {
  const OpwModel* opw = std::get_if<OpwModel>(&m);
  return opw ? -std::atan2(opw->geometry.a2, opw->geometry.c3) : 0.0;
}

TEST_P(IkTest, ElbowSingularityAndReachBoundary) {
  const Robot& r = robot();
  const AnalyticModel& m = r.analytic_model();
  // Stretched arm: θ3 + ψ3 = 0 (OPW) or θ3 = 0 (UR). Checked before joint limits, on the
  // analytic model itself, because the shipped limits exclude the stretched arm for some robots.
  const OpwModel* opw = std::get_if<OpwModel>(&m);
  const double stretched = stretched_elbow(m);
  std::mt19937_64 rng(23);
  for (const double delta : {0.0, 1e-9, -1e-9, 1e-7}) {
    for (int n = 0; n < 200; ++n) {
      const Joints q = with_model_angle(test::random_joints(r, rng), 2, stretched + delta);
      const Eigen::Isometry3d flange = analytic_forward(m, q.arm());
      AnalyticSolutions raw;
      analytic_inverse(m, flange, raw);
      EXPECT_GE(raw.count, 1);
      for (int s = 0; s < raw.count; ++s) {
        const Eigen::Isometry3d reached = analytic_forward(m, raw.q[static_cast<std::size_t>(s)]);
        EXPECT_TRUE(test::all_finite(raw.q[static_cast<std::size_t>(s)]));
        EXPECT_LE(test::position_error(reached, flange), kTolerance);
        EXPECT_LE(test::rotation_error(reached, flange), kTolerance);
      }
      // Pushed beyond the reach boundary, away from the base: out of reach, no solutions.
      if (delta == 0.0 && opw) {
        const OpwParameters& p = opw->geometry;
        const Eigen::Vector3d wrist = flange.translation() - p.c4 * flange.linear().col(2);
        const double t1 = opw->sign[0] * q[0] - opw->offset[0];
        const Eigen::Vector3d shoulder = Eigen::AngleAxisd(t1, Eigen::Vector3d::UnitZ()) *
                                         Eigen::Vector3d(p.a1, p.b, p.c1);
        const Eigen::Vector3d out = (wrist - shoulder).normalized();
        for (const double push : {1e-6, 1e-3, 0.1}) {
          Eigen::Isometry3d beyond = flange;
          beyond.translation() += push * out;
          analytic_inverse(m, beyond, raw);
          for (int s = 0; s < raw.count; ++s) {  // only the other shoulder branch may remain
            const Eigen::Isometry3d reached =
                analytic_forward(m, raw.q[static_cast<std::size_t>(s)]);
            EXPECT_LE(test::position_error(reached, beyond), kTolerance);
          }
        }
      }
      expect_all_valid(r.tcp_pose(q), "elbow");
    }
  }
}

TEST_P(IkTest, ShoulderSingularity) {
  // OPW: the wrist centre on axis 1. UR: the wrist point at distance d4 from axis 1, where the
  // two shoulder branches meet.
  const Robot& r = robot();
  const AnalyticModel& m = r.analytic_model();
  std::mt19937_64 rng(24);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Matrix3d rot = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    (void)rng;
    Eigen::Vector3d wrist;
    double tip_offset;
    if (const OpwModel* opw = std::get_if<OpwModel>(&m)) {
      const OpwParameters& p = opw->geometry;
      const double height = p.c1 + std::uniform_real_distribution<double>(-0.3, 0.6)(rng) * p.c2;
      wrist << 0.0, 0.0, height;
      tip_offset = p.c4;
    } else {
      const UrParameters& p = std::get<UrModel>(m).geometry;
      const double phi = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
      wrist << p.d4 * std::cos(phi), p.d4 * std::sin(phi),
          std::uniform_real_distribution<double>(-0.5, 0.8)(rng);
      tip_offset = p.d6;
    }
    Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
    flange.linear() = rot;
    flange.translation() = wrist + tip_offset * rot.col(2);
    AnalyticSolutions raw;
    analytic_inverse(m, flange, raw);
    for (int s = 0; s < raw.count; ++s) {
      const Eigen::Isometry3d reached = analytic_forward(m, raw.q[static_cast<std::size_t>(s)]);
      EXPECT_TRUE(test::all_finite(raw.q[static_cast<std::size_t>(s)]));
      EXPECT_LE(test::position_error(reached, flange), kTolerance);
      EXPECT_LE(test::rotation_error(reached, flange), kTolerance);
    }
    expect_all_valid(r.world_T_base() * flange * r.flange_T_tcp(), "shoulder");
  }
}

TEST_P(IkTest, UnreachablePoseHasNoSolutions) {
  const Robot& r = robot();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 10.0, 0.0, 0.0;
  solve_ik(r, far, *solutions_);
  EXPECT_EQ(solutions_->count, 0);
  EXPECT_FALSE(solutions_->truncated);
  EXPECT_FALSE(numeric_ik(r, far, r.zero_configuration()).has_value());
}

TEST_P(IkTest, NumericIkReachesPoseFromNearbySeed) {
  const Robot& r = robot();
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  int failures = 0;
  for (int n = 0; n < 300; ++n) {
    const Joints q = test::random_joints(r, rng, 0.1);
    Joints seed = q;
    for (double& v : seed) v += noise(rng);
    const Eigen::Isometry3d target = r.tcp_pose(q);
    const auto solution = numeric_ik(r, target, seed);
    if (!solution) {
      if (failures++ == 0) ADD_FAILURE() << "no solution from seed " << test::to_string(seed);
      continue;
    }
    EXPECT_TRUE(r.within_limits(*solution));
    EXPECT_LE(test::position_error(r.tcp_pose(*solution), target), kTolerance);
    EXPECT_LE(test::rotation_error(r.tcp_pose(*solution), target), kTolerance);
  }
  EXPECT_EQ(failures, 0);
}

TEST_P(IkTest, NumericIkFailsWhenOnlyOutsideTheLimits) {
  // A pose whose every IK solution violates a joint limit: numeric IK must not report one.
  const Robot& r = robot();
  std::mt19937_64 rng(26);
  int tested = 0;
  for (int n = 0; n < 2000 && tested < 20; ++n) {
    Joints q = test::random_joints(r, rng);
    q[1] = r.joints()[1].limit.upper + 0.3;
    const Eigen::Isometry3d target = r.tcp_pose(q);
    solve_ik(r, target, *solutions_);
    if (solutions_->count != 0) continue;
    ++tested;
    Joints seed = q;
    seed[1] = r.joints()[1].limit.upper;
    EXPECT_FALSE(numeric_ik(r, target, seed).has_value()) << test::to_string(q);
  }
  if (r.joints()[1].limit.upper - r.joints()[1].limit.lower < 2 * kPi) {
    EXPECT_GT(tested, 0);
  }
}

TEST_P(IkTest, ReachShortfallIsHowFarTheArmFallsShort) {
  const Robot& r = robot();
  const AnalyticModel& m = r.analytic_model();
  const OpwModel* opw = std::get_if<OpwModel>(&m);
  const double stretched = stretched_elbow(m);
  std::mt19937_64 rng(27);
  int pushed = 0;
  for (int n = 0; n < 100; ++n) {
    const Joints q = with_model_angle(test::random_joints(r, rng), 2, stretched);
    const Eigen::Isometry3d flange = analytic_forward(m, q.arm());
    EXPECT_EQ(analytic_reach_excess(m, flange), 0.0);
    if (!opw) continue;
    // The stretched arm facing its wrist centre pushed straight out along shoulder → wrist
    // centre, orientation kept: the wrist centre lies exactly `push` beyond c2 + k, and the
    // shoulder on the far side of axis 1 is farther still.
    const OpwParameters& p = opw->geometry;
    const Eigen::Vector3d wrist = flange.translation() - p.c4 * flange.linear().col(2);
    const double t1 = opw->sign[0] * q[0] - opw->offset[0];
    const Eigen::Vector3d radial(std::cos(t1), std::sin(t1), 0.0);
    const Eigen::Vector3d shoulder = Eigen::AngleAxisd(t1, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(p.a1, p.b, p.c1);
    for (const double push : {1e-3, 0.1, 2.0}) {
      Eigen::Isometry3d beyond = flange;
      beyond.translation() += push * (wrist - shoulder).normalized();
      if (radial.dot(beyond.translation() - p.c4 * beyond.linear().col(2)) <= 0) continue;  // reaching over
      AnalyticSolutions raw;
      analytic_inverse(m, beyond, raw);
      if (raw.count > 0) continue;  // the other shoulder branch still reaches it
      ++pushed;
      EXPECT_NEAR(analytic_reach_excess(m, beyond), push, 1e-9) << test::to_string(q);
      const Eigen::Isometry3d tcp = r.world_T_base() * beyond * r.flange_T_tcp();
      const ReachShortfall shortfall = reach_shortfall(r, tcp);
      EXPECT_NEAR(shortfall.beyond_reach_m, push, 1e-9);
      EXPECT_EQ(shortfall.joint, -1);
    }
  }
  if (opw) {
    EXPECT_GT(pushed, 30);
  }
  // Far away from the base in any direction: at least as far beyond as the distance tells.
  Eigen::Isometry3d far = r.tcp_pose(r.zero_configuration());
  far.translation() += Eigen::Vector3d(10, 0, 0);
  EXPECT_GT(reach_shortfall(r, far).beyond_reach_m, 5.0);
}

TEST_P(IkTest, ReachShortfallNamesTheJointBeyondItsLimit) {
  const Robot& r = robot();
  std::mt19937_64 rng(28);
  int tested = 0;
  for (int n = 0; n < 2000 && tested < 20; ++n) {
    Joints q = test::random_joints(r, rng, 0.01);
    const Eigen::Isometry3d reachable = r.tcp_pose(q);
    const ReachShortfall none = reach_shortfall(r, reachable);
    EXPECT_EQ(none.beyond_reach_m, 0.0);
    EXPECT_EQ(none.joint, -1);
    EXPECT_EQ(none.beyond_limit_rad, 0.0);
    q[1] = r.joints()[1].limit.upper + 0.3;
    const Eigen::Isometry3d target = r.tcp_pose(q);
    solve_ik(r, target, *solutions_);
    if (solutions_->count != 0) continue;
    ++tested;
    // q itself misses by 0.3 rad at joint 1; the nearest branch by no more.
    const ReachShortfall shortfall = reach_shortfall(r, target);
    EXPECT_EQ(shortfall.beyond_reach_m, 0.0);
    EXPECT_GE(shortfall.joint, 0);
    EXPECT_GT(shortfall.beyond_limit_rad, 0.0);
    EXPECT_LE(shortfall.beyond_limit_rad, 0.3 + 1e-9) << test::to_string(q);
  }
  if (r.joints()[1].limit.upper - r.joints()[1].limit.lower < 2 * kPi) {
    EXPECT_GT(tested, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(kinematics, IkTest,
                         ::testing::Values("abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx", "ur10e"));

}  // namespace
}  // namespace pipegrasp::kinematics

// The closed form takes its sines and cosines from the vectors it solves with rather than from
// the angles (stages/kinematics/analytic.cpp), shares what branches have in common and leaves
// unusable branches unfinished; every solution must still be the one the former, angle-by-angle
// evaluation gave, to 1e-12 rad, in the same order and with the same turn variants. The former
// implementation is kept in bench/reference/ for the kinematics benchmark's side-by-side.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "core/pose.hpp"
#include "reference/ik_before.hpp"
#include "support/three_turn_ur10e.hpp"
#include "test_support.hpp"

namespace pipegrasp::kinematics {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// How far apart the former closed form's solutions may lie (rad): rounding, the solutions'
// own accuracy being about 1e-12.
constexpr double kAgreement = 1e-12;

// Below this |sin θ5| the wrist is near its singularity: an error ε in the rotation moves θ4 and
// θ6 by about ε / |sin θ5| in opposite directions, so only their sum or difference is
// determined to kAgreement, and two solutions are compared by the flange pose they reach.
constexpr double kRegularWrist = 1e-3;

double angular_distance(double a, double b) { return std::fabs(std::remainder(a - b, kTwoPi)); }

// Whether two solutions of one pose agree (joint values compared modulo 2π when `modulo_turns`):
// every joint to kAgreement where the wrist is regular; near its singularity joints 0, 1, 2
// and 4 to kAgreement, and both reach the same flange pose to kAgreement.
::testing::AssertionResult same_solution(const AnalyticModel& model, const ArmJoints& a, const ArmJoints& b,
                                         bool modulo_turns) {
  const auto distance = [&](std::size_t j) { return modulo_turns ? angular_distance(a[j], b[j]) : std::fabs(a[j] - b[j]); };
  const double theta5 = model_signs(model)[4] * a[4] - model_offsets(model)[4];
  const bool regular = std::fabs(std::sin(theta5)) >= kRegularWrist;
  for (std::size_t j = 0; j < kArmJoints; ++j) {
    if (!regular && (j == 3 || j == 5)) continue;
    if (!(distance(j) <= kAgreement))
      return ::testing::AssertionFailure() << "joint " << j << ": " << a[j] << " against " << b[j];
  }
  if (!regular) {
    const Eigen::Isometry3d pa = analytic_forward(model, a), pb = analytic_forward(model, b);
    const double position = (pa.translation() - pb.translation()).norm();
    const double rotation = (pa.linear().transpose() * pb.linear() - Eigen::Matrix3d::Identity()).norm();
    if (!(position <= kAgreement && rotation <= kAgreement))
      return ::testing::AssertionFailure() << "near the wrist singularity the poses differ by " << position
                                           << " m and " << rotation;
  }
  return ::testing::AssertionSuccess();
}

// Compares both closed forms on `pose`; returns the number of branches.
int expect_same_branches(const OpwModel& m, const Eigen::Isometry3d& pose, const char* what) {
  AnalyticSolutions now, before;
  analytic_inverse(AnalyticModel(m), pose, now);
  reference::opw_inverse_before(m, pose, before);
  EXPECT_EQ(now.count, before.count) << what;
  for (int s = 0; s < std::min(now.count, before.count); ++s) {
    const auto same = same_solution(AnalyticModel(m), now.q[static_cast<std::size_t>(s)],
                                    before.q[static_cast<std::size_t>(s)], true);
    if (!same) {
      ADD_FAILURE() << what << ": branch " << s << ": " << same.message();
      return now.count;
    }
  }
  return now.count;
}

// Random configurations over the whole circle (not only within the limits) and the
// singular families: wrist (θ5 = 0), stretched elbow, wrist centre on axis 1.
void compare_on(const OpwModel& m, std::uint64_t seed, int samples, const char* what) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  long branches = 0;
  for (int n = 0; n < samples; ++n) {
    ArmJoints theta;
    for (double& v : theta) v = angle(rng);
    switch (n % 8) {
      case 1: theta[4] = 0.0; break;
      case 2: theta[4] = 1e-13; break;
      case 3: theta[2] = -std::atan2(m.geometry.a2, m.geometry.c3); break;
      default: break;
    }
    ArmJoints q;
    for (std::size_t i = 0; i < kArmJoints; ++i) q[i] = (theta[i] + m.offset[i]) * m.sign[i];
    Eigen::Isometry3d pose = analytic_forward(AnalyticModel(m), q);
    if (n % 8 == 4) {  // the wrist centre onto axis 1
      const Eigen::Vector3d centre = pose.translation() - m.geometry.c4 * pose.linear().col(2);
      pose.translation() -= Eigen::Vector3d(centre.x(), centre.y(), 0.0);
    }
    branches += expect_same_branches(m, pose, what);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(branches, 4L * samples) << what;  // most poses have several branches
}

TEST(kinematics, ClosedFormGivesTheFormerBranches) {
  for (const char* name : {"abb_irb2400_10", "kuka_kr6_r700_sixx"}) {
    compare_on(std::get<OpwModel>(test::shipped(name).analytic_model()), 41, 100000, name);
  }
  OpwModel lateral;  // b ≠ 0: the shoulder offsets are computed, not taken as 0 and π
  lateral.geometry = {0.15, -0.11, 0.07, 0.5, 0.6, 0.65, 0.1};
  lateral.sign = {1, -1, 1, -1, 1, 1};
  lateral.offset = {0.2, -kPi / 2, 0.0, 0.1, 0.0, -0.3};
  compare_on(lateral, 42, 100000, "opw with b");
}

TEST(kinematics, AllSolutionsIkGivesTheFormerSolutions) {
  auto now = std::make_unique<IkSolutions>(), before = std::make_unique<IkSolutions>();
  const Robot wide = pipegrasp::test::ur10e_with_three_turns();  // lists truncated
  int truncated = 0;
  for (const char* name : {"abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx", "ur10e", "wide"}) {
    const bool turns_often = name[0] == 'u' || name[0] == 'w';
    const Robot& r = name[0] == 'w' ? wide : test::shipped(name);
    std::mt19937_64 rng(43);
    for (int n = 0; n < (turns_often ? 2000 : 50000); ++n) {
      Joints q = test::random_joints(r, rng);
      // Every other pose with joint 0, 1 or 2 at a limit, where solve_ik decides within
      // rounding whether a branch fits, before its wrist is computed.
      if (n % 2 == 1) {
        const JointLimit& lim = r.joints()[static_cast<std::size_t>(n / 2 % 3)].limit;
        q[static_cast<std::size_t>(n / 2 % 3)] = n / 6 % 2 ? lim.upper : lim.lower;
      }
      const Eigen::Isometry3d target = r.tcp_pose(q);
      solve_ik(r, target, *now);
      reference::solve_ik_before(r, target, *before);
      ASSERT_EQ(now->count, before->count) << name;
      ASSERT_EQ(now->truncated, before->truncated) << name;
      truncated += now->truncated ? 1 : 0;
      for (int s = 0; s < now->count; ++s) {
        const Joints& a = now->q[static_cast<std::size_t>(s)];
        const Joints& b = before->q[static_cast<std::size_t>(s)];
        ASSERT_EQ(a.size(), b.size()) << name;
        ASSERT_TRUE(same_solution(r.analytic_model(), a.arm(), b.arm(), false)) << name << " solution " << s;
        for (std::size_t j = kArmJoints; j < a.size(); ++j) ASSERT_TRUE(same_bits(a[j], b[j])) << name;
      }
    }
  }
  EXPECT_GT(truncated, 1000);  // the wide UR10e's every pose
}

// Solving within ranges of joints 0–2 and 4 gives the full solve's branches whose joints 0–2 fit
// the ranges and whose joint 4 does in one of the two wrist branches of their arm configuration
// (those alike on joints 0–2), in order and bit for bit, and accounts for each other branch by a
// skipped entry that agrees with it on the joints it has. Ranges drawn at random, half of them
// with a bound on a value some branch takes, so that rounding decides; joint 4 unbounded in a
// quarter of the solves.
TEST(kinematics, SolvingWithinRangesLeavesOutOnlyTheBranchesItReports) {
  OpwModel lateral;
  lateral.geometry = {0.15, -0.11, 0.07, 0.5, 0.6, 0.65, 0.1};
  lateral.sign = {1, -1, 1, -1, 1, 1};
  lateral.offset = {0.2, -kPi / 2, 0.0, 0.1, 0.0, -0.3};
  std::vector<OpwModel> models = {lateral};
  for (const char* name : {"abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx"})
    models.push_back(std::get<OpwModel>(test::shipped(name).analytic_model()));
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> angle(-kPi, kPi), width(0.0, kTwoPi);
  long kept = 0, skipped = 0, bent_outside = 0;
  for (const OpwModel& m : models) {
    const AnalyticModel model(m);
    for (int n = 0; n < 20000; ++n) {
      ArmJoints q;
      for (double& v : q) v = angle(rng);
      const Eigen::Isometry3d pose = analytic_forward(model, q);
      AnalyticSolutions full, within;
      analytic_inverse(model, pose, full);
      LeadingJointRanges ranges;
      for (std::size_t j = 0; j < LeadingJointRanges::kJoints; ++j) {
        ranges.lower[j] = angle(rng);
        if (n % 2 == 1 && full.count > 0)
          ranges.lower[j] = full.q[static_cast<std::size_t>(n / 2 % full.count)][j];
        ranges.upper[j] = ranges.lower[j] + width(rng);
      }
      if (n % 4 != 0) {
        ranges.bend_lower = n % 2 == 1 && full.count > 0 ? full.q[static_cast<std::size_t>(n / 2 % full.count)][4] : angle(rng);
        ranges.bend_upper = ranges.bend_lower + width(rng);
      }
      const auto bend_fits = [&](const ArmJoints& branch) {
        return lowest_turn_from(branch[4], ranges.bend_lower) <= ranges.bend_upper;
      };
      // Whether some branch of the same arm configuration (alike on joints 0–2) fits on joint 4.
      const auto arm_bends_within = [&](const double* arm) {
        for (int t = 0; t < full.count; ++t) {
          const ArmJoints& other = full.q[static_cast<std::size_t>(t)];
          if (same_bits(other[0], arm[0]) && same_bits(other[1], arm[1]) && same_bits(other[2], arm[2]) && bend_fits(other))
            return true;
        }
        return false;
      };
      analytic_inverse(model, pose, ranges, within);
      int next = 0;  // the next of within's branches to be matched
      for (int s = 0; s < full.count; ++s) {
        const ArmJoints& branch = full.q[static_cast<std::size_t>(s)];
        bool fits = true;
        for (std::size_t j = 0; j < LeadingJointRanges::kJoints; ++j)
          fits = fits && lowest_turn_from(branch[j], ranges.lower[j]) <= ranges.upper[j];
        fits = fits && arm_bends_within(branch.data());
        if (fits) {
          ASSERT_LT(next, within.count);
          const ArmJoints& got = within.q[static_cast<std::size_t>(next++)];
          for (std::size_t j = 0; j < kArmJoints; ++j) ASSERT_TRUE(same_bits(got[j], branch[j]));
          continue;
        }
        bool accounted = false;
        for (int u = 0; u < within.skipped_count && !accounted; ++u) {
          const ArmJoints& entry = within.skipped[static_cast<std::size_t>(u)];
          accounted = true;
          for (std::size_t j = 0; j < kArmJoints; ++j)
            accounted = accounted && (std::isnan(entry[j]) || same_bits(entry[j], branch[j]));
        }
        ASSERT_TRUE(accounted) << "branch " << s;
      }
      ASSERT_EQ(next, within.count);
      for (int u = 0; u < within.skipped_count; ++u) {
        const ArmJoints& entry = within.skipped[static_cast<std::size_t>(u)];
        bool outside = false;
        bool arm_known = true;
        for (std::size_t j = 0; j < LeadingJointRanges::kJoints; ++j) {
          arm_known = arm_known && !std::isnan(entry[j]);
          outside = outside || (!std::isnan(entry[j]) && !(lowest_turn_from(entry[j], ranges.lower[j]) <= ranges.upper[j]));
        }
        // An entry with joints 0–2 within their ranges stands for two wrist branches bent outside.
        const bool bent = !outside && arm_known && !arm_bends_within(entry.data());
        bent_outside += bent ? 1 : 0;
        outside = outside || bent;
        ASSERT_TRUE(outside) << "skipped entry " << u;
        for (std::size_t j = LeadingJointRanges::kJoints; j < kArmJoints; ++j) ASSERT_TRUE(std::isnan(entry[j]));
      }
      kept += within.count;
      skipped += within.skipped_count;
    }
  }
  EXPECT_GT(kept, 10000L);
  EXPECT_GT(skipped, 10000L);
  EXPECT_GT(bent_outside, 1000L);
}

}  // namespace
}  // namespace pipegrasp::kinematics

// The robot model: the shipped robot files load, FK, link poses and the Jacobian are consistent.

#include "kinematics/robot.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "core/pose.hpp"
#include "kinematics/ik.hpp"
#include "test_support.hpp"

namespace pipegrasp::kinematics {
namespace {

using test::shipped;

TEST(kinematics, ShippedRobotsLoad) {
  const Robot& abb = shipped("abb_irb2400_10");
  EXPECT_EQ(abb.name(), "abb_irb2400_10");
  EXPECT_TRUE(std::holds_alternative<OpwModel>(abb.analytic_model()));
  EXPECT_STREQ(family_name(abb.analytic_model()), "opw");
  EXPECT_EQ(abb.joint_count(), 6u);
  EXPECT_EQ(abb.joints()[0].name, "joint_1");
  EXPECT_EQ(abb.joints()[5].name, "joint_6");
  EXPECT_NEAR(abb.joints()[5].limit.upper, 400.0 * kPi / 180.0, 1e-12);
  ASSERT_EQ(abb.links().size(), 8u);  // base_link, link_1..link_6, tool0
  EXPECT_EQ(abb.links().front().name, "base_link");
  EXPECT_EQ(abb.links().back().name, "tool0");
  EXPECT_EQ(abb.links()[1].collision.size(), 2u);
  EXPECT_EQ(abb.links()[1].collision[0].name, "link_1/turret");
  EXPECT_EQ(abb.links()[0].joint, -1);
  EXPECT_EQ(abb.links()[7].joint, 5);
  ASSERT_EQ(abb.gripper_collision().size(), 3u);
  EXPECT_EQ(abb.gripper_collision()[0].name, "gripper_body");
  EXPECT_EQ(abb.gripper_collision()[1].name, "finger_left");
  EXPECT_NEAR(abb.gripper_collision()[1].pose.translation().y(), 0.0175, 1e-15);
  EXPECT_EQ(abb.controller().vendor, ControllerConvention::Vendor::abb);
  EXPECT_EQ(abb.controller().gripper_output, 1);
  EXPECT_EQ(abb.controller().gripper_signal, "doGripper1");
  EXPECT_EQ(abb.gripper_load().mass_kg, 1.5);
  EXPECT_NEAR(abb.gripper_load().cog_flange_m.z(), 0.055, 1e-15);
  ASSERT_TRUE(abb.home().has_value());
  EXPECT_NEAR((*abb.home())[1], -80 * kPi / 180, 1e-15);
  EXPECT_TRUE(abb.within_limits(*abb.home()));
  // Hanging from the rail: the base z axis points down in the world.
  EXPECT_NEAR(abb.world_T_base().linear()(2, 2), -1.0, 1e-15);
  EXPECT_NEAR(abb.flange_T_tcp().translation().z(), 0.165, 1e-15);

  const Robot& kuka = shipped("kuka_kr6_r700_sixx");
  EXPECT_EQ(model_signs(kuka.analytic_model())[0], -1.0);
  EXPECT_NEAR(model_offsets(kuka.analytic_model())[1], -kPi / 2, 1e-15);
  EXPECT_EQ(kuka.controller().vendor, ControllerConvention::Vendor::kuka);
  EXPECT_EQ(kuka.controller().gripper_signal, "doGripper1");  // the default: doGripper<gripper_output>

  const Robot& ur = shipped("ur10e");
  EXPECT_TRUE(std::holds_alternative<UrModel>(ur.analytic_model()));
  EXPECT_STREQ(family_name(ur.analytic_model()), "ur");
  EXPECT_EQ(ur.joints()[2].name, "elbow_joint");
  EXPECT_EQ(ur.controller().vendor, ControllerConvention::Vendor::ur);
}

TEST(kinematics, ZeroConfigurationOfTheAbbIsTheDataSheetPose) {
  // Flange at x = a1 + c3 + c4 = 0.94 m, z = c1 + c2 − a2 = 1.455 m above the base, pointing
  // forward; the robot hangs upside down, so in the world it is 1.455 m below the mount.
  const Robot& abb = shipped("abb_irb2400_10");
  const Eigen::Isometry3d flange = abb.flange_pose(abb.zero_configuration());
  EXPECT_NEAR(flange.translation().x(), 0.94, 1e-12);
  EXPECT_NEAR(flange.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(flange.translation().z(), -1.455, 1e-12);
  EXPECT_NEAR(flange.linear().col(2).x(), 1.0, 1e-12);
}

TEST(kinematics, PlacedAtMovesEverythingWithTheMount) {
  const Robot& abb = shipped("abb_irb2400_10");
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() << 2.0, 0.0, 2.25;
  mount.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).matrix();
  const Robot placed = abb.placed_at(mount);
  const Joints q{0.1, 0.2, -0.3, 0.4, 0.5, 0.6};
  EXPECT_LT(test::position_error(placed.tcp_pose(q), mount * abb.tcp_pose(q)), 1e-12);
  EXPECT_LT(test::rotation_error(placed.tcp_pose(q), mount * abb.tcp_pose(q)), 1e-12);
}

class RobotTest : public ::testing::TestWithParam<std::string> {
 protected:
  const Robot& robot() const { return shipped(GetParam()); }
};

TEST_P(RobotTest, LinkPosesAgreeWithFk) {
  const Robot& r = robot();
  std::mt19937_64 rng(11);
  std::vector<Eigen::Isometry3d> poses(r.links().size());
  for (int n = 0; n < 100; ++n) {
    const Joints q = test::random_joints(r, rng);
    r.link_poses(q, poses);
    EXPECT_LT(test::position_error(poses.front(), r.world_T_base()), 1e-15);
    EXPECT_LT(test::position_error(poses.back(), r.flange_pose(q)), 1e-12);
    EXPECT_LT(test::rotation_error(poses.back(), r.flange_pose(q)), 1e-12);
    EXPECT_LT(test::position_error(poses.back() * r.flange_T_tcp(), r.tcp_pose(q)), 1e-12);
  }
}

TEST_P(RobotTest, ChainAgreesWithAnalyticModel) {
  const Robot& r = robot();
  std::mt19937_64 rng(12);
  for (int n = 0; n < 1000; ++n) {
    const Joints q = test::random_joints(r, rng);
    const Eigen::Isometry3d a = analytic_forward(r.analytic_model(), q.arm()), c = r.chain_pose(q);
    ASSERT_LT(test::position_error(a, c), 1e-12) << test::to_string(q);
    ASSERT_LT(test::rotation_error(a, c), 1e-12) << test::to_string(q);
  }
}

TEST_P(RobotTest, JacobianMatchesCentralDifferences) {
  const Robot& r = robot();
  std::mt19937_64 rng(13);
  constexpr double h = 1e-6;
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Joints q = test::random_joints(r, rng);
    Jacobian jac;
    r.jacobian(q, jac);
    Jacobian both;
    const Eigen::Isometry3d pose = r.tcp_pose_and_jacobian(q, both);
    EXPECT_EQ(jac, both);
    EXPECT_LT(test::position_error(pose, r.tcp_pose(q)), 1e-15);
    for (std::size_t i = 0; i < kArmJoints; ++i) {
      Joints plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Isometry3d tp = r.tcp_pose(plus), tm = r.tcp_pose(minus);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::AngleAxisd turn(tp.linear() * tm.linear().transpose());
      const Eigen::Vector3d w = turn.angle() * turn.axis() / (2 * h);
      const auto col = static_cast<Eigen::Index>(i);
      worst = std::max(worst, (jac.block<3, 1>(0, col) - v).cwiseAbs().maxCoeff());
      worst = std::max(worst, (jac.block<3, 1>(3, col) - w).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(kinematics, RobotTest,
                         ::testing::Values("abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx", "ur10e"));

}  // namespace
}  // namespace pipegrasp::kinematics

namespace pipegrasp::kinematics {
namespace {

// On a rail, joint 6 translates the mount: FK, the Jacobian and the link poses equal those of
// the robot placed at the moved mount, and every IK solution at a carriage position carries it
// and reaches the pose (the FK round trip), on every shipped robot.
TEST(kinematics, OnRailTheCarriageMovesTheMountAndIkCarriesIt) {
  for (const std::string name : {"abb_irb2400_10", "kuka_kr16_2", "kuka_kr6_r700_sixx", "ur10e"}) {
    SCOPED_TRACE(name);
    const Robot& arm = shipped(name);
    LinearAxis axis;
    axis.direction = Eigen::Vector3d(0.6, 0.8, 0.0);
    axis.limit = {-2.0, 3.0, 1.0};
    const Robot rail = arm.on_rail(axis);
    ASSERT_EQ(rail.joint_count(), 7u);
    EXPECT_EQ(rail.joints().back().name, "rail");
    std::mt19937_64 random(7);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random); };
    auto solutions = std::make_unique<IkSolutions>();
    for (int k = 0; k < 50; ++k) {
      Joints q(7);
      for (std::size_t j = 0; j < 6; ++j) q[j] = uniform(arm.joints()[j].limit.lower, arm.joints()[j].limit.upper);
      q[6] = uniform(-2.0, 3.0);
      Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
      moved.translation() = axis.direction * q[6];
      const Robot placed = arm.placed_at(moved * arm.world_T_mount());
      const Joints arm_q = Joints::of_arm(q.arm());
      const Eigen::Isometry3d tcp = rail.tcp_pose(q);
      EXPECT_LE((tcp.matrix() - placed.tcp_pose(arm_q).matrix()).norm(), 1e-12);
      Jacobian a, b;
      rail.jacobian(q, a);
      placed.jacobian(arm_q, b);
      EXPECT_LE((a - b).norm(), 1e-12);
      std::vector<Eigen::Isometry3d> links_rail(arm.links().size()), links_placed(arm.links().size());
      rail.link_poses(q, links_rail);
      placed.link_poses(arm_q, links_placed);
      for (std::size_t l = 0; l < links_rail.size(); ++l)
        EXPECT_LE((links_rail[l].matrix() - links_placed[l].matrix()).norm(), 1e-12) << "link " << l;
      EXPECT_LE((tcp.translation() - rail.joint0_origin(q[6])).norm(), rail.reach_bound_m());

      solve_ik(rail, tcp, *solutions, q[6]);
      ASSERT_GT(solutions->count, 0);
      bool found = false;
      for (int s = 0; s < solutions->count; ++s) {
        const Joints& x = solutions->q[static_cast<std::size_t>(s)];
        ASSERT_EQ(x.size(), 7u);
        EXPECT_EQ(x[6], q[6]);
        const Eigen::Isometry3d reached = rail.tcp_pose(x);
        EXPECT_LE((reached.translation() - tcp.translation()).norm(), 1e-9);
        EXPECT_LE(Eigen::AngleAxisd(reached.linear().transpose() * tcp.linear()).angle(), 1e-9);
        double d = 0;
        for (std::size_t j = 0; j < 6; ++j) d = std::max(d, std::abs(x[j] - q[j]));
        found = found || d < 1e-7;
      }
      EXPECT_TRUE(found) << "the sampled configuration is among the solutions";
    }
  }
}

}  // namespace
}  // namespace pipegrasp::kinematics

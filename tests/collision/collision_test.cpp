#include "collision_fixture.hpp"

#include <random>

#include "support/paper_pipes.hpp"

namespace pipegrasp::collision::test {
namespace {

// The configuration the tests hold the robot in: the TCP at (2.0, -0.855, 0.545) m with the
// approach straight down, clear of everything in the test cells.
const kinematics::Joints kTestJoints{1.5707963267948966, 0, 0, 0, -1.5707963267948966, 0};
// The finger tips lie 15 mm beyond the TCP along the approach (robot file: fingers to 180 mm,
// TCP at 165 mm from the flange).
constexpr double kFingerTipBeyondTcp_m = 0.015;

CollisionSettings default_settings() { return {}; }

// The robot on the test cells' mount, for poses only.
const kinematics::Robot& test_robot() {
  static const kinematics::Robot robot = [] {
    TempDir dir("-test-robot");
    return abb_robot(Cell::load(dir.write("cell.yaml", cell_with("")), dir.path()));
  }();
  return robot;
}
Eigen::Vector3d test_tcp() { return test_robot().tcp_pose(kTestJoints).translation(); }

TEST(TestSetUp, TheTestConfigurationApproachesStraightDown) {
  const Eigen::Isometry3d tcp = test_robot().tcp_pose(kTestJoints);
  EXPECT_TRUE(tcp.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(FiabCell, KnownFreeAndCollidingConfigurations) {
  const Cell cell = Cell::load(source_jobs() / "cells" / "fiab.yaml", source_jobs());
  const kinematics::Robot robot = abb_robot(cell);
  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {200, 0, 0}});
  const CollisionModel model(robot, cell, pipe, default_settings());
  CollisionWorkspace workspace(model);
  workspace.detach_pipe();

  // Pointing down over the free floor beside the fixture table.
  const kinematics::Joints free_q{1.5707963267948966, 0, 0, 0, -1.5707963267948966, 0};
  Contact contact;
  EXPECT_TRUE(workspace.configuration_free(free_q, Phase::carrying, &contact)) << model.describe(contact);
  kinematics::IkSolutions solutions;

  // The TCP inside the fixture table: every solution collides, and the report names the table.
  kinematics::solve_ik(robot, tcp_down({1.35, -0.75, 0.45}), solutions);
  ASSERT_GT(solutions.count, 0);
  for (int i = 0; i < solutions.count; ++i) {
    Contact each;
    EXPECT_FALSE(workspace.configuration_free(solutions.q[static_cast<std::size_t>(i)], Phase::carrying, &each));
    EXPECT_NE(model.describe(each).find(" vs "), std::string::npos);
  }
  workspace.configuration_free(solutions.q[0], Phase::carrying, &contact);
  EXPECT_TRUE(contact.other_is_obstacle);
  EXPECT_EQ(cell.obstacles()[static_cast<std::size_t>(contact.other)].name.rfind("fixture", 0), 0u)
      << model.describe(contact);
}

class SafetyDistance : public ::testing::TestWithParam<MarginMethod> {
 protected:
  CollisionSettings settings() const {
    CollisionSettings s;
    s.margin_method = GetParam();
    return s;
  }
};
INSTANTIATE_TEST_SUITE_P(BothMethods, SafetyDistance,
                         ::testing::Values(MarginMethod::inflated_shapes, MarginMethod::distance_queries));

TEST_P(SafetyDistance, BoundaryBetweenBoxes) {
  // A plate under the finger tips: 9.9 mm fails, 10.1 mm passes (box–box: exact distance).
  for (double gap_mm : {9.9, 10.1}) {
    TempDir dir;
    const Eigen::Vector3d top = test_tcp() - Eigen::Vector3d(0, 0, kFingerTipBeyondTcp_m + gap_mm / 1000);
    const Cell cell = Cell::load(
        dir.write("cell.yaml", cell_with(box_line("plate", {300, 300, 20}, top * 1000 - Eigen::Vector3d(0, 0, 10)))),
        dir.path());
    const kinematics::Robot robot = abb_robot(cell);
    const CollisionModel model(robot, cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), settings());
    CollisionWorkspace workspace(model);
    workspace.detach_pipe();
    const kinematics::Joints q = kTestJoints;
    Contact contact;
    const bool free = workspace.configuration_free(q, Phase::carrying, &contact);
    EXPECT_EQ(free, gap_mm > 10) << gap_mm << " mm: " << model.describe(contact);
    if (!free) {
      EXPECT_NEAR(contact.distance_m, gap_mm / 1000, 1e-6);
      EXPECT_EQ(model.describe(contact).rfind("finger_", 0), 0u) << model.describe(contact);
    }
  }
}

TEST_P(SafetyDistance, BoundaryBetweenPipeAndSphere) {
  // A ball beside the carried pipe's far end (capsule–sphere: the inflated capsule is exact).
  for (double gap_mm : {9.9, 10.1}) {
    TempDir dir;
    const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {400, 0, 0}});
    const Eigen::Isometry3d tcp = test_robot().tcp_pose(kTestJoints);
    // The pipe lies along the TCP's x axis from the TCP; the ball sits below its point at 380 mm.
    const double ball_radius = 0.020;
    const Eigen::Vector3d ball = tcp * Eigen::Vector3d(0.380, 0, 0.006 + gap_mm / 1000 + ball_radius);
    std::ostringstream line;
    line.precision(17);
    line << "  - {name: ball, sphere: {radius_mm: 20}, pose: {position_mm: [" << ball.x() * 1000
         << ", " << ball.y() * 1000 << ", " << ball.z() * 1000 << "], rpy_deg: [0, 0, 0]}}\n";
    const Cell cell = Cell::load(dir.write("cell.yaml", cell_with(line.str())), dir.path());
    const kinematics::Robot robot = abb_robot(cell);
    const CollisionModel model(robot, cell, pipe, settings());
    CollisionWorkspace workspace(model);
    workspace.attach_pipe(Eigen::Isometry3d::Identity(), 0);  // pipe frame = TCP frame
    const kinematics::Joints q = kTestJoints;
    Contact contact;
    const bool free = workspace.configuration_free(q, Phase::carrying, &contact);
    EXPECT_EQ(free, gap_mm > 10) << gap_mm << " mm: " << model.describe(contact);
    if (!free) {
      EXPECT_EQ(model.describe(contact).rfind("pipe:S1 vs ball", 0), 0u) << model.describe(contact);
    }
  }
}

TEST(CarriedPipe, HitsAnObstacleWhileTheRobotDoesNot) {
  TempDir dir;
  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {400, 0, 0}});
  const Eigen::Isometry3d tcp = test_robot().tcp_pose(kTestJoints);
  const Eigen::Vector3d post = tcp * Eigen::Vector3d(0.350, 0, 0);
  const Cell cell = Cell::load(
      dir.write("cell.yaml", cell_with(box_line("post", {40, 40, 400}, post * 1000))), dir.path());
  const kinematics::Robot robot = abb_robot(cell);
  const CollisionModel model(robot, cell, pipe, default_settings());
  CollisionWorkspace workspace(model);
  const kinematics::Joints q = kTestJoints;
  workspace.detach_pipe();
  EXPECT_TRUE(workspace.configuration_free(q, Phase::carrying));
  workspace.attach_pipe(Eigen::Isometry3d::Identity(), 0);
  Contact contact;
  EXPECT_FALSE(workspace.configuration_free(q, Phase::carrying, &contact));
  EXPECT_EQ(model.describe(contact), "pipe:S1 vs post (intersecting)");
}

TEST(CarriedPipe, AgainstTheRobotItself) {
  TempDir dir;
  // A pipe that runs from the TCP back through the gripper towards the flange, then sideways.
  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {100, 0, 0}, {100, 0, -120}, {0, 0, -120}});
  const Cell cell = Cell::load(dir.write("cell.yaml", cell_with("")), dir.path());
  const kinematics::Robot robot = abb_robot(cell);
  const CollisionModel model(robot, cell, pipe, default_settings());
  CollisionWorkspace workspace(model);
  const kinematics::Joints q = kTestJoints;
  workspace.attach_pipe(Eigen::Isometry3d::Identity(), 0);
  Contact contact;
  EXPECT_FALSE(workspace.configuration_free(q, Phase::carrying, &contact));
  EXPECT_FALSE(contact.other_is_obstacle);
  EXPECT_NE(model.describe(contact).find("pipe:S3"), std::string::npos) << model.describe(contact);
  // The grasped section between the fingers is allowed, the same pipe without S3 is free.
  const frame::PipeFrame short_pipe = pipe_through({{0, 0, 0}, {100, 0, 0}});
  const CollisionModel short_model(robot, cell, short_pipe, default_settings());
  CollisionWorkspace short_workspace(short_model);
  short_workspace.attach_pipe(Eigen::Isometry3d::Identity(), 0);
  EXPECT_TRUE(short_workspace.configuration_free(q, Phase::carrying, &contact)) << short_model.describe(contact);
}

TEST(BetweenWaypoints, AThinObstacleIsCaughtOnlyByTheSegmentCheck) {
  TempDir dir;
  const Cell probe = Cell::load(dir.write("probe.yaml", cell_with("")), dir.path());
  const kinematics::Robot robot = abb_robot(probe);
  const kinematics::Joints q0 = kTestJoints;
  kinematics::Joints q1 = q0;
  q1[0] += 0.5;  // swing about joint 1 by ~29°
  kinematics::Joints middle = q0;
  middle[0] += 0.25;
  const Eigen::Isometry3d at_middle = robot.tcp_pose(middle);
  // A 2 mm sheet through the TCP at mid-swing, its normal along the TCP's motion there.
  const Eigen::Vector3d motion = (robot.tcp_pose(q1).translation() - robot.tcp_pose(q0).translation()).normalized();
  const double yaw_deg = std::atan2(motion.y(), motion.x()) * 180 / 3.14159265358979323846;
  std::ostringstream line;
  line.precision(17);
  line << "  - {name: sheet, box: {size_mm: [2, 200, 200]}, pose: {position_mm: ["
       << at_middle.translation().x() * 1000 << ", " << at_middle.translation().y() * 1000 << ", "
       << at_middle.translation().z() * 1000 << "], rpy_deg: [0, 0, " << yaw_deg << "]}}\n";
  const Cell cell = Cell::load(dir.write("cell.yaml", cell_with(line.str())), dir.path());
  const kinematics::Robot placed = abb_robot(cell);
  const CollisionModel model(placed, cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), default_settings());
  CollisionWorkspace workspace(model);
  workspace.detach_pipe();
  EXPECT_TRUE(workspace.configuration_free(q0, Phase::carrying));
  EXPECT_TRUE(workspace.configuration_free(q1, Phase::carrying));
  Contact contact;
  int states = 0;
  EXPECT_FALSE(workspace.segment_free(q0, q1, Phase::carrying, &contact, &states));
  EXPECT_NE(model.describe(contact).find("vs sheet"), std::string::npos) << model.describe(contact);
  // 0.5 rad at 1° per step: 29 steps, 28 interior states; the sheet is found before all of
  // them are evaluated, and a free motion through the open cell is certified by the
  // clearances of far fewer.
  EXPECT_GE(states, 1);
  EXPECT_LT(states, 28);
  const Cell open_cell = Cell::load(dir.write("open.yaml", cell_with("")), dir.path());
  const CollisionModel open_model(placed, open_cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), default_settings());
  CollisionWorkspace open_workspace(open_model);
  open_workspace.detach_pipe();
  EXPECT_TRUE(open_workspace.segment_free(q0, q1, Phase::carrying, &contact, &states));
  EXPECT_GE(states, 1);
  EXPECT_LT(states, 14);
}

TEST(AllowedPairs, AreIgnoredAndNothingElse) {
  const auto check = [](double plate_gap_mm, const std::string& allowed, Contact* contact) {
    TempDir dir;
    const Eigen::Vector3d top = test_tcp() - Eigen::Vector3d(0, 0, kFingerTipBeyondTcp_m + plate_gap_mm / 1000);
    const Cell cell = Cell::load(
        dir.write("cell.yaml", cell_with(box_line("plate", {300, 300, 20}, top * 1000 - Eigen::Vector3d(0, 0, 10)), allowed)),
        dir.path());
    const kinematics::Robot robot = abb_robot(cell);
    const CollisionModel model(robot, cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), default_settings());
    CollisionWorkspace workspace(model);
    workspace.detach_pipe();
    const bool free = workspace.configuration_free(kTestJoints, Phase::carrying, contact);
    return std::make_pair(free, free ? std::string() : model.describe(*contact));
  };
  Contact contact;
  // The fingers touch the plate: allowed, so the configuration is free.
  EXPECT_TRUE(check(-5, "[[plate, finger_left], [finger_right, plate]]", &contact).first);
  // Without the pair for finger_right, that finger is reported.
  auto [free, what] = check(-5, "[[plate, finger_left]]", &contact);
  EXPECT_FALSE(free);
  EXPECT_EQ(what.rfind("finger_right vs plate", 0), 0u) << what;
  // Pushed up into the gripper body, which is not allowed.
  std::tie(free, what) = check(-90, "[[plate, finger_left], [finger_right, plate]]", &contact);
  EXPECT_FALSE(free);
  EXPECT_EQ(what.rfind("gripper_body vs plate", 0), 0u) << what;
}

TEST(PipeAndFixture, RestsAtWaypointZeroOnly) {
  TempDir dir;
  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {400, 0, 0}});
  const Eigen::Isometry3d tcp = test_robot().tcp_pose(kTestJoints);
  // A support block 1 mm under the pipe near its far end.
  const Eigen::Vector3d support = tcp * Eigen::Vector3d(0.350, 0, 0.006 + 0.001 + 0.020);
  std::string text = cell_with(box_line("support", {40, 40, 40}, support * 1000));
  text.replace(text.find("fixture: [rest]"), 15, "fixture: [support]");
  const Cell cell = Cell::load(dir.write("cell.yaml", text), dir.path());
  const kinematics::Robot robot = abb_robot(cell);
  const CollisionModel model(robot, cell, pipe, default_settings());
  CollisionWorkspace workspace(model);
  workspace.attach_pipe(Eigen::Isometry3d::Identity(), 0);
  const kinematics::Joints q = kTestJoints;
  EXPECT_TRUE(workspace.configuration_free(q, Phase::at_fixture));
  EXPECT_TRUE(workspace.configuration_free(q, Phase::leaving_fixture));  // touching, not inside
  EXPECT_FALSE(workspace.configuration_free(q, Phase::carrying));
}

}  // namespace
}  // namespace pipegrasp::collision::test

namespace pipegrasp::collision::test {
namespace {

TEST(LargeCells, GiveTheSameAnswersThroughTheBroadphaseTree) {
  // 80 far-away balls push the cell past the size at which the FCL tree is used.
  std::string far;
  for (int i = 0; i < 80; ++i) {
    far += "  - {name: far" + std::to_string(i) + ", sphere: {radius_mm: 5}, pose: {position_mm: [" +
           std::to_string(-3000 - 20 * i) + ", 0, 0], rpy_deg: [0, 0, 0]}}\n";
  }
  for (double gap_mm : {9.9, 10.1}) {
    TempDir dir;
    const Eigen::Vector3d top = test_tcp() - Eigen::Vector3d(0, 0, kFingerTipBeyondTcp_m + gap_mm / 1000);
    const Cell cell = Cell::load(
        dir.write("cell.yaml", cell_with(far + box_line("plate", {300, 300, 20}, top * 1000 - Eigen::Vector3d(0, 0, 10)))),
        dir.path());
    ASSERT_GT(cell.obstacles().size(), 64u);
    const CollisionModel model(test_robot(), cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), {});
    CollisionWorkspace workspace(model);
    workspace.detach_pipe();
    Contact contact;
    EXPECT_EQ(workspace.configuration_free(kTestJoints, Phase::carrying, &contact), gap_mm > 10)
        << model.describe(contact);
  }
}

TEST(SegmentCheck, EqualsCheckingEveryInteriorState) {
  // The certified sweep must give every segment the answer configuration_free gives its
  // interior states, and a failing one the contact of its middle state or else of its first
  // failing state; with a hint of a state to try first, the same answer, and on failure a
  // state that fails. Random motions of the robot carrying Pipe1 through the FIAB cell, at
  // random grasps, near the fixture and in flight.
  const Cell cell = Cell::load(source_jobs() / "cells" / "fiab.yaml", source_jobs());
  const kinematics::Robot robot = abb_robot(cell);
  const frame::PipeFrame pipe = frame::PipeFrame::build(pipegrasp::test::paper_pipe1_spec());
  const CollisionModel model(robot, cell, pipe, default_settings());
  CollisionWorkspace sweep(model), reference(model);
  std::mt19937_64 random(7), hint_random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  kinematics::IkSolutions solutions;
  int free_segments = 0, failing_segments = 0, hinted_failures = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    frame::Grasp grasp;
    grasp.section = static_cast<int>(unit(random) * static_cast<double>(pipe.sections().size()));
    grasp.len_m = unit(random) * pipe.sections()[static_cast<std::size_t>(grasp.section)].length_m;
    grasp.phi_rad = (unit(random) * 2 - 1) * 3.14159265358979323846;
    grasp.flipped = unit(random) < 0.5;
    const Eigen::Isometry3d tcp_T_pipe = frame::grasp_pose(pipe, grasp).inverse();
    sweep.attach_pipe(tcp_T_pipe, grasp.section);
    reference.attach_pipe(tcp_T_pipe, grasp.section);
    // Start from a TCP pose over the fixture table or in the open, pointing down.
    const Eigen::Vector3d start(1.0 + 2.0 * unit(random), -0.8 + 1.6 * unit(random), 0.7 + 0.9 * unit(random));
    kinematics::solve_ik(robot, tcp_down(start), solutions);
    if (solutions.count == 0) continue;
    const kinematics::Joints q0 = solutions.q[static_cast<std::size_t>(unit(random) * solutions.count)];
    kinematics::Joints q1 = q0;
    for (std::size_t j = 0; j < q1.size(); ++j) {
      const auto& limit = robot.joints()[j].limit;
      q1[j] = std::clamp(q0[j] + (unit(random) * 2 - 1) * 0.8, limit.lower, limit.upper);
    }
    const Phase phase = trial % 3 == 0 ? Phase::leaving_fixture : Phase::carrying;
    double largest = 0;
    for (std::size_t j = 0; j < q1.size(); ++j) largest = std::max(largest, std::fabs(q1[j] - q0[j]));
    const int steps = std::max(1, static_cast<int>(std::ceil(largest / default_settings().max_joint_step_rad - 1e-12)));
    auto state = [&](int k) {
      kinematics::Joints q(q0.size());
      for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + (q1[j] - q0[j]) * (static_cast<double>(k) / steps);
      return q;
    };
    bool expected = true;
    Contact expected_contact;
    // The middle state's contact when it fails, else the first failing state's.
    if (steps >= 4) expected = reference.configuration_free(state(steps / 2), phase, &expected_contact);
    for (int k = 1; k < steps && expected; ++k) expected = reference.configuration_free(state(k), phase, &expected_contact);
    Contact contact;
    int states = 0;
    ASSERT_EQ(sweep.segment_free(q0, q1, phase, &contact, &states), expected) << "trial " << trial;
    EXPECT_LE(states, steps);  // the middle state may count twice
    if (expected) {
      ++free_segments;
    } else {
      ++failing_segments;
      EXPECT_EQ(model.describe(contact), model.describe(expected_contact)) << "trial " << trial;
    }
    SweepHint hint{unit(hint_random), 0.5};
    ASSERT_EQ(sweep.segment_free(q0, q1, phase, nullptr, nullptr, &hint), expected) << "trial " << trial;
    if (expected) {
      EXPECT_EQ(hint.failed_at_t, -1) << "trial " << trial;
    } else {
      const int k = static_cast<int>(std::lround(hint.failed_at_t * steps));
      ASSERT_TRUE(k >= 1 && k < steps) << "trial " << trial << ": " << hint.failed_at_t;
      EXPECT_FALSE(reference.configuration_free(state(k), phase)) << "trial " << trial;
      if (k == static_cast<int>(std::lround(hint.try_first_t * steps))) ++hinted_failures;
    }
  }
  EXPECT_GT(free_segments, 100);
  EXPECT_GT(failing_segments, 100);
  EXPECT_GT(hinted_failures, 20);  // failures found at the hint's state
}

}  // namespace
}  // namespace pipegrasp::collision::test

// Approach and retreat (evaluate/approach.hpp) on a constructed case: a free approach follows the
// straight line along −z_tcp on the chosen IK branch; an obstacle placed on that line just
// above the grasp blocks it, is reported by sample and colliding pair, and makes the grasp
// infeasible only when the order asks for checked approaches.
#include "evaluate/approach.hpp"
#include "evaluate/evaluator.hpp"
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace pipegrasp::evaluate {
namespace {

// Scenario with the approach settings `approach` after the default weights.
struct ApproachScenario : test::Scenario {
  ApproachScenario(const std::string& obstacles, const std::string& approach, const std::string& tag)
      : test::Scenario(obstacles, test::kTwoWaypoints, std::string(test::kDefaultWeights) + approach, "-" + tag) {}
};

TEST(Approach, FreeApproachFollowsTheStraightLineOnTheChosenBranch) {
  const ApproachScenario scenario("", "approach: {distance_mm: 100, checked: true}\n", "free");
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  int checked = 0;
  for (std::uint64_t index = 0; index < problem.grid().size() && checked < 5; index += 7) {
    const frame::GridGrasp g = problem.grid().at(index);
    GraspReport report;
    const Evaluation e = evaluate(problem, workspace, g, {}, &report);
    if (!e.score.feasible()) continue;
    ++checked;
    ASSERT_TRUE(report.approach_planned);
    const ApproachRetreat& planned = report.approach;
    EXPECT_TRUE(planned.ok()) << planned.failure();
    ASSERT_TRUE(planned.approach.complete);
    ASSERT_TRUE(planned.retreat.complete);
    EXPECT_EQ(planned.approach.samples, 20);  // 100 mm at most 5 mm apart
    ASSERT_EQ(planned.approach.q.size(), 21u);
    ASSERT_EQ(planned.retreat.q.size(), 21u);
    EXPECT_EQ(planned.approach.q.back(), report.waypoints.front().joints);
    EXPECT_EQ(planned.retreat.q.front(), report.waypoints.back().joints);
    const Eigen::Isometry3d grasp = report.waypoints.front().tcp_pose;
    const Eigen::Isometry3d release = report.waypoints.back().tcp_pose;
    const Eigen::Vector3d pre = grasp.translation() - 0.1 * grasp.linear().col(2);
    EXPECT_LT((scenario.robot().tcp_pose(planned.approach.q.front()).translation() - pre).norm(), 1e-9);
    const Eigen::Vector3d retracted = release.translation() - 0.1 * release.linear().col(2);
    EXPECT_LT((scenario.robot().tcp_pose(planned.retreat.q.back()).translation() - retracted).norm(), 1e-9);
    for (std::size_t k = 0; k < planned.approach.q.size(); ++k) {
      const Eigen::Isometry3d tcp = scenario.robot().tcp_pose(planned.approach.q[k]);
      const Eigen::Vector3d expected = pre + (grasp.translation() - pre) * (static_cast<double>(k) / 20.0);
      EXPECT_LT((tcp.translation() - expected).norm(), 1e-9) << "sample " << k;
      EXPECT_LT((tcp.linear() - grasp.linear()).norm(), 1e-9) << "sample " << k;
      if (k > 0) {  // the same branch: small joint steps
        for (std::size_t j = 0; j < 6; ++j) {
          EXPECT_LT(std::abs(planned.approach.q[k][j] - planned.approach.q[k - 1][j]), 0.35);
        }
      }
    }
  }
  EXPECT_GT(checked, 0) << "no feasible grasp in the scenario";
}

TEST(Approach, ObstacleAboveTheGraspBlocksTheApproachAndIsReported) {
  // Find grasps whose 400 mm approach is free, then put a small sphere on the approach line
  // behind the TCP, beyond the gripper and wrist (which lie on that line at the grasp: the TCP is
  // 165 mm in front of the flange, the wrist centre 85 mm behind it), and check the same grasp
  // again. Where the sphere still touches the robot at the grasp itself, the next distance or
  // grasp is tried: the case must block the approach only.
  const std::string approach = "approach: {distance_mm: 400";
  const ApproachScenario free("", approach + "}\n", "free");
  EvaluationWorkspace workspace(free.problem());
  int tried = 0, blocked = 0;
  for (std::uint64_t index = 0; index < free.problem().grid().size() && blocked < 2 && tried < 40; index += 3) {
    const frame::GridGrasp g = free.problem().grid().at(index);
    GraspReport report;
    if (!evaluate(free.problem(), workspace, g, {}, &report).score.feasible()) continue;
    ASSERT_TRUE(report.approach.ok());  // checked: a feasible grasp has a free approach
    const Eigen::Isometry3d grasp = report.waypoints.front().tcp_pose;
    for (const double behind_m : {0.30, 0.35, 0.40}) {
      ++tried;
      const Eigen::Vector3d at = (grasp.translation() - behind_m * grasp.linear().col(2)) * 1000.0;
      const std::string obstacle = "  - {name: blocker, sphere: {radius_mm: 5}, pose: {position_mm: [" +
                                   std::to_string(at.x()) + ", " + std::to_string(at.y()) + ", " +
                                   std::to_string(at.z()) + "], rpy_deg: [0, 0, 0]}}\n";
      const std::string tag = std::to_string(index) + "-" + std::to_string(static_cast<int>(behind_m * 1000));
      const ApproachScenario unchecked(obstacle, approach + ", checked: false}\n", "unchecked" + tag);
      EvaluationWorkspace w1(unchecked.problem());
      GraspReport r1;
      if (!evaluate(unchecked.problem(), w1, g, {}, &r1).score.feasible()) continue;  // hit at the grasp
      ASSERT_TRUE(r1.approach_planned);
      ASSERT_FALSE(r1.approach.approach.ok) << "the sphere on the approach line was not hit";
      // (The release pose is 100 mm above the grasp, so the retreat may meet the sphere too.)
      const std::string& failure = r1.approach.failure();
      EXPECT_EQ(failure.rfind("approach sample", 0), 0u) << failure;
      EXPECT_NE(failure.find("blocker"), std::string::npos) << failure;
      EXPECT_NE(failure.find("from the grasp"), std::string::npos) << failure;

      // Checked (the default): the same grasp is one violation, with and without a report.
      const ApproachScenario checked(obstacle, approach + "}\n", "checked" + tag);
      EvaluationWorkspace w2(checked.problem());
      GraspReport r2;
      EXPECT_EQ(evaluate(checked.problem(), w2, g, {}, &r2).score.constraint_cost, 1);
      EXPECT_EQ(r2.score.constraint_cost, 1);
      EXPECT_EQ(r2.approach.failure(), failure);
      EXPECT_EQ(evaluate(checked.problem(), w2, g).score.constraint_cost, 1);
      ++blocked;
      break;
    }
  }
  EXPECT_GT(blocked, 0) << "no constructed case: " << tried << " placements tried";
}

TEST(Approach, HomeMovesAreCheckedForTheJobNotForTheSearch) {
  // A home pose away from the job (joint 1 turned by 60° from the pre-grasp) with a small sphere
  // at its TCP: the move from home fails with the sphere named, the grasp stays feasible (the
  // home moves do not count in the search), and without the sphere both home moves pass.
  const std::string approach = "approach: {distance_mm: 100}\n";
  const ApproachScenario free("", approach, "home-free");
  EvaluationWorkspace workspace(free.problem());
  int blocked = 0;
  for (std::uint64_t index = 0; index < free.problem().grid().size() && blocked < 1; index += 5) {
    const frame::GridGrasp g = free.problem().grid().at(index);
    GraspReport report;
    if (!evaluate(free.problem(), workspace, g, {}, &report).score.feasible()) continue;
    ApproachRequest request = approach_request(free.problem(), g, report.waypoints.front().joints,
                                               report.waypoints.back().joints);
    kinematics::Joints home = report.approach.approach.q.front();
    home[0] += 60.0 * M_PI / 180.0;
    if (!free.robot().within_limits(home)) continue;
    request.home = home;
    collision::CollisionWorkspace c0(free.problem().collision_model());
    auto ik = std::make_unique<kinematics::IkSolutions>();
    const ApproachRetreat clear = plan_approach_retreat(free.problem().collision_model(), c0, *ik, request);
    ASSERT_TRUE(clear.from_home && clear.to_home);
    if (!clear.job_ok()) continue;  // the swing itself meets the cell: try another grasp
    EXPECT_EQ(clear.from_home->q.front(), home);
    EXPECT_EQ(clear.from_home->q.back(), clear.approach.q.front());
    EXPECT_EQ(clear.to_home->q.front(), clear.retreat.q.back());

    const Eigen::Vector3d at = free.robot().tcp_pose(home).translation() * 1000.0;
    const std::string obstacle = "  - {name: blocker, sphere: {radius_mm: 5}, pose: {position_mm: [" +
                                 std::to_string(at.x()) + ", " + std::to_string(at.y()) + ", " +
                                 std::to_string(at.z()) + "], rpy_deg: [0, 0, 0]}}\n";
    const ApproachScenario blocking(obstacle, approach, "home-blocked" + std::to_string(index));
    EvaluationWorkspace w1(blocking.problem());
    GraspReport r1;
    if (!evaluate(blocking.problem(), w1, g, {}, &r1).score.feasible()) continue;  // the sphere is in the job's way
    collision::CollisionWorkspace c1(blocking.problem().collision_model());
    const ApproachRetreat blocked_home = plan_approach_retreat(blocking.problem().collision_model(), c1, *ik, request);
    EXPECT_TRUE(blocked_home.ok());  // the search's answer
    ASSERT_FALSE(blocked_home.job_ok());
    EXPECT_EQ(blocked_home.job_failure().rfind("the home pose: ", 0), 0u) << blocked_home.job_failure();
    EXPECT_NE(blocked_home.job_failure().find("blocker"), std::string::npos) << blocked_home.job_failure();
    ++blocked;
  }
  EXPECT_EQ(blocked, 1) << "no constructed case";
}

TEST(Approach, ZeroDistanceIsTheGraspItself) {
  const ApproachScenario scenario("", "approach: {distance_mm: 0}\n", "zero");
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  for (std::uint64_t index = 0; index < problem.grid().size(); ++index) {
    const frame::GridGrasp g = problem.grid().at(index);
    GraspReport report;
    if (!evaluate(problem, workspace, g, {}, &report).score.feasible()) continue;
    EXPECT_TRUE(report.approach.ok());
    ASSERT_EQ(report.approach.approach.q.size(), 1u);
    EXPECT_EQ(report.approach.approach.q.front(), report.waypoints.front().joints);
    EXPECT_EQ(report.approach.retreat.q.front(), report.waypoints.back().joints);
    return;
  }
  FAIL() << "no feasible grasp";
}

}  // namespace
}  // namespace pipegrasp::evaluate

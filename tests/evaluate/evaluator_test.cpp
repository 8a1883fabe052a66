#include "evaluate/evaluator.hpp"
#include "evaluate/layered_path.hpp"
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace pipegrasp::evaluate {
namespace {

using test::kTwoWaypoints;
using test::Scenario;

TEST(Deb, FeasibleBeatsInfeasibleThenFewerViolationsThenLowerCost) {
  GraspScore feasible_cheap{0, 1.0}, feasible_dear{0, 2.0};
  GraspScore one{1}, three{3};
  EXPECT_TRUE(better(feasible_dear, one));
  EXPECT_FALSE(better(one, feasible_dear));
  EXPECT_TRUE(better(one, three));
  EXPECT_FALSE(better(three, one));
  EXPECT_TRUE(better(feasible_cheap, feasible_dear));
  EXPECT_FALSE(better(feasible_dear, feasible_cheap));
  EXPECT_FALSE(better(one, GraspScore{1}));  // equal: neither is better
  EXPECT_FALSE(better(feasible_cheap, feasible_cheap));
}

// Translational Jacobian of the TCP by central differences of FK: independent of the
// robot's analytic Jacobian.
Eigen::Matrix<double, 3, 6> numeric_jv(const kinematics::Robot& robot, const kinematics::Joints& q) {
  Eigen::Matrix<double, 3, 6> jv;
  const double h = 1e-6;
  for (std::size_t j = 0; j < 6; ++j) {
    kinematics::Joints a = q, b = q;
    a[j] += h;
    b[j] -= h;
    jv.col(static_cast<Eigen::Index>(j)) = (robot.tcp_pose(a).translation() - robot.tcp_pose(b).translation()) / (2 * h);
  }
  return jv;
}

TEST(Evaluator, ObjectivesMatchAHandComputationOnTwoWaypoints) {
  const Scenario scenario("", kTwoWaypoints);
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  int feasible = 0;
  for (std::uint64_t index = 0; index < problem.grid().size() && feasible < 12; index += 3) {
    const frame::GridGrasp g = problem.grid().at(index);
    GraspReport report;
    const Evaluation e = evaluate(problem, workspace, g, {}, &report);
    if (!e.score.feasible()) continue;
    ++feasible;
    const auto& q0 = report.waypoints[0].joints;
    const auto& q1 = report.waypoints[1].joints;
    double o1 = 0;
    for (std::size_t j = 0; j < 6; ++j) o1 += (q1[j] - q0[j]) * (q1[j] - q0[j]);
    EXPECT_NEAR(e.score.objectives[Objective::joint_motion], o1, 1e-12);
    const Eigen::Vector3d u = (report.waypoints[1].tcp_pose.translation() -
                               report.waypoints[0].tcp_pose.translation()).normalized();
    const Eigen::Matrix<double, 3, 6> jv = numeric_jv(scenario.robot(), q1);
    const double alpha = 1.0 / std::sqrt(u.dot(jv * jv.transpose() * u));
    EXPECT_NEAR(e.score.objectives[Objective::manipulability], alpha, 1e-6 * alpha);
    EXPECT_NEAR(report.waypoints[1].terms[Objective::manipulability], e.score.objectives[Objective::manipulability], 1e-15);
    EXPECT_NEAR(e.score.objectives[Objective::deformation], report.waypoints[1].terms[Objective::deformation], 1e-15);
    EXPECT_NEAR(e.score.total, 0.5 * o1 + 0.2 * e.score.objectives[Objective::deformation] + 0.3 * e.score.objectives[Objective::manipulability],
                1e-9 * e.score.total);
    // The chosen pair is the cheapest pair of collision-free IK solutions.
    kinematics::IkSolutions first, second;
    kinematics::solve_ik(scenario.robot(), report.waypoints[0].tcp_pose, first);
    kinematics::solve_ik(scenario.robot(), report.waypoints[1].tcp_pose, second);
    collision::CollisionWorkspace check(problem.collision_model());
    check.attach_pipe(frame::grasp_pose(problem.pipe(), problem.grid().grasp(g)).inverse(), g.section);
    double best = kInfinity;
    for (int a = 0; a < first.count; ++a) {
      const auto& qa = first.q[static_cast<std::size_t>(a)];
      if (!check.configuration_free(qa, collision::Phase::at_fixture)) continue;
      for (int b = 0; b < second.count; ++b) {
        const auto& qb = second.q[static_cast<std::size_t>(b)];
        if (!check.configuration_free(qb, collision::Phase::carrying)) continue;
        if (!check.segment_free(qa, qb, collision::Phase::leaving_fixture)) continue;
        double d = 0;
        for (std::size_t j = 0; j < 6; ++j) d += (qb[j] - qa[j]) * (qb[j] - qa[j]);
        const Eigen::Matrix<double, 3, 6> jb = numeric_jv(scenario.robot(), qb);
        best = std::min(best, 0.5 * d + 0.3 / std::sqrt(u.dot(jb * jb.transpose() * u)));
      }
    }
    EXPECT_NEAR(e.score.total - 0.2 * e.score.objectives[Objective::deformation], best, 1e-6 * best);
  }
  EXPECT_GT(feasible, 0);
}

TEST(Evaluator, ConstraintCostsCountEveryWaypoint) {
  // Waypoint 1 far out of reach, waypoint 2 inside a wall block: 2 + 1.
  const Scenario scenario(
      "  - {name: block, box: {size_mm: [1500, 1500, 400]}, pose: {position_mm: [1900, -700, 300], rpy_deg: [0, 0, 0]}}\n",
      "  - {position_mm: [1900, -700, 800], rpy_deg: [0, 0, 0]}\n"
      "  - {position_mm: [6000, 3000, 800], rpy_deg: [0, 0, 0]}\n"
      "  - {position_mm: [1900, -700, 300], rpy_deg: [0, 0, 0]}\n");
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  for (std::uint64_t index = 0; index < problem.grid().size(); index += 5) {
    GraspReport report;
    const Evaluation e = evaluate(problem, workspace, problem.grid().at(index), {}, &report);
    EXPECT_EQ(report.waypoints[1].status, WaypointStatus::unreachable);
    EXPECT_EQ(report.waypoints[1].ik_solutions, 0);
    if (report.waypoints[2].status == WaypointStatus::colliding) {
      EXPECT_NE(report.waypoints[2].contact.find("vs block"), std::string::npos) << report.waypoints[2].contact;
    }
    const int expected = 2 + (report.waypoints[0].status == WaypointStatus::ok ? 0 : report.waypoints[0].status == WaypointStatus::unreachable ? 2 : 1) +
                         (report.waypoints[2].status == WaypointStatus::ok ? 0 : report.waypoints[2].status == WaypointStatus::unreachable ? 2 : 1);
    EXPECT_EQ(e.score.constraint_cost, expected);
    EXPECT_NE(report.waypoints[2].status, WaypointStatus::ok);
    // Without a report the same cost comes out.
    EXPECT_EQ(evaluate(problem, workspace, problem.grid().at(index)).score.constraint_cost, expected);
  }
}

TEST(Evaluator, DetailAgreesWithTheReport) {
  // Waypoint 1 out of reach for some grasps and a wall block at waypoint 2 for others, so the
  // grid holds feasible, unreachable and colliding grasps.
  const Scenario scenario(
      "  - {name: block, box: {size_mm: [600, 600, 40]}, pose: {position_mm: [2000, -680, 400], rpy_deg: [0, 0, 0]}}\n",
      kTwoWaypoints);
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  int feasible = 0, infeasible = 0;
  for (bool single_ik : {false, true}) {
    EvaluationOptions options;
    options.single_ik = single_ik;
    for (std::uint64_t index = 0; index < problem.grid().size(); ++index) {
      const frame::GridGrasp g = problem.grid().at(index);
      GraspReport report;
      evaluate(problem, workspace, g, options, &report);
      const Evaluation e = evaluate(problem, workspace, g, options);
      const EvaluationDetail detail = last_detail(workspace);
      ASSERT_EQ(detail.waypoints.size(), report.waypoints.size());
      for (std::size_t i = 0; i < report.waypoints.size(); ++i) {
        EXPECT_EQ(detail.waypoints[i], report.waypoints[i].status) << index << " waypoint " << i;
      }
      if (e.score.feasible()) {
        ++feasible;
        ASSERT_EQ(detail.path.size(), report.waypoints.size());
        for (std::size_t i = 0; i < detail.path.size(); ++i) EXPECT_EQ(detail.path[i], report.waypoints[i].joints);
        EXPECT_FALSE(detail.approach_failed);
      } else {
        ++infeasible;
        EXPECT_TRUE(detail.path.empty());
        int cuts = 0;
        for (auto cut : detail.cut_segments) cuts += cut;
        EXPECT_EQ(static_cast<std::size_t>(cuts), report.cut_segments.size()) << index;
      }
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

TEST(Evaluator, DeterministicAcrossThreadsAndWorkspaces) {
  const Scenario scenario("", kTwoWaypoints);
  const Problem& problem = scenario.problem();
  const std::uint64_t n = problem.grid().size();
  std::vector<GraspScore> serial(n), parallel(n);
  {
    EvaluationWorkspace workspace(problem);
    for (std::uint64_t i = 0; i < n; ++i) serial[i] = evaluate(problem, workspace, problem.grid().at(i)).score;
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      EvaluationWorkspace workspace(problem);
      for (std::uint64_t i = n; i-- > 0;) {  // reverse order, interleaved
        if (static_cast<int>(i % 2) == t) parallel[i] = evaluate(problem, workspace, problem.grid().at(i)).score;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (std::uint64_t i = 0; i < n; ++i) {
    EXPECT_EQ(serial[i].constraint_cost, parallel[i].constraint_cost);
    EXPECT_EQ(serial[i].total, parallel[i].total);  // bit-identical
    EXPECT_EQ(serial[i].objectives, parallel[i].objectives);
  }
}

TEST(Evaluator, CutoffSkipsEdgeChecksOnlyForGraspsThatCannotWin) {
  const Scenario scenario("", kTwoWaypoints);
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
    const Evaluation full = evaluate(problem, workspace, problem.grid().at(i));
    if (!full.score.feasible()) continue;
    EvaluationOptions low;
    low.cutoff = full.score.total * 0.5;  // the grasp cannot beat this
    const Evaluation bounded = evaluate(problem, workspace, problem.grid().at(i), low);
    EXPECT_TRUE(bounded.score.bounded);
    EXPECT_LE(bounded.score.total, full.score.total);
    EvaluationOptions high;
    high.cutoff = full.score.total * 2;
    const Evaluation exact = evaluate(problem, workspace, problem.grid().at(i), high);
    EXPECT_FALSE(exact.score.bounded);
    EXPECT_EQ(exact.score.total, full.score.total);
  }
}

TEST(Evaluator, SingleIkFollowsOneBranch) {
  const Scenario scenario("", kTwoWaypoints);
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  EvaluationOptions single;
  single.single_ik = true;
  int both = 0;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
    const Evaluation multi = evaluate(problem, workspace, problem.grid().at(i));
    GraspReport report;
    const Evaluation one = evaluate(problem, workspace, problem.grid().at(i), single, &report);
    if (one.score.feasible()) {
      // One configuration per waypoint, reproducing the TCP; never cheaper than the graph.
      for (const auto& wp : report.waypoints) {
        EXPECT_EQ(wp.ik_solutions, 1);
        EXPECT_LT((scenario.robot().tcp_pose(wp.joints).translation() - wp.tcp_pose.translation()).norm(), 1e-9);
      }
      if (multi.score.feasible()) {
        ++both;
        // The numeric IK lands within ~1e-10 rad of an analytic branch.
        EXPECT_GE(one.score.total, multi.score.total * (1 - 1e-8));
      }
    }
  }
  EXPECT_GT(both, 0);
}

}  // namespace
}  // namespace pipegrasp::evaluate

namespace pipegrasp::evaluate {
namespace {

TEST(Evaluator, LowerBoundNeverExceedsTheTotal) {
  const Scenario scenario(
      "  - {name: post, box: {size_mm: [60, 60, 1200]}, pose: {position_mm: [1750, -700, 600], rpy_deg: [0, 0, 0]}}\n",
      kTwoWaypoints);
  const Problem& problem = scenario.problem();
  EvaluationWorkspace workspace(problem);
  int feasible = 0, infeasible = 0;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) {
    const frame::GridGrasp g = problem.grid().at(i);
    const double bound = lower_bound(problem, workspace, g);
    const Evaluation e = evaluate(problem, workspace, g);
    if (e.score.feasible()) {
      ++feasible;
      EXPECT_LE(bound, e.score.total);
    } else {
      ++infeasible;
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

TEST(Evaluator, LowerBoundIsInfiniteWhenAWaypointIsUnreachable) {
  const Scenario scenario("", "  - {position_mm: [1900, -700, 500], rpy_deg: [0, 0, 0]}\n"
                              "  - {position_mm: [6000, 3000, 800], rpy_deg: [0, 0, 0]}\n");
  EvaluationWorkspace workspace(scenario.problem());
  EXPECT_EQ(lower_bound(scenario.problem(), workspace, scenario.problem().grid().at(0)), GraspScore::kInfinityCost);
}

}  // namespace
}  // namespace pipegrasp::evaluate

namespace pipegrasp::evaluate {
namespace {

// An order that sets none of them gets the schema's defaults, which are also the settings
// structs' own and the collision library's: code that builds settings itself gets what an
// order file gets.
TEST(ProblemSettings, SchemaDefaultsAreTheSettingsDefaults) {
  const test::Scenario scenario("", test::kTwoWaypoints);
  const ProblemSettings& s = scenario.problem().settings();
  const parse::CollisionSettings collision;
  EXPECT_EQ(s.collision.safety_distance_m, collision.safety_distance_m);
  EXPECT_EQ(s.collision.max_joint_step_rad, collision.max_joint_step_rad);
  EXPECT_EQ(collision::CollisionSettings{}.safety_distance_m, collision.safety_distance_m);
  EXPECT_EQ(collision::CollisionSettings{}.max_joint_step_rad, collision.max_joint_step_rad);
  EXPECT_EQ(s.fea.max_element_m, parse::FeaSettings{}.max_element_m);
  EXPECT_EQ(s.approach.distance_m, parse::ApproachSettings{}.distance_m);
  EXPECT_EQ(s.approach.checked, parse::ApproachSettings{}.checked);
}

}  // namespace
}  // namespace pipegrasp::evaluate

namespace pipegrasp::evaluate {
namespace {

// A section wider than the gripper's jaws (the shipped robots close on 6 to 20 mm): no grasp
// there can be held, whatever the robot could reach.
TEST(Evaluator, GraspOnASectionTheGripperCannotCloseOnIsInfeasible) {
  const test::Scenario scenario("", test::kTwoWaypoints);
  ProblemSettings settings = scenario.problem().settings();
  frame::PipeSpec spec;
  for (const auto& m : settings.pipe.materials()) spec.materials.push_back(m);
  for (const auto& n : settings.pipe.nodes()) spec.nodes.push_back(n);
  spec.sections.push_back({"S1", "A", "B", 0.022, 0.020, "cu", {}});
  settings.pipe = frame::PipeFrame::build(spec);
  const Problem wide(settings, scenario.robot(), scenario.problem().collision_model().cell());
  EvaluationWorkspace workspace(wide);
  const frame::GridGrasp g{0, 2, 3, 0};
  GraspReport report;
  const Evaluation e = evaluate(wide, workspace, g, {}, &report);
  EXPECT_EQ(e.score.constraint_cost, 2 * static_cast<int>(wide.waypoint_count()));
  EXPECT_EQ(report.grasp_failure, "section S1 is 22 mm OD; the gripper closes on 6 to 20 mm");
  EXPECT_EQ(lower_bound(wide, workspace, g), GraspScore::kInfinityCost);
  EXPECT_TRUE(scenario.problem().gripper_fits(0));
  EXPECT_FALSE(wide.gripper_fits(0));
}

}  // namespace
}  // namespace pipegrasp::evaluate

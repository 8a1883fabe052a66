// The evaluation record (evaluation_record.hpp): exact, compact and strict, and what the
// evaluator produces round-trips through it.
#include "evaluate/evaluation_record.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

#include "evaluate/parallel.hpp"

namespace pipegrasp::evaluate {
namespace {

constexpr std::size_t kSixJoints = 6;

std::optional<EvaluationRecord> decode_evaluation_six(std::string_view bytes) {
  return decode_evaluation(bytes, kSixJoints);
}

// The paper's Pipe1 in the FIAB, as jobs/pipe1.yaml orders it.
struct Pipe1 {
  parse::Order order = parse::load_order(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml");
  collision::Cell cell = collision::Cell::load(order.cell_file, order.allowed_root);
  kinematics::Robot robot = kinematics::Robot::load(order.robot_file, {order.allowed_root, cell.robot_mount()});
};
const Pipe1& pipe1() {
  static const Pipe1 pipe;
  return pipe;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(const EvaluationRecord& a, const EvaluationRecord& b) {
  EXPECT_EQ(a.score.constraint_cost, b.score.constraint_cost);
  EXPECT_EQ(bits(a.score.total), bits(b.score.total));
  for (std::size_t k = 0; k < kObjectiveCount; ++k) {
    EXPECT_EQ(bits(a.score.objectives[k]), bits(b.score.objectives[k])) << k;
  }
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    for (std::size_t j = 0; j < a.path[i].size(); ++j) EXPECT_EQ(bits(a.path[i][j]), bits(b.path[i][j]));
  }
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.cut_segments, b.cut_segments);
  EXPECT_EQ(a.approach_failed, b.approach_failed);
}

EvaluationRecord feasible_record() {
  EvaluationRecord e;
  e.score.constraint_cost = 0;
  e.score.total = 0.1 + 0.2;
  e.score.objectives[Objective::joint_motion] = std::nextafter(1.0, 2.0);
  e.score.objectives[Objective::deformation] = -0.0;
  e.score.objectives[Objective::manipulability] = 1e-310;  // subnormal
  e.waypoints.assign(11, WaypointStatus::ok);
  for (int i = 0; i < 11; ++i) {
    e.path.push_back({-3.14159 + i, 1e-300, -0.0, std::nextafter(0.5, 1.0), 2.0 * i, -1.0 / 3.0});
  }
  return e;
}

EvaluationRecord infeasible_record() {
  EvaluationRecord e;
  e.score.constraint_cost = 7;
  e.waypoints.assign(11, WaypointStatus::ok);
  e.waypoints[0] = WaypointStatus::unreachable;
  e.waypoints[5] = WaypointStatus::colliding;
  e.waypoints[10] = WaypointStatus::colliding;
  e.cut_segments.assign(10, 0);
  e.cut_segments[2] = e.cut_segments[9] = 1;
  return e;
}

TEST(EvaluationRecord, FeasibleRoundTripsBitForBit) {
  const EvaluationRecord e = feasible_record();
  const std::string bytes = encode_evaluation(e.score, e.detail());
  EXPECT_EQ(bytes.size(), 8u + 11u * 48u + 8u * (1 + kObjectiveCount));
  const auto back = decode_evaluation_six(bytes);
  ASSERT_TRUE(back);
  expect_same(*back, e);
  const auto score = decode_evaluation_score(bytes, 11, kSixJoints);
  ASSERT_TRUE(score);
  EXPECT_EQ(bits(score->total), bits(e.score.total));
  EXPECT_EQ(bits(score->objectives[Objective::manipulability]), bits(e.score.objectives[Objective::manipulability]));
  EXPECT_FALSE(decode_evaluation_score(bytes, 10, kSixJoints));  // another trajectory's length
  // Little-endian whatever the host: the format byte, then the flags (objectives, path).
  EXPECT_EQ(bytes[0], '\x02');
  EXPECT_EQ(bytes[1], '\x03');
  EXPECT_EQ(bytes.substr(6, 2), std::string("\x0b\x00", 2));
}

TEST(EvaluationRecord, InfeasibleIsSmallAndRoundTrips) {
  const EvaluationRecord e = infeasible_record();
  const std::string bytes = encode_evaluation(e.score, e.detail());
  EXPECT_EQ(bytes.size(), 8u + 3u + 2u);  // header, 2-bit statuses, cut bits; no objectives
  const auto back = decode_evaluation_six(bytes);
  ASSERT_TRUE(back);
  expect_same(*back, e);
  EXPECT_EQ(bits(back->score.total), bits(GraspScore::kInfinityCost));

  // Only a failed approach: the header alone.
  EvaluationRecord approach;
  approach.score.constraint_cost = 1;
  approach.waypoints.assign(11, WaypointStatus::ok);
  approach.approach_failed = true;
  const std::string small = encode_evaluation(approach.score, approach.detail());
  EXPECT_EQ(small.size(), 8u);
  expect_same(*decode_evaluation_six(small), approach);

  // An infeasible score with unusual objectives keeps them.
  EvaluationRecord odd = infeasible_record();
  odd.score.total = 5.0;
  expect_same(*decode_evaluation_six(encode_evaluation(odd.score, odd.detail())), odd);
}

TEST(EvaluationRecord, TwoStepEncodingEqualsOneStep) {
  const EvaluationRecord e = feasible_record();
  std::string out = "leftover bytes of an earlier record";
  begin_evaluation_record(e.detail(), out);
  finish_evaluation_record(e.score, out);
  EXPECT_EQ(out, encode_evaluation(e.score, e.detail()));
}

TEST(EvaluationRecord, RejectsInconsistentInput) {
  EvaluationRecord e = feasible_record();
  e.path.pop_back();
  EXPECT_THROW((void)encode_evaluation(e.score, e.detail()), std::invalid_argument);
  e = infeasible_record();
  e.cut_segments.pop_back();
  EXPECT_THROW((void)encode_evaluation(e.score, e.detail()), std::invalid_argument);
  e = infeasible_record();
  e.score.constraint_cost = -1;
  EXPECT_THROW((void)encode_evaluation(e.score, e.detail()), std::invalid_argument);
}

TEST(EvaluationRecord, TruncatedOrGarbageValuesAreMisses) {
  for (const EvaluationRecord& e : {feasible_record(), infeasible_record()}) {
    const std::string bytes = encode_evaluation(e.score, e.detail());
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      EXPECT_FALSE(decode_evaluation_six(bytes.substr(0, n))) << n;
      EXPECT_FALSE(decode_evaluation_score(bytes.substr(0, n), 11, kSixJoints)) << n;
    }
    EXPECT_FALSE(decode_evaluation_six(bytes + '\0'));
    std::string other_format = bytes;
    other_format[0] = '\x01';
    EXPECT_FALSE(decode_evaluation_six(other_format));
    std::string unknown_flag = bytes;
    unknown_flag[1] = static_cast<char>(unknown_flag[1] | 0x20);
    EXPECT_FALSE(decode_evaluation_six(unknown_flag));
  }
  // A status code 3 and a set padding bit.
  const EvaluationRecord e = infeasible_record();
  std::string bytes = encode_evaluation(e.score, e.detail());
  std::string bad_status = bytes;
  bad_status[8] = static_cast<char>(bad_status[8] | 0x0c);
  EXPECT_FALSE(decode_evaluation_six(bad_status));
  std::string padding = bytes;
  padding[10] = static_cast<char>(padding[10] | 0x80);
  EXPECT_FALSE(decode_evaluation_six(padding));
  // The old 41-byte score format, and empty values.
  EXPECT_FALSE(decode_evaluation_six(std::string(41, '\0').replace(0, 1, "\x01")));
  EXPECT_FALSE(decode_evaluation_six(""));

  // Random bytes, and random single-byte changes of good records: never a crash, and whatever
  // decodes is a value the encoder writes (it encodes back to the same bytes).
  std::mt19937_64 rng(11);
  std::vector<std::string> inputs;
  for (int k = 0; k < 2000; ++k) {
    std::string junk(rng() % 64, '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    if (!junk.empty() && k % 2 == 0) junk[0] = '\x02';
    inputs.push_back(junk);
  }
  for (const EvaluationRecord& good : {feasible_record(), infeasible_record()}) {
    const std::string clean = encode_evaluation(good.score, good.detail());
    for (int k = 0; k < 2000; ++k) {
      std::string changed = clean;
      changed[rng() % changed.size()] = static_cast<char>(rng());
      inputs.push_back(changed);
    }
  }
  for (const std::string& input : inputs) {
    const auto decoded = decode_evaluation_six(input);
    if (decoded) {
      EXPECT_EQ(encode_evaluation(decoded->score, decoded->detail()), input);
    }
  }
}

TEST(EvaluationRecord, RealEvaluationsRoundTrip) {
  // Every kind of outcome the evaluator produces on a coarse Pipe1 grid, through the parallel
  // evaluator's detail sink as the cache receives them.
  const Pipe1& c = pipe1();
  parse::Order order = c.order;
  order.grid.len_step_mm = 50;
  order.grid.phi_step_deg = 30;
  const Problem problem(order, c.robot, c.cell);
  std::vector<frame::GridGrasp> grasps;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) grasps.push_back(problem.grid().at(i));
  std::vector<GraspScore> scores(grasps.size());
  std::vector<std::string> records(grasps.size());
  ParallelEvaluator evaluator(problem, 2);
  evaluator.evaluate(grasps, {}, scores, [&](std::size_t i, const EvaluationDetail& detail) {
    begin_evaluation_record(detail, records[i]);
  });
  std::size_t feasible = 0;
  EvaluationWorkspace workspace(problem);
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    finish_evaluation_record(scores[i], records[i]);
    const auto back = decode_evaluation_six(records[i]);
    ASSERT_TRUE(back) << i;
    const GraspScore fresh = evaluate(problem, workspace, grasps[i]).score;
    EvaluationRecord want;
    want.score = fresh;
    const EvaluationDetail detail = last_detail(workspace);
    want.path.assign(detail.path.begin(), detail.path.end());
    want.waypoints.assign(detail.waypoints.begin(), detail.waypoints.end());
    want.cut_segments.assign(detail.cut_segments.begin(), detail.cut_segments.end());
    want.approach_failed = detail.approach_failed;
    expect_same(*back, want);
    EXPECT_EQ(back->path.empty(), !fresh.feasible());
    feasible += fresh.feasible() ? 1 : 0;
  }
  EXPECT_GT(feasible, 0u);
  EXPECT_LT(feasible, grasps.size());
}


TEST(EvaluationRecord, JointCountIsPartOfTheLayout) {
  const EvaluationRecord e = feasible_record();
  const std::string bytes = encode_evaluation(e.score, e.detail());
  EXPECT_FALSE(decode_evaluation(bytes, 7));
  EXPECT_FALSE(decode_evaluation_score(bytes, 11, 7));
  EXPECT_TRUE(decode_evaluation_score(bytes, 11, 6));
  // Seven joints per configuration: 8 more bytes per waypoint.
  EvaluationRecord seven = e;
  for (auto& q : seven.path) {
    kinematics::Joints longer(7);
    for (std::size_t j = 0; j < 6; ++j) longer[j] = q[j];
    longer[6] = 1.25;
    q = longer;
  }
  const std::string seven_bytes = encode_evaluation(seven.score, seven.detail());
  EXPECT_EQ(seven_bytes.size(), bytes.size() + 11u * 8u);
  const auto back = decode_evaluation(seven_bytes, 7);
  ASSERT_TRUE(back);
  expect_same(*back, seven);
  seven.path[3] = e.path[3];  // one configuration of another joint count
  EXPECT_THROW((void)encode_evaluation(seven.score, seven.detail()), std::invalid_argument);
}

}  // namespace
}  // namespace pipegrasp::evaluate

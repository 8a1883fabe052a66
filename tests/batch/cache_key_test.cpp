// The context keys: stable for the same inputs, changed by what the results depend on and by
// nothing else; and the value encodings of both record kinds: exact, compact and strict.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <random>

#include "cache/content_hash.hpp"
#include "cache_keys.hpp"
#include "evaluate/parallel.hpp"
#include "order_context.hpp"

namespace {

using namespace pipegrasp;

const cli::OrderContext& pipe1() {
  static const cli::OrderContext context =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml", {});
  return context;
}

TEST(ContextKey, IsADigestAndStable) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(c.order, *c.robot, *c.cell, false);
  EXPECT_TRUE(cache::is_digest(key));
  EXPECT_EQ(key, cli::context_key(c.order, *c.robot, *c.cell, false));
}

TEST(ContextKey, EvaluatorVersionAndSingleIkChangeIt) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(c.order, *c.robot, *c.cell, false);
  EXPECT_NE(key, cli::context_key(c.order, *c.robot, *c.cell, false, evaluate::kEvaluatorVersion + 1));
  EXPECT_NE(key, cli::context_key(c.order, *c.robot, *c.cell, true));
}

TEST(ContextKey, NightlyCopyHasTheSameKeyAsTheOriginal) {
  // Same robot, cell, pipe and settings, another file, comments and relative paths.
  const auto& c = pipe1();
  const cli::OrderContext copy =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "nightly" / "pipe1-repeat.yaml", {});
  EXPECT_EQ(cli::context_key(c.order, *c.robot, *c.cell, false),
            cli::context_key(copy.order, *copy.robot, *copy.cell, false));
}

TEST(DeformationContextKey, DependsOnlyOnWhatTheFeaReads) {
  const auto& c = pipe1();
  const std::string key = cli::deformation_context_key(*c.problem);
  EXPECT_TRUE(cache::is_digest(key));
  EXPECT_EQ(key, cli::deformation_context_key(*c.problem));
  EXPECT_NE(key, cli::context_key(c.order, *c.robot, *c.cell, false));
  EXPECT_NE(key, cli::deformation_context_key(*c.problem, fea::kDeformationVersion + 1));

  // Another robot (and its URDF) on the same order: a new grasp context, the same deformation
  // context.
  const cli::OrderContext kuka = cli::load_order_context(
      std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "nightly" / "pipe1-kuka.yaml", {});
  const evaluate::Problem on_kuka(c.order, *kuka.robot, *kuka.cell);
  EXPECT_NE(cli::context_key(c.order, *c.robot, *c.cell, false),
            cli::context_key(c.order, *kuka.robot, *kuka.cell, false));
  EXPECT_EQ(key, cli::deformation_context_key(on_kuka));

  auto key_of = [&](const std::function<void(parse::Order&)>& edit) {
    parse::Order order = c.order;
    edit(order);
    const evaluate::Problem problem(order, *c.robot, *c.cell);
    return cli::deformation_context_key(problem);
  };
  // Settings the FEA does not read.
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.collision.safety_distance_m += 0.001; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.objective.weights[0] += 0.01; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.grid.phi_step_deg = 2; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.trajectory[3].translation().z() += 0.001; }));
  // What it does read.
  EXPECT_NE(key, key_of([](parse::Order& o) { o.grid.len_step_mm = 2; }));
  EXPECT_NE(key, key_of([](parse::Order& o) { o.fea.max_element_m = 0.02; }));
  EXPECT_NE(key, key_of([](parse::Order& o) {
    o.trajectory[3].linear() = Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                               o.trajectory[3].linear();
  }));
  EXPECT_NE(key, key_of([](parse::Order& o) { o.trajectory.push_back(o.trajectory.back()); }));
}

TEST(DeformationContextKey, ChangesWithThePipe) {
  const auto& c = pipe1();
  const cli::OrderContext pipe2 =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe2.yaml", {});
  EXPECT_NE(cli::deformation_context_key(*c.problem), cli::deformation_context_key(*pipe2.problem));
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(const cli::CachedEvaluation& a, const cli::CachedEvaluation& b) {
  EXPECT_EQ(a.score.constraint_cost, b.score.constraint_cost);
  EXPECT_EQ(bits(a.score.total), bits(b.score.total));
  EXPECT_EQ(bits(a.score.joint_motion), bits(b.score.joint_motion));
  EXPECT_EQ(bits(a.score.deformation_mm), bits(b.score.deformation_mm));
  EXPECT_EQ(bits(a.score.manipulability), bits(b.score.manipulability));
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    for (std::size_t j = 0; j < a.path[i].size(); ++j) EXPECT_EQ(bits(a.path[i][j]), bits(b.path[i][j]));
  }
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.cut_segments, b.cut_segments);
  EXPECT_EQ(a.approach_failed, b.approach_failed);
}

cli::CachedEvaluation feasible_record() {
  cli::CachedEvaluation e;
  e.score.constraint_cost = 0;
  e.score.total = 0.1 + 0.2;
  e.score.joint_motion = std::nextafter(1.0, 2.0);
  e.score.deformation_mm = -0.0;
  e.score.manipulability = 1e-310;  // subnormal
  e.waypoints.assign(11, evaluate::WaypointStatus::ok);
  for (int i = 0; i < 11; ++i) {
    e.path.push_back({-3.14159 + i, 1e-300, -0.0, std::nextafter(0.5, 1.0), 2.0 * i, -1.0 / 3.0});
  }
  return e;
}

cli::CachedEvaluation infeasible_record() {
  cli::CachedEvaluation e;
  e.score.constraint_cost = 7;
  e.waypoints.assign(11, evaluate::WaypointStatus::ok);
  e.waypoints[0] = evaluate::WaypointStatus::unreachable;
  e.waypoints[5] = evaluate::WaypointStatus::colliding;
  e.waypoints[10] = evaluate::WaypointStatus::colliding;
  e.cut_segments.assign(10, 0);
  e.cut_segments[2] = e.cut_segments[9] = 1;
  return e;
}

TEST(EvaluationRecord, FeasibleRoundTripsBitForBit) {
  const cli::CachedEvaluation e = feasible_record();
  const std::string bytes = cli::encode_evaluation(e.score, e.detail());
  EXPECT_EQ(bytes.size(), 8u + 11u * 48u + 32u);
  const auto back = cli::decode_evaluation(bytes);
  ASSERT_TRUE(back);
  expect_same(*back, e);
  const auto score = cli::decode_evaluation_score(bytes, 11);
  ASSERT_TRUE(score);
  EXPECT_EQ(bits(score->total), bits(e.score.total));
  EXPECT_EQ(bits(score->manipulability), bits(e.score.manipulability));
  EXPECT_FALSE(cli::decode_evaluation_score(bytes, 10));  // another trajectory's length
  // Little-endian whatever the host: the format byte, then the flags (objectives, path).
  EXPECT_EQ(bytes[0], '\x02');
  EXPECT_EQ(bytes[1], '\x03');
  EXPECT_EQ(bytes.substr(6, 2), std::string("\x0b\x00", 2));
}

TEST(EvaluationRecord, InfeasibleIsSmallAndRoundTrips) {
  const cli::CachedEvaluation e = infeasible_record();
  const std::string bytes = cli::encode_evaluation(e.score, e.detail());
  EXPECT_EQ(bytes.size(), 8u + 3u + 2u);  // header, 2-bit statuses, cut bits; no objectives
  const auto back = cli::decode_evaluation(bytes);
  ASSERT_TRUE(back);
  expect_same(*back, e);
  EXPECT_EQ(bits(back->score.total), bits(evaluate::GraspScore::kInfinityCost));

  // Only a failed approach: the header alone.
  cli::CachedEvaluation approach;
  approach.score.constraint_cost = 1;
  approach.waypoints.assign(11, evaluate::WaypointStatus::ok);
  approach.approach_failed = true;
  const std::string small = cli::encode_evaluation(approach.score, approach.detail());
  EXPECT_EQ(small.size(), 8u);
  expect_same(*cli::decode_evaluation(small), approach);

  // An infeasible score with unusual objectives keeps them.
  cli::CachedEvaluation odd = infeasible_record();
  odd.score.total = 5.0;
  expect_same(*cli::decode_evaluation(cli::encode_evaluation(odd.score, odd.detail())), odd);
}

TEST(EvaluationRecord, TwoStepEncodingEqualsOneStep) {
  const cli::CachedEvaluation e = feasible_record();
  std::string out = "leftover bytes of an earlier record";
  cli::begin_evaluation_record(e.detail(), out);
  cli::finish_evaluation_record(e.score, out);
  EXPECT_EQ(out, cli::encode_evaluation(e.score, e.detail()));
}

TEST(EvaluationRecord, RejectsInconsistentInput) {
  cli::CachedEvaluation e = feasible_record();
  e.path.pop_back();
  EXPECT_THROW((void)cli::encode_evaluation(e.score, e.detail()), std::invalid_argument);
  e = infeasible_record();
  e.cut_segments.pop_back();
  EXPECT_THROW((void)cli::encode_evaluation(e.score, e.detail()), std::invalid_argument);
  e = infeasible_record();
  e.score.constraint_cost = -1;
  EXPECT_THROW((void)cli::encode_evaluation(e.score, e.detail()), std::invalid_argument);
}

TEST(EvaluationRecord, TruncatedOrGarbageValuesAreMisses) {
  for (const cli::CachedEvaluation& e : {feasible_record(), infeasible_record()}) {
    const std::string bytes = cli::encode_evaluation(e.score, e.detail());
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      EXPECT_FALSE(cli::decode_evaluation(bytes.substr(0, n))) << n;
      EXPECT_FALSE(cli::decode_evaluation_score(bytes.substr(0, n), 11)) << n;
    }
    EXPECT_FALSE(cli::decode_evaluation(bytes + '\0'));
    std::string other_format = bytes;
    other_format[0] = '\x01';
    EXPECT_FALSE(cli::decode_evaluation(other_format));
    std::string unknown_flag = bytes;
    unknown_flag[1] = static_cast<char>(unknown_flag[1] | 0x20);
    EXPECT_FALSE(cli::decode_evaluation(unknown_flag));
  }
  // A status code 3 and a set padding bit.
  const cli::CachedEvaluation e = infeasible_record();
  std::string bytes = cli::encode_evaluation(e.score, e.detail());
  std::string bad_status = bytes;
  bad_status[8] = static_cast<char>(bad_status[8] | 0x0c);
  EXPECT_FALSE(cli::decode_evaluation(bad_status));
  std::string padding = bytes;
  padding[10] = static_cast<char>(padding[10] | 0x80);
  EXPECT_FALSE(cli::decode_evaluation(padding));
  // The old 41-byte score format, and empty values.
  EXPECT_FALSE(cli::decode_evaluation(std::string(41, '\0').replace(0, 1, "\x01")));
  EXPECT_FALSE(cli::decode_evaluation(""));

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
  for (const cli::CachedEvaluation& good : {feasible_record(), infeasible_record()}) {
    const std::string clean = cli::encode_evaluation(good.score, good.detail());
    for (int k = 0; k < 2000; ++k) {
      std::string changed = clean;
      changed[rng() % changed.size()] = static_cast<char>(rng());
      inputs.push_back(changed);
    }
  }
  for (const std::string& input : inputs) {
    const auto decoded = cli::decode_evaluation(input);
    if (decoded) {
      EXPECT_EQ(cli::encode_evaluation(decoded->score, decoded->detail()), input);
    }
  }
}

TEST(DeformationRecord, RoundTripsBitForBitAndRejectsOtherBytes) {
  fea::PositionDeformation d;
  d.max_deform_mm = {0.0, 0.1 + 0.2, 1e-310, -0.0, std::nextafter(2.0, 3.0)};
  d.o2_mm = d.max_deform_mm[1] + d.max_deform_mm[2] + d.max_deform_mm[4];
  const std::string bytes = cli::encode_deformation(d);
  EXPECT_EQ(bytes.size(), 11u + 8u * 5u);
  const auto back = cli::decode_deformation(bytes, 5);
  ASSERT_TRUE(back);
  EXPECT_EQ(bits(back->o2_mm), bits(d.o2_mm));
  ASSERT_EQ(back->max_deform_mm.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(bits(back->max_deform_mm[i]), bits(d.max_deform_mm[i]));
  EXPECT_FALSE(cli::decode_deformation(bytes, 4));
  for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_FALSE(cli::decode_deformation(bytes.substr(0, n), 5)) << n;
  EXPECT_FALSE(cli::decode_deformation(bytes + '\0', 5));
  EXPECT_FALSE(cli::decode_deformation("\x02" + bytes.substr(1), 5));
}

TEST(EvaluationRecord, RealEvaluationsRoundTrip) {
  // Every kind of outcome the evaluator produces on a coarse Pipe1 grid, through the parallel
  // evaluator's detail sink as the cache receives them.
  const auto& c = pipe1();
  parse::Order order = c.order;
  order.grid.len_step_mm = 50;
  order.grid.phi_step_deg = 30;
  const evaluate::Problem problem(order, *c.robot, *c.cell);
  std::vector<frame::GridGrasp> grasps;
  for (std::uint64_t i = 0; i < problem.grid().size(); ++i) grasps.push_back(problem.grid().at(i));
  std::vector<evaluate::GraspScore> scores(grasps.size());
  std::vector<std::string> records(grasps.size());
  evaluate::ParallelEvaluator evaluator(problem, 2);
  evaluator.evaluate(grasps, {}, scores, [&](std::size_t i, const evaluate::EvaluationDetail& detail) {
    cli::begin_evaluation_record(detail, records[i]);
  });
  std::size_t feasible = 0;
  evaluate::EvaluationWorkspace workspace(problem);
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    cli::finish_evaluation_record(scores[i], records[i]);
    const auto back = cli::decode_evaluation(records[i]);
    ASSERT_TRUE(back) << i;
    const evaluate::GraspScore fresh = evaluate::evaluate(problem, workspace, grasps[i]).score;
    cli::CachedEvaluation want;
    want.score = fresh;
    const evaluate::EvaluationDetail detail = evaluate::last_detail(workspace);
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

}  // namespace

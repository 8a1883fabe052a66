// run_order with the memo store, as `run` and `batch` use it: which records a run reads and
// writes, of both kinds, and that results do not depend on them. Small, coarse Pipe1 orders in
// a temporary jobs/ tree; each run loads its order afresh, as a new process would.
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "cache/memo_store.hpp"
#include "coarse_jobs.hpp"
#include "cache_keys.hpp"
#include "order_context.hpp"
#include "optimise/exhaustive.hpp"
#include "order_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace pipegrasp;

using pipegrasp::batch_test::read_file;
using pipegrasp::batch_test::replace_once;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

class OrderRunCache : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("pipegrasp-order-run-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    fs::create_directories(work_ / "jobs" / "a");
    base_ = pipegrasp::batch_test::coarse_jobs(work_ / "jobs");
    store_ = cache::MemoStore::open(work_ / "c.sqlite");
  }
  void TearDown() override {
    store_ = cache::MemoStore::disabled();
    if (!HasFailure()) fs::remove_all(work_);
  }

  // Writes jobs/a/<id>.yaml (the coarse Pipe1 order, edited) and returns its path.
  fs::path order(const std::string& id, const std::function<void(std::string&)>& edit = {}) {
    std::string text = base_;
    replace_once(text, "id: pipe1-fiab", "id: " + id);
    if (edit) edit(text);
    const fs::path file = work_ / "jobs" / "a" / (id + ".yaml");
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  cli::OrderRunOutcome run(const fs::path& file, cache::MemoStore* store) {
    const cli::OrderContext context = cli::load_order_context(file, {});
    cli::OrderRunSettings settings;
    settings.optimiser = context.order.optimiser;
    settings.threads = 2;
    settings.store = store;
    return cli::run_order(context, settings);
  }

  std::uint64_t stored_deformations() { return store_.stats().deformations; }

  fs::path work_;
  std::string base_;
  cache::MemoStore store_ = cache::MemoStore::disabled();
};

void expect_same_result(const cli::OrderRunOutcome& a, const cli::OrderRunOutcome& b) {
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.run.evaluations, b.run.evaluations);
  EXPECT_EQ(a.report.score.constraint_cost, b.report.score.constraint_cost);
  EXPECT_EQ(bits(a.report.score.total), bits(b.report.score.total));
  for (std::size_t k = 0; k < evaluate::kObjectiveCount; ++k) {
    EXPECT_EQ(bits(a.report.score.objectives[k]), bits(b.report.score.objectives[k])) << k;
  }
  ASSERT_EQ(a.report.waypoints.size(), b.report.waypoints.size());
  for (std::size_t i = 0; i < a.report.waypoints.size(); ++i) {
    for (std::size_t k = 0; k < evaluate::kObjectiveCount; ++k) {
      EXPECT_EQ(bits(a.report.waypoints[i].terms[k]), bits(b.report.waypoints[i].terms[k])) << i;
    }
    EXPECT_EQ(a.report.waypoints[i].joints, b.report.waypoints[i].joints) << i;
  }
}

TEST_F(OrderRunCache, SecondRunTakesEveryGraspAndEveryDeformationFromTheCache) {
  const fs::path file = order("p");
  const cli::OrderRunOutcome cold = run(file, &store_);
  EXPECT_EQ(cold.run.cache_hits, 0u);
  EXPECT_EQ(cold.deformations.loaded, 0u);
  EXPECT_GT(cold.deformations.computed, 0u);
  EXPECT_GT(cold.deformations.stored, 0u);
  EXPECT_LE(cold.deformations.stored, cold.deformations.computed);  // two threads may solve one
  EXPECT_EQ(stored_deformations(), cold.deformations.stored);
  const std::uint64_t grasp_records = store_.stats().grasp_evaluations;
  EXPECT_GT(grasp_records, 0u);
  EXPECT_LE(grasp_records, cold.run.evaluations);

  const cli::OrderRunOutcome warm = run(file, &store_);
  // Every grasp the warm run needed exactly came from the cache (it stores no new record,
  // below); the others its cutoffs settled again, as they did in the cold run.
  EXPECT_GT(warm.run.cache_hits, 0u);
  EXPECT_GT(cold.run.bounded.value_or(0), 0u);
  EXPECT_GE(warm.run.cache_hits + warm.run.bounded.value_or(0), warm.run.evaluations);
  EXPECT_EQ(warm.deformations.loaded, cold.deformations.stored);
  EXPECT_EQ(warm.deformations.computed, 0u);  // not even for the best grasp's report
  EXPECT_EQ(warm.deformations.stored, 0u);
  EXPECT_EQ(store_.stats().grasp_evaluations, grasp_records);
  EXPECT_EQ(stored_deformations(), cold.deformations.stored);
  EXPECT_EQ(store_.counters().put_conflicts, 0u);

  const cli::OrderRunOutcome off = run(file, nullptr);
  EXPECT_EQ(off.deformations.loaded, 0u);
  expect_same_result(cold, warm);
  expect_same_result(cold, off);
}

TEST_F(OrderRunCache, StoredRecordsHoldWhatAFreshEvaluationFinds) {
  const fs::path file = order("p");
  (void)run(file, &store_);
  const cli::OrderContext context = cli::load_order_context(file, {});
  const evaluate::Problem& problem = *context.problem;
  const std::string key = cli::context_key(problem, false);
  evaluate::EvaluationWorkspace workspace(problem);
  fea::DeformationWorkspace fea;
  std::size_t feasible = 0, grasps = 0, positions = 0;
  for (const cache::Record& record : store_.dump()) {
    if (record.kind == cache::RecordKind::grasp_evaluation) {
      ASSERT_EQ(record.context, key);
      const auto cached = evaluate::decode_evaluation(record.value, problem.robot().joint_count());
      ASSERT_TRUE(cached);
      const frame::GridGrasp g = problem.grid().at(static_cast<std::uint64_t>(record.index));
      const evaluate::GraspScore fresh = evaluate::evaluate(problem, workspace, g).score;
      EXPECT_EQ(evaluate::encode_evaluation(fresh, evaluate::last_detail(workspace)), record.value) << record.index;
      feasible += fresh.feasible() ? 1 : 0;
      ++grasps;
    } else {
      ASSERT_EQ(record.context, cli::deformation_context_key(problem));
      const auto cached = cli::decode_deformation(record.value, problem.waypoint_count());
      ASSERT_TRUE(cached);
      // Position index → (section, len) by the grid's numbering.
      int section = 0;
      auto rest = static_cast<std::uint64_t>(record.index);
      while (rest >= static_cast<std::uint64_t>(problem.grid().len_count(section))) {
        rest -= static_cast<std::uint64_t>(problem.grid().len_count(section));
        ++section;
      }
      const frame::Grasp position = problem.grid().grasp({section, static_cast<int>(rest), 0, 0});
      const fea::PositionDeformation want = fea::deformation(
          problem.fea_model(), section, position.len_m,
          [&] {
            std::vector<Eigen::Matrix3d> r;
            for (const auto& pose : context.order.trajectory) r.push_back(pose.linear());
            return r;
          }(),
          fea);
      EXPECT_EQ(cli::encode_deformation(want), record.value) << record.index;
      ++positions;
    }
  }
  EXPECT_GT(grasps, 0u);
  EXPECT_GT(feasible, 0u);
  EXPECT_GT(positions, 0u);
}

TEST_F(OrderRunCache, AnotherRobotReusesTheDeformationsButNoGraspEvaluation) {
  const cli::OrderRunOutcome abb = run(order("p"), &store_);
  const cli::OrderRunOutcome kuka = run(order("k", [](std::string& t) {
    replace_once(t, "robot: ../robots/abb_irb2400_10.yaml", "robot: ../robots/kuka_kr6_r700_sixx.yaml");
    replace_once(t, "export: [rapid, csv, report]", "export: [krl, csv, report]");
  }), &store_);
  EXPECT_NE(kuka.context_key, abb.context_key);
  EXPECT_EQ(kuka.deformation_context_key, abb.deformation_context_key);
  EXPECT_EQ(kuka.run.cache_hits, 0u);
  EXPECT_EQ(kuka.deformations.loaded, abb.deformations.stored);
  EXPECT_EQ(stored_deformations(), abb.deformations.stored + kuka.deformations.stored);
  // Bit-identical to the same order without the cache.
  expect_same_result(kuka, run(order("k2", [](std::string& t) {
    replace_once(t, "robot: ../robots/abb_irb2400_10.yaml", "robot: ../robots/kuka_kr6_r700_sixx.yaml");
    replace_once(t, "export: [rapid, csv, report]", "export: [krl, csv, report]");
  }), nullptr));
}

TEST_F(OrderRunCache, AnotherPipeOrTrajectoryOrientationFindsNoDeformation) {
  const cli::OrderRunOutcome base = run(order("p"), &store_);
  ASSERT_GT(base.deformations.stored, 0u);
  const std::vector<std::pair<std::string, std::function<void(std::string&)>>> changes = {
      {"pipe node", [](std::string& t) {
         replace_once(t, "{id: N7, xyz_mm: [200, -200, 250]}", "{id: N7, xyz_mm: [200, -200, 251]}");
       }},
      {"material", [](std::string& t) { replace_once(t, "density_kg_m3: 8960", "density_kg_m3: 8961"); }},
      {"trajectory orientation", [](std::string& t) {
         replace_once(t, "rpy_deg: [0, 7.5, 56.25]", "rpy_deg: [0, 7.5, 56.3]");
       }},
      {"fea element", [](std::string& t) { replace_once(t, "max_element_mm: 25", "max_element_mm: 20"); }},
      {"len step", [](std::string& t) { replace_once(t, "len_step_mm: 25", "len_step_mm: 20"); }},
  };
  int n = 0;
  for (const auto& [name, edit] : changes) {
    const cli::OrderRunOutcome changed = run(order("q" + std::to_string(n++), edit), &store_);
    EXPECT_NE(changed.deformation_context_key, base.deformation_context_key) << name;
    EXPECT_EQ(changed.deformations.loaded, 0u) << name;
    EXPECT_GT(changed.deformations.computed, 0u) << name;
  }
  // Moving the trajectory without turning it keeps gravity in the pipe frame: reused.
  const cli::OrderRunOutcome moved = run(order("moved", [](std::string& t) {
    replace_once(t, "[1200, -650, 746]", "[1200, -650, 747]");
  }), &store_);
  EXPECT_EQ(moved.deformation_context_key, base.deformation_context_key);
  EXPECT_GT(moved.deformations.loaded, 0u);
}

TEST_F(OrderRunCache, DamagedDeformationRecordsAreSolvedAgain) {
  const fs::path file = order("p");
  const cli::OrderRunOutcome cold = run(file, &store_);
  // Replace every stored deformation with garbage under a fresh store holding only those.
  cache::MemoStore damaged = cache::MemoStore::open(work_ / "damaged.sqlite");
  for (const cache::Record& record : store_.dump()) {
    if (record.kind != cache::RecordKind::deformation) continue;
    damaged.put(record.kind, record.context, record.index, record.value.substr(0, record.value.size() - 1));
  }
  damaged.flush();
  const cli::OrderRunOutcome again = run(file, &damaged);
  EXPECT_EQ(again.deformations.loaded, 0u);
  EXPECT_GT(again.deformations.computed, 0u);
  expect_same_result(cold, again);
}

void exhaustive(std::string& text) {
  replace_once(text, "algorithm: bees, strategy: str3, seed: 1, max_iterations: 3", "algorithm: exhaustive");
}

void expect_same_certified_result(const cli::OrderRunOutcome& a, const cli::OrderRunOutcome& b) {
  expect_same_result(a, b);
  EXPECT_EQ(a.run.certified, b.run.certified);
  ASSERT_TRUE(a.run.exhaustive && b.run.exhaustive);
  EXPECT_EQ(a.run.exhaustive->dump(), b.run.exhaustive->dump());
}

TEST_F(OrderRunCache, ExhaustiveSearchAlsoUsesTheDeformations) {
  const fs::path file = order("x", exhaustive);
  const cli::OrderRunOutcome cold = run(file, &store_);
  EXPECT_GT(cold.deformations.stored, 0u);
  EXPECT_EQ(store_.stats().grasp_evaluations, 0u);  // the exhaustive search stores no evaluation
  const cli::OrderRunOutcome warm = run(file, &store_);
  EXPECT_EQ(warm.deformations.computed, 0u);
  expect_same_result(cold, warm);
}

TEST_F(OrderRunCache, ACertifiedResultIsAnsweredFromTheCacheForTheSameContextOnly) {
  const cli::OrderRunOutcome cold = run(order("x", exhaustive), &store_);
  ASSERT_TRUE(cold.run.certified);
  EXPECT_FALSE(cold.certified_from_cache);
  EXPECT_EQ(store_.stats().certified_results, 1u);
  // The same order again, and another order of the same context (other id and seed).
  const cli::OrderRunOutcome again = run(order("x", exhaustive), &store_);
  const cli::OrderRunOutcome other_id = run(order("y", [](std::string& t) {
    exhaustive(t);
    replace_once(t, "export: [", "# another order, same context\nexport: [");
  }), &store_);
  for (const auto* warm : {&again, &other_id}) {
    EXPECT_TRUE(warm->certified_from_cache);
    expect_same_certified_result(cold, *warm);
  }
  const cli::OrderRunOutcome off = run(order("x", exhaustive), nullptr);
  EXPECT_FALSE(off.certified_from_cache);
  expect_same_certified_result(cold, off);
  // Another safety distance is another context: searched again, and stored beside the first.
  const cli::OrderRunOutcome changed = run(order("z", [](std::string& t) {
    exhaustive(t);
    replace_once(t, "safety_distance_mm: 10", "safety_distance_mm: 14");
  }), &store_);
  EXPECT_FALSE(changed.certified_from_cache);
  EXPECT_NE(changed.context_key, cold.context_key);
  EXPECT_EQ(store_.stats().certified_results, 2u);
  EXPECT_EQ(store_.counters().put_conflicts, 0u);
}

TEST_F(OrderRunCache, ADamagedCertifiedRecordIsSearchedAgain) {
  const cli::OrderRunOutcome cold = run(order("x", exhaustive), nullptr);
  auto damaged = cache::MemoStore::open(":memory:");
  damaged.put(cache::RecordKind::certified_result, cold.context_key, 2 * (optimise::kExhaustiveVersion + 1),
              "pipegrasp.certified/2\n{\"best\": 1}");
  const cli::OrderRunOutcome again = run(order("x", exhaustive), &damaged);
  EXPECT_FALSE(again.certified_from_cache);
  expect_same_certified_result(cold, again);
}

}  // namespace

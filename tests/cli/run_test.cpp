// `run` and `evaluate` end to end on a coarse copy of the paper's Pipe1 order: result.json
// follows its schema, is deterministic, and does not depend on the number of threads.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "core/document.hpp"

namespace {

namespace fs = std::filesystem;

using pipegrasp::cli_test::read_file;

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

class Run : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() /
            ("pipegrasp-run-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    pipegrasp::cli_test::copy_robots_and_cells(work_ / "jobs");
    std::ofstream(work_ / "jobs" / "coarse.yaml") << pipegrasp::cli_test::coarse_pipe1_order();
  }
  void TearDown() override { fs::remove_all(work_); }

  int pipegrasp(const std::string& args, std::string* out = nullptr) {
    const int status = pipegrasp::cli_test::run_pipegrasp(work_, args, 120);
    if (out) *out = read_file(work_ / "stdout.txt");
    return status;
  }

  nlohmann::json result(const std::string& out_dir) {
    const fs::path file = work_ / out_dir / "pipe1-fiab" / "result.json";
    const std::string text = read_file(file);
    // The document follows schemas/result.schema.yaml (JSON is YAML).
    const pipegrasp::Document doc = pipegrasp::Document::parse_unchecked(text, file.string());
    EXPECT_NO_THROW(pipegrasp::check_against_schema(pipegrasp::root_field(doc), "result"));
    nlohmann::json json = nlohmann::json::parse(text);
    json.erase("seconds");
    json.erase("cache_hits");  // the second and later runs reuse the first run's cache
    json.erase("bounded");     // and so need fewer cutoffs
    return json;
  }

  fs::path work_;
};

TEST_F(Run, BeesIsDeterministicAndIndependentOfThreads) {
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out a --threads 1"), 0) << read_file(work_ / "stderr.txt");
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out b --threads 2"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out c --threads 2"), 0);
  const nlohmann::json a = result("a");
  EXPECT_EQ(a, result("b"));
  EXPECT_EQ(a, result("c"));
  EXPECT_EQ(a["algorithm"], "bees");
  EXPECT_EQ(a["strategy"], "str3");
  EXPECT_EQ(a["iterations"], 4);
  EXPECT_EQ(a["trace"].size(), 4u);
  EXPECT_LE(a["evaluations"].get<int>(), 4 * 34);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out d --seed 2 --threads 2"), 0);
  EXPECT_NE(a["trace"], result("d")["trace"]);
}

// Str4 through `run`: its bounds come from the run's evaluation threads, and the run is the same
// on one thread or two, warm cache or cold.
TEST_F(Run, BeesStr4IsDeterministicAndIndependentOfThreads) {
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --strategy str4 --out a --threads 1"), 0) << read_file(work_ / "stderr.txt");
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --strategy str4 --out b --threads 2"), 0);
  const nlohmann::json a = result("a");
  EXPECT_EQ(a, result("b"));
  EXPECT_EQ(a["strategy"], "str4");
  EXPECT_EQ(a["status"], "best_found");
  EXPECT_LE(a["evaluations"].get<int>(), 4 * 34);
}

TEST_F(Run, ExhaustiveCertifiesTheBestOfTheGrid) {
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --algo exhaustive --out x --survey"), 0) << read_file(work_ / "stderr.txt");
  const nlohmann::json x = result("x");
  EXPECT_TRUE(x["certified"].get<bool>());
  EXPECT_EQ(x["status"], "certified_optimum");
  const double optimum = x["cost"]["total"].get<double>();
  // No metaheuristic run may beat it, and `evaluate` reproduces it.
  for (const char* algo : {"bees", "ga", "pso"}) {
    ASSERT_EQ(pipegrasp(std::string("run jobs/coarse.yaml --algo ") + algo + " --out " + algo), 0);
    const nlohmann::json r = result(algo);
    EXPECT_NE(r["status"], "certified_optimum") << algo;  // a metaheuristic certifies nothing
    if (r["status"] == "best_found") {
      EXPECT_GE(r["cost"]["total"].get<double>(), optimum) << algo;
    }
  }
  std::string out;
  ASSERT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp " + x["grasp"]["label"].get<std::string>(), &out), 0);
  EXPECT_EQ(nlohmann::json::parse(out)["cost"]["total"].get<double>(), optimum);
  const auto& survey = x["exhaustive"];
  EXPECT_GT(survey["feasible"].get<int>(), 0);
  EXPECT_GE(survey["near_optimal"].size(), 1u);
}

TEST_F(Run, ParetoFrontIsWrittenAndPlottedTheSameForAnyThreads) {
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --algo exhaustive --pareto --out p1 --threads 1"), 0)
      << read_file(work_ / "stderr.txt");
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --algo exhaustive --pareto --out p3 --threads 3 --cache off"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --algo exhaustive --out x"), 0);
  const nlohmann::json p = result("p1");
  EXPECT_EQ(p, result("p3"));
  const nlohmann::json x = result("x");
  EXPECT_FALSE(x.contains("pareto"));
  EXPECT_NE(p["input_hash"], x["input_hash"]);  // a result without the front is not one with it
  nlohmann::json without = p;
  without.erase("pareto");
  without.erase("input_hash");
  nlohmann::json plain = x;
  plain.erase("input_hash");
  EXPECT_EQ(without, plain);  // the front changes nothing else

  const nlohmann::json& pareto = p["pareto"];
  const auto& front = pareto["front"];
  ASSERT_GE(front.size(), 2u);
  EXPECT_EQ(pareto["front_size"], front.size());
  EXPECT_EQ(pareto["evaluated"].get<int>() + pareto["skipped"].get<int>(), pareto["reachable"].get<int>());
  EXPECT_EQ(pareto["reachable"], p["exhaustive"]["reachable"]);
  for (std::size_t i = 1; i < front.size(); ++i) EXPECT_LE(front[i - 1]["total"], front[i]["total"]);
  // A point's objectives are its evaluation's: the path chosen for the weighted sum.
  std::string out;
  const nlohmann::json& point = front.back();
  ASSERT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp " + point["grasp"].get<std::string>(), &out), 0);
  const nlohmann::json evaluated = nlohmann::json::parse(out)["cost"];
  for (const char* key : {"total", "joint_motion", "deformation_mm", "manipulability"}) {
    EXPECT_EQ(evaluated[key], point[key]) << key;
  }
  // The weighted optimum is on the front or dominated by a point of it.
  ASSERT_TRUE(pareto.contains("optimum_on_front"));
  EXPECT_NE(pareto["optimum_on_front"].get<bool>(), pareto.contains("optimum_dominated_by"));

  const std::string report = read_file(work_ / "p1" / "pipe1-fiab" / "report.html");
  for (const char* id : {"plot-pareto-joint_motion-deformation", "plot-pareto-joint_motion-manipulability",
                         "plot-pareto-deformation-manipulability"}) {
    EXPECT_NE(report.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  for (const char* label : {"O1 (rad²)", "O2 (mm)", "O3 (rad/m)"}) EXPECT_NE(report.find(label), std::string::npos) << label;
  EXPECT_EQ(count(report, "class=\"optimum\""), 3u);
  EXPECT_EQ(count(report, "class=\"front\""), 3 * front.size());

  EXPECT_EQ(pipegrasp("run jobs/coarse.yaml --algo bees --pareto --out b"), 2);
  EXPECT_NE(read_file(work_ / "stderr.txt").find("--pareto: the Pareto front is found by the exhaustive search"),
            std::string::npos);
}

TEST_F(Run, AnOrderWithoutFeasibleGraspIsAnAnswer) {
  std::string order = read_file(work_ / "jobs" / "coarse.yaml");
  // The last pose far outside the container: never reachable.
  const auto last = order.rfind("  - {position_mm: [");
  order.replace(last, order.find('\n', last) - last, "  - {position_mm: [9000, 9000, 600], rpy_deg: [0, 0, 0]}");
  std::ofstream(work_ / "jobs" / "coarse.yaml") << order;
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out n"), 0) << read_file(work_ / "stderr.txt");
  const nlohmann::json n = result("n");
  EXPECT_EQ(n["status"], "infeasible");
  EXPECT_GE(n["constraint_cost"].get<int>(), 2);
  EXPECT_EQ(n["waypoints"].back()["status"], "unreachable");
  EXPECT_TRUE(n["cost"]["total"].is_null());

  // What blocks it: every grasp the search evaluated, the last waypoint for each of them.
  const nlohmann::json& b = n["blocking"];
  EXPECT_EQ(b["grasps"], n["evaluations"]);
  EXPECT_EQ(b["infeasible"], b["grasps"]);
  EXPECT_EQ(b["waypoints"].size(), n["waypoints"].size());
  EXPECT_EQ(b["waypoints"].back()["unreachable"], b["grasps"]);
  EXPECT_EQ(b["waypoints"].back()["unreachable_share"], 1.0);
  std::uint64_t colliding = 0, pair_waypoints = 0;
  for (const auto& w : b["waypoints"]) colliding += w["colliding"].get<std::uint64_t>();
  for (const auto& p : b["pairs"]) pair_waypoints += p["waypoints"].get<std::uint64_t>();
  EXPECT_LE(pair_waypoints, colliding);
  if (b["pairs_total"].get<std::size_t>() <= b["pairs"].size()) {
    EXPECT_EQ(pair_waypoints, colliding);  // every colliding waypoint has its pair
  }
  EXPECT_EQ(b["nearest_miss"]["grasp"], n["grasp"]["label"]);
  EXPECT_EQ(b["nearest_miss"]["constraint_cost"], n["constraint_cost"]);
  bool far = false;
  for (const auto& v : b["nearest_miss"]["violations"]) {
    if (v["kind"] == "unreachable" && v["waypoint"] == n["waypoints"].size() - 1) {
      // The pose is about 8.7 m from the robot: far beyond an IRB 2400's 1.55 m.
      far = v["reach"]["beyond_reach_mm"].get<double>() > 5000;
    }
  }
  EXPECT_TRUE(far) << b["nearest_miss"].dump();
  EXPECT_EQ(n["waypoints"].back()["reach"], b["nearest_miss"]["violations"].back()["reach"]);
  EXPECT_NE(read_file(work_ / "n" / "pipe1-fiab" / "report.html").find("What blocks the order"), std::string::npos);
  // The same for any thread count, with a cold or a warm cache.
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out t1 --threads 1 --cache off"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out cold --threads 2 --cache c.sqlite"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out warm --threads 2 --cache c.sqlite"), 0);
  EXPECT_EQ(result("t1")["blocking"], b);
  EXPECT_EQ(result("cold")["blocking"], b);
  EXPECT_EQ(result("warm")["blocking"], b);

  // The exhaustive search evaluates the whole grid: every grasp counts, also from the cache.
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out x1 --algo exhaustive --cache e.sqlite"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out x2 --algo exhaustive --cache e.sqlite --threads 1"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out x3 --algo exhaustive --cache off --threads 2"), 0);
  const nlohmann::json x = result("x1");
  EXPECT_EQ(x["blocking"]["grasps"], x["exhaustive"]["grid_size"]);
  EXPECT_EQ(x["blocking"]["waypoints"].back()["unreachable_share"], 1.0);
  EXPECT_EQ(x["blocking"]["nearest_miss"]["grasp"], x["grasp"]["label"]);
  EXPECT_EQ(result("x2")["blocking"], x["blocking"]);
  EXPECT_EQ(result("x3")["blocking"], x["blocking"]);
}

TEST_F(Run, SurveySaysWhatBlocksAFeasibleOrderAndChangesNothingElse) {
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out plain --cache off"), 0) << read_file(work_ / "stderr.txt");
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out survey --survey --cache off --threads 1"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out survey2 --survey --cache s.sqlite --threads 2"), 0);
  ASSERT_EQ(pipegrasp("run jobs/coarse.yaml --out survey3 --survey --cache s.sqlite --threads 2"), 0);
  nlohmann::json plain = result("plain"), survey = result("survey");
  EXPECT_FALSE(plain.contains("blocking"));
  ASSERT_TRUE(survey.contains("blocking"));
  EXPECT_EQ(survey["status"], "best_found");
  const nlohmann::json& b = survey["blocking"];
  EXPECT_EQ(b["grasps"], survey["evaluations"]);  // every grasp evaluated in full
  EXPECT_LT(b["infeasible"].get<int>(), b["grasps"].get<int>());
  EXPECT_FALSE(b["nearest_miss"].is_null());
  EXPECT_GT(b["nearest_miss"]["violations"].size(), 0u);
  EXPECT_EQ(result("survey2")["blocking"], b);
  EXPECT_EQ(result("survey3")["blocking"], b);
  survey.erase("blocking");
  EXPECT_EQ(survey, plain);
}

TEST_F(Run, BadGraspLabelsAreBadInput) {
  EXPECT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp S9:0:0:0"), 2);
  EXPECT_NE(read_file(work_ / "stderr.txt").find("--grasp: no section 'S9' in the pipe"), std::string::npos);
  EXPECT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp S1:13:0:0"), 2);
  EXPECT_NE(read_file(work_ / "stderr.txt").find("len 13 mm is not on the grid"), std::string::npos);
  EXPECT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp S1:0:0:90"), 2);
  EXPECT_EQ(pipegrasp("evaluate jobs/coarse.yaml --grasp nonsense"), 2);
}

}  // namespace

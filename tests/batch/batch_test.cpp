// `pipegrasp run --cache` and `pipegrasp batch` end to end on small, coarse orders in a temporary
// jobs/ tree: cache reuse and invalidation per input, resuming, kill -9, concurrent processes on
// one cache, shards + merge, and exit statuses.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cache/memo_store.hpp"
#include "coarse_jobs.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

using pipegrasp::batch_test::read_file;
using pipegrasp::batch_test::replace_once;

using pipegrasp::batch_test::without_volatile;

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("pipegrasp-batch-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    fs::create_directories(work_ / "jobs");
    base_ = pipegrasp::batch_test::coarse_jobs(work_ / "jobs");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(work_);
  }

  // A coarse Pipe1 order with another id (and optionally seed) in jobs/<dir>/<name>.yaml.
  void order(const std::string& dir, const std::string& id, int seed = 1,
             const std::function<void(std::string&)>& edit = {}) {
    std::string text = base_;
    replace_once(text, "id: pipe1-fiab", "id: " + id);
    replace_once(text, "seed: 1,", "seed: " + std::to_string(seed) + ",");
    if (edit) edit(text);
    write(work_ / "jobs" / dir / (id + ".yaml"), text);
  }

  int pipegrasp(const std::string& args, const std::string& tag = "cmd") {
    const std::string command = "cd '" + work_.string() + "' && timeout " +
                                std::to_string(pipegrasp::cli_test::scaled_timeout(120)) + " '" + PIPEGRASP_BINARY_DIR +
                                "/pipegrasp' " + args + " >'" + tag + ".stdout' 2>'" + tag + ".stderr'";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  std::string stderr_of(const std::string& tag = "cmd") { return read_file(work_ / (tag + ".stderr")); }
  json load(const fs::path& relative) { return json::parse(read_file(work_ / relative)); }

  fs::path work_;
  std::string base_;
};

// --- run --cache ---------------------------------------------------------------------------

TEST_F(Batch, RerunHitsTheCacheForEveryGraspAndGivesTheSameResult) {
  order("a", "p");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out cold"), 0) << stderr_of();
  std::vector<pipegrasp::cache::Record> after_cold;
  {
    auto store = pipegrasp::cache::MemoStore::open(work_ / "c.sqlite");
    after_cold = store.dump();
  }
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out warm"), 0) << stderr_of();
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache off --out off"), 0) << stderr_of();
  const json cold = load("cold/p/result.json"), warm = load("warm/p/result.json"), off = load("off/p/result.json");
  EXPECT_EQ(cold["cache_hits"], 0);
  EXPECT_GT(warm["evaluations"].get<int>(), 0);
  // The warm run takes every exact score from the cache (it adds no record, below) and
  // settles the rest by their cutoffs again.
  EXPECT_GT(warm["cache_hits"].get<int>(), 0);
  EXPECT_GE(warm["cache_hits"].get<int>() + warm["bounded"].get<int>(), warm["evaluations"].get<int>());
  EXPECT_EQ(off["cache_hits"], 0);
  EXPECT_EQ(without_volatile(cold), without_volatile(warm));
  EXPECT_EQ(without_volatile(cold), without_volatile(off));
  // Both kinds were stored by the cold run, and the warm one found everything it needed: it
  // added no record of either kind.
  const auto count = [](const std::vector<pipegrasp::cache::Record>& records, pipegrasp::cache::RecordKind kind) {
    return std::count_if(records.begin(), records.end(), [&](const auto& r) { return r.kind == kind; });
  };
  EXPECT_GT(count(after_cold, pipegrasp::cache::RecordKind::grasp_evaluation), 0);
  EXPECT_GT(count(after_cold, pipegrasp::cache::RecordKind::deformation), 0);
  auto store = pipegrasp::cache::MemoStore::open(work_ / "c.sqlite");
  EXPECT_EQ(store.dump(), after_cold);
  // `cache stats` counts them.
  ASSERT_EQ(pipegrasp("cache stats --cache c.sqlite", "stats"), 0) << stderr_of("stats");
  const json stats = json::parse(read_file(work_ / "stats.stdout"));
  EXPECT_EQ(stats["records"]["grasp_evaluation"], count(after_cold, pipegrasp::cache::RecordKind::grasp_evaluation));
  EXPECT_EQ(stats["records"]["deformation"], count(after_cold, pipegrasp::cache::RecordKind::deformation));
  EXPECT_EQ(stats["contexts"], 2);  // one grasp context, one deformation context
}

// result.json's text without its one timing line.
std::string without_seconds(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.find("\"seconds\":") == std::string::npos) out += line + "\n";
  }
  return out;
}

TEST_F(Batch, ACertifiedRerunWritesTheSameResultFromTheCache) {
  order("e", "x");
  ASSERT_EQ(pipegrasp("run jobs/e/x.yaml --algo exhaustive --cache c.sqlite --out cold", "cold"), 0) << stderr_of("cold");
  ASSERT_EQ(pipegrasp("run jobs/e/x.yaml --algo exhaustive --cache c.sqlite --out warm", "warm"), 0) << stderr_of("warm");
  ASSERT_EQ(pipegrasp("run jobs/e/x.yaml --algo exhaustive --cache off --out off", "off"), 0) << stderr_of("off");
  EXPECT_EQ(read_file(work_ / "cold.stdout").find("from the cache"), std::string::npos);
  EXPECT_NE(read_file(work_ / "warm.stdout").find("(certified result from the cache)"), std::string::npos);
  const std::string cold = without_seconds(read_file(work_ / "cold/x/result.json"));
  EXPECT_NE(cold.find("\"certified\": true"), std::string::npos);
  EXPECT_EQ(without_seconds(read_file(work_ / "warm/x/result.json")), cold);
  EXPECT_EQ(without_seconds(read_file(work_ / "off/x/result.json")), cold);
}

TEST_F(Batch, CacheShowPrintsTheStoredEvaluationAndDeformationOfAGrasp) {
  order("a", "p");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out o"), 0) << stderr_of();
  const json result = load("o/p/result.json");
  const std::string label = result["grasp"]["label"];
  ASSERT_EQ(pipegrasp("cache show jobs/a/p.yaml --grasp " + label + " --cache c.sqlite", "show"), 0)
      << stderr_of("show");
  const json shown = json::parse(read_file(work_ / "show.stdout"));
  const json& evaluation = shown["grasp_evaluation"];
  ASSERT_EQ(evaluation["stored"], true);
  EXPECT_EQ(evaluation["constraint_cost"], 0);
  EXPECT_EQ(evaluation["total"], result["cost"]["total"]);
  EXPECT_EQ(evaluation["path_rad"].size(), result["waypoints"].size());
  EXPECT_EQ(evaluation["waypoints"], json(std::vector<std::string>(result["waypoints"].size(), "ok")));
  const json& deformation = shown["deformation"];
  ASSERT_EQ(deformation["stored"], true);
  EXPECT_EQ(deformation["o2_mm"], evaluation["deformation_mm"]);
  EXPECT_EQ(deformation["max_deform_mm"].size(), result["waypoints"].size());
  // The same grasp under --single-ik was never evaluated; a grasp off the grid is bad input.
  ASSERT_EQ(pipegrasp("cache show jobs/a/p.yaml --grasp " + label + " --single-ik --cache c.sqlite", "show"), 0);
  EXPECT_EQ(json::parse(read_file(work_ / "show.stdout"))["grasp_evaluation"]["stored"], false);
  EXPECT_EQ(pipegrasp("cache show jobs/a/p.yaml --grasp S1:1:0:0 --cache c.sqlite", "show"), 2);
}

TEST_F(Batch, AnOrderOnAnotherRobotReusesTheDeformationsOnly) {
  order("a", "p");
  order("a", "k", 1, [](std::string& t) {
    replace_once(t, "robot: ../robots/abb_irb2400_10.yaml", "robot: ../robots/kuka_kr6_r700_sixx.yaml");
    replace_once(t, "export: [rapid, csv, report]", "export: [krl, csv, report]");
  });
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out o"), 0) << stderr_of();
  ASSERT_EQ(pipegrasp("run jobs/a/k.yaml --cache c.sqlite --out o"), 0) << stderr_of();
  ASSERT_EQ(pipegrasp("run jobs/a/k.yaml --cache off --out off"), 0) << stderr_of();
  EXPECT_EQ(load("o/k/result.json")["cache_hits"], 0);
  EXPECT_EQ(without_volatile(load("o/k/result.json")), without_volatile(load("off/k/result.json")));
  auto store = pipegrasp::cache::MemoStore::open(work_ / "c.sqlite");
  std::set<std::string> grasp_contexts, deformation_contexts;
  for (const auto& r : store.dump()) {
    auto& contexts = r.kind == pipegrasp::cache::RecordKind::grasp_evaluation ? grasp_contexts : deformation_contexts;
    contexts.insert(r.context);
  }
  EXPECT_EQ(grasp_contexts.size(), 2u);
  EXPECT_EQ(deformation_contexts.size(), 1u);
}

TEST_F(Batch, EveryInputOfTheEvaluationChangesTheKeyAndNothingElseDoes) {
  order("a", "p");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out o"), 0) << stderr_of();
  const int evaluations = load("o/p/result.json")["evaluations"];
  struct Change {
    std::string name;
    std::function<void(std::string&)> edit;
    std::string extra_args;
    bool same_key;
  };
  auto field = [](std::string from, std::string to) {
    return [from, to](std::string& text) { replace_once(text, from, to); };
  };
  const std::vector<Change> changes = {
      {"pipe geometry", field("{id: N7, xyz_mm: [200, -200, 250]}", "{id: N7, xyz_mm: [200, -200, 251]}"), "", false},
      {"material", field("density_kg_m3: 8960", "density_kg_m3: 8961"), "", false},
      {"trajectory pose", field("[1200, -650, 746]", "[1200, -650, 747]"), "", false},
      {"safety distance", field("safety_distance_mm: 10", "safety_distance_mm: 11"), "", false},
      {"resolution", field("max_joint_step_deg: 1}", "max_joint_step_deg: 2}"), "", false},
      {"fea element", field("max_element_mm: 25", "max_element_mm: 20"), "", false},
      {"weights", field("ahp: [[1, 6, 2], [\"1/6\", 1, \"1/4\"], [\"1/2\", 4, 1]]", "ahp: [[1, 5, 2], [\"1/5\", 1, \"1/4\"], [\"1/2\", 4, 1]]"), "", false},
      {"grid step", field("len_step_mm: 25", "len_step_mm: 20"), "", false},
      {"approach distance", field("approach: {checked: false}", "approach: {distance_mm: 110, checked: false}"), "", false},
      {"approach checked", field("approach: {checked: false}", "approach: {checked: true}"), "", false},
      {"single-ik", {}, " --single-ik", false},
      {"id only", {}, "", true},
      {"seed", field("seed: 1,", "seed: 5,"), "", true},
      {"optimiser", field("strategy: str3", "strategy: str1"), "", true},
      {"export and comments", [](std::string& t) { replace_once(t, "export: [rapid, csv, report]", "export: [csv]"); t = "# another comment\n" + t; }, "", true},
  };
  auto grasp_records = [&] {
    return pipegrasp::cache::MemoStore::open(work_ / "c.sqlite").stats().grasp_evaluations;
  };
  int n = 0;
  for (const Change& change : changes) {
    const std::string id = "q" + std::to_string(n++);
    order("a", id, 1, change.edit);
    const std::uint64_t records_before = grasp_records();
    ASSERT_EQ(pipegrasp("run jobs/a/" + id + ".yaml --cache c.sqlite --out o" + change.extra_args), 0)
        << change.name << ": " << stderr_of();
    const json result = load("o/" + id + "/result.json");
    if (change.same_key) {
      EXPECT_GT(result["cache_hits"].get<int>(), 0) << change.name;
      if (change.name == "id only") {
        // The same run again: every exact score comes from the cache, the rest are bounded.
        EXPECT_EQ(grasp_records(), records_before);
        EXPECT_GE(result["cache_hits"].get<int>() + result["bounded"].get<int>(), evaluations);
      }
    } else {
      EXPECT_EQ(result["cache_hits"], 0) << change.name;
    }
  }
  // Files referenced by the order: their contents count, even a comment.
  const std::string urdf = "jobs/robots/urdf/abb_irb2400.urdf";
  write(work_ / urdf, read_file(work_ / urdf) + "<!-- edited -->\n");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out u"), 0) << stderr_of();
  EXPECT_EQ(load("u/p/result.json")["cache_hits"], 0) << "URDF contents";
  write(work_ / "jobs/cells/fiab.yaml", read_file(work_ / "jobs/cells/fiab.yaml") + "# edited\n");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out v"), 0) << stderr_of();
  EXPECT_EQ(load("v/p/result.json")["cache_hits"], 0) << "cell contents";
  write(work_ / "jobs/robots/abb_irb2400_10.yaml", read_file(work_ / "jobs/robots/abb_irb2400_10.yaml") + "# edited\n");
  ASSERT_EQ(pipegrasp("run jobs/a/p.yaml --cache c.sqlite --out w"), 0) << stderr_of();
  EXPECT_EQ(load("w/p/result.json")["cache_hits"], 0) << "robot file contents";
}

// --- batch ---------------------------------------------------------------------------------

TEST_F(Batch, ExitStatusesAndSummaryRows) {
  order("ok", "good");
  order("bad", "good");
  write(work_ / "jobs/bad/broken.yaml", "id: broken\n");
  write(work_ / "jobs/bad/robots/not-an-order.yaml", "anything: 1\n");  // skipped directory
  ASSERT_EQ(pipegrasp("batch jobs/ok --out out-ok --cache c.sqlite"), 0) << stderr_of();
  ASSERT_EQ(pipegrasp("batch jobs/bad --out out-bad --cache c.sqlite"), 2) << stderr_of();
  const json summary = load("out-bad/summary.json");
  ASSERT_EQ(summary["rows"].size(), 2u);
  EXPECT_EQ(summary["exit_status"], 2);
  EXPECT_EQ(summary["rows"][0]["file"], "broken.yaml");
  EXPECT_EQ(summary["rows"][0]["status"], "invalid");
  EXPECT_NE(summary["rows"][0]["error"].get<std::string>().find("broken.yaml:"), std::string::npos);
  EXPECT_EQ(summary["rows"][1]["status"], "ok");
  EXPECT_TRUE(fs::exists(work_ / "out-bad/good/result.json"));
  EXPECT_TRUE(fs::exists(work_ / "out-bad/summary.md"));
  // summary.html links the reports the orders asked for (export: [..., report]).
  EXPECT_TRUE(fs::exists(work_ / "out-bad/good/report.html"));
  const std::string html = read_file(work_ / "out-bad/summary.html");
  EXPECT_NE(html.find("<a href=\"good/report.html\">good</a>"), std::string::npos) << html;
  EXPECT_NE(html.find("broken.yaml"), std::string::npos);
  // An internal failure (here: the result's directory is taken by a file) is status 1 and
  // does not stop the other orders.
  order("fail", "blocked");
  order("fail", "fine");
  write(work_ / "out-fail/blocked", "not a directory");
  ASSERT_EQ(pipegrasp("batch jobs/fail --out out-fail --cache c.sqlite"), 1) << stderr_of();
  const json failed = load("out-fail/summary.json");
  EXPECT_EQ(failed["rows"][0]["status"], "error");
  EXPECT_EQ(failed["rows"][1]["status"], "ok");
  // Bad options are bad input.
  EXPECT_EQ(pipegrasp("batch jobs/ok --out x --shard 0/2"), 2);
  EXPECT_EQ(pipegrasp("batch jobs/ok --out x --shard 3/2"), 2);
  EXPECT_EQ(pipegrasp("batch jobs/ok --out x --shard 1-2"), 2);
  EXPECT_EQ(pipegrasp("batch jobs/missing --out x"), 2);
}

TEST_F(Batch, RerunSkipsUnchangedOrdersAndRedoesChangedOnes) {
  order("b", "one");
  order("b", "two", 2);
  ASSERT_EQ(pipegrasp("batch jobs/b --out out --cache c.sqlite --jobs 2"), 0) << stderr_of();
  const json first = load("out/summary.json");
  const std::string one = read_file(work_ / "out/one/result.json");
  ASSERT_EQ(pipegrasp("batch jobs/b --out out --cache c.sqlite"), 0) << stderr_of();
  const json second = load("out/summary.json");
  EXPECT_EQ(second["counts"]["skipped"], 2);
  EXPECT_EQ(without_volatile(first), without_volatile(second));
  EXPECT_EQ(read_file(work_ / "out/one/result.json"), one);
  order("b", "two", 3);
  ASSERT_EQ(pipegrasp("batch jobs/b --out out --cache c.sqlite"), 0) << stderr_of();
  const json third = load("out/summary.json");
  EXPECT_TRUE(third["rows"][0]["skipped"].get<bool>());
  EXPECT_FALSE(third["rows"][1]["skipped"].get<bool>());
  // Results do not depend on --jobs.
  ASSERT_EQ(pipegrasp("batch jobs/b --out out1 --cache off --jobs 1"), 0) << stderr_of();
  ASSERT_EQ(pipegrasp("batch jobs/b --out out2 --cache off --jobs 2"), 0) << stderr_of();
  EXPECT_EQ(without_volatile(load("out1/summary.json"))["rows"], without_volatile(load("out2/summary.json"))["rows"]);
}

TEST_F(Batch, KilledBatchesResumeToTheSameSummaryAndLeaveAGoodCache) {
  for (const char* id : {"k1", "k2", "k3"}) order("k", id, id[1] - '0');
  ASSERT_EQ(pipegrasp("batch jobs/k --out ref --cache ref.sqlite"), 0) << stderr_of();
  const json reference = without_volatile(load("ref/summary.json"));
  const double seconds = load("ref/summary.json")["seconds"];
  std::mt19937 random(20240607);
  std::uniform_real_distribution<double> when(0.02, std::max(0.1, seconds));
  for (int round = 0; round < 10; ++round) {
    const std::string out = "kill" + std::to_string(round), cache = out + ".sqlite";
    const double delay = when(random);
    const std::string command = "cd '" + work_.string() + "' && timeout -s KILL " + std::to_string(delay) + " '" +
                                PIPEGRASP_BINARY_DIR + "/pipegrasp' batch jobs/k --out " + out + " --cache " + cache +
                                " >/dev/null 2>&1";
    (void)std::system(command.c_str());
    if (fs::exists(work_ / cache)) {
      auto store = pipegrasp::cache::MemoStore::open(work_ / cache);
      EXPECT_TRUE(store.warnings().empty()) << round;
      EXPECT_TRUE(store.verify().ok) << round;
    }
    ASSERT_EQ(pipegrasp("batch jobs/k --out " + out + " --cache " + cache), 0) << stderr_of();
    EXPECT_EQ(without_volatile(load(out + "/summary.json")), reference) << "killed after " << delay << " s";
    auto store = pipegrasp::cache::MemoStore::open(work_ / cache);
    EXPECT_TRUE(store.verify().ok);
  }
}

TEST_F(Batch, ConcurrentBatchesOnOneCacheAgree) {
  for (const char* id : {"c1", "c2", "c3"}) order("c", id, id[1] - '0');
  const std::string binary = std::string(PIPEGRASP_BINARY_DIR) + "/pipegrasp";
  std::string script = "cd '" + work_.string() + "' && (";
  for (int p = 0; p < 3; ++p) {
    script += "('" + binary + "' batch jobs/c --out out" + std::to_string(p) +
              " --cache shared.sqlite --threads 1 >/dev/null 2>err" + std::to_string(p) + "; echo $? >rc" +
              std::to_string(p) + ") & ";
  }
  script += "wait)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  for (int p = 0; p < 3; ++p) {
    const std::string n = std::to_string(p);
    EXPECT_EQ(read_file(work_ / ("rc" + n)), "0\n") << read_file(work_ / ("err" + n));
    EXPECT_EQ(without_volatile(load("out" + n + "/summary.json")), without_volatile(load("out0/summary.json")));
    for (const char* id : {"c1", "c2", "c3"}) {
      EXPECT_EQ(without_volatile(load("out" + n + "/" + id + "/result.json")),
                without_volatile(load(std::string("out0/") + id + "/result.json")));
    }
  }
  auto store = pipegrasp::cache::MemoStore::open(work_ / "shared.sqlite");
  EXPECT_TRUE(store.verify().ok);
  EXPECT_EQ(store.counters().put_conflicts, 0u);
}

TEST_F(Batch, ShardsPlusMergeEqualOneProcess) {
  // Two orders share a context (same pipe, other seed), so the single process reuses entries.
  for (const char* id : {"s1", "s2", "s3", "s4"}) order("s", id, id[1] - '0');
  order("s", "s5", 1, [](std::string& t) { replace_once(t, "safety_distance_mm: 10", "safety_distance_mm: 12"); });
  ASSERT_EQ(pipegrasp("batch jobs/s --out single --cache single.sqlite"), 0) << stderr_of();
  json rows = json::array();
  for (int k = 1; k <= 3; ++k) {
    const std::string shard = std::to_string(k);
    ASSERT_EQ(pipegrasp("batch jobs/s --out shard" + shard + " --cache cache/shard-" + shard + ".sqlite --shard " +
                        shard + "/3"),
              0)
        << stderr_of();
    const json summary = load("shard" + shard + "/summary.json");
    for (const auto& row : summary["rows"]) rows.push_back(row);
    ASSERT_EQ(pipegrasp("cache --cache merged.sqlite merge cache/shard-" + shard + ".sqlite"), 0) << stderr_of();
  }
  std::sort(rows.begin(), rows.end(), [](const json& a, const json& b) { return a["file"] < b["file"]; });
  const json single_summary = load("single/summary.json");
  EXPECT_EQ(without_volatile(rows), without_volatile(single_summary["rows"]));
  // `combine` makes the shards' summaries one: the single process's rows in its order, each
  // pointing at its shard's results.
  ASSERT_EQ(pipegrasp("combine shard1 shard2 shard3 --out ."), 0) << stderr_of();
  json combined = load("summary.json");
  EXPECT_EQ(combined["shard"], "1-3/3");
  EXPECT_EQ(combined["counts"], single_summary["counts"]);
  for (std::size_t i = 0; i < combined["rows"].size(); ++i) {
    EXPECT_EQ(combined["rows"][i]["results_dir"], "shard" + std::to_string(i % 3 + 1));
    combined["rows"][i].erase("results_dir");
  }
  EXPECT_EQ(without_volatile(combined["rows"]), without_volatile(single_summary["rows"]));
  EXPECT_NE(read_file(work_ / "summary.html").find("<a href=\"shard2/s2/report.html\">s2</a>"), std::string::npos);
  // Shards out of order are bad input and nothing is written; a shard without a summary (a
  // task that died) is status 1, its orders missing.
  fs::remove(work_ / "summary.json");
  EXPECT_EQ(pipegrasp("combine shard2 shard1 shard3 --out ."), 2);
  EXPECT_FALSE(fs::exists(work_ / "summary.json"));
  fs::remove(work_ / "shard3/summary.json");
  EXPECT_EQ(pipegrasp("combine shard1 shard2 shard3 --out ."), 1);
  EXPECT_EQ(load("summary.json")["rows"].size(), single_summary["rows"].size() - 1);
  EXPECT_NE(load("summary.json")["outcome"].get<std::string>().find("shard 3/3"), std::string::npos);
  auto merged = pipegrasp::cache::MemoStore::open(work_ / "merged.sqlite");
  auto single = pipegrasp::cache::MemoStore::open(work_ / "single.sqlite");
  const auto merged_records = merged.dump();
  EXPECT_GT(merged_records.size(), 0u);
  EXPECT_EQ(merged_records, single.dump());
}

// jobs/slurm/nightly.sbatch --submit --wait on the shipped nightly batch, as on a cluster: the
// array and merge jobs' ids and logs, the batch's exit status (2: its invalid order), one
// combined summary equal to a single process's, the shard caches merged away and no lock file.
TEST_F(Batch, SlurmNightlyActsAsOneBatch) {
  if (std::system("scontrol ping >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no Slurm controller answers `scontrol ping`; scripts/slurm-local.sh run ctest ... starts one";
  }
  const std::string script = std::string(PIPEGRASP_SOURCE_DIR) + "/jobs/slurm/nightly.sbatch";
  const std::string nightly = std::string(PIPEGRASP_SOURCE_DIR) + "/jobs/nightly";
  const std::string command = "cd '" + work_.string() + "' && timeout " +
                              std::to_string(pipegrasp::cli_test::scaled_timeout(300)) + " env PIPEGRASP='" +
                              PIPEGRASP_BINARY_DIR + "/pipegrasp' JOBS_DIR='" + nightly +
                              "' OUT_DIR=out SHARDS=4 CPUS_PER_TASK=1 THREADS=1 TIME_LIMIT=00:10:00 '" + script +
                              "' --submit --wait >slurm.log 2>&1";
  const int raw = std::system(command.c_str());
  const std::string log = read_file(work_ / "slurm.log");
  ASSERT_TRUE(WIFEXITED(raw)) << log;
  EXPECT_EQ(WEXITSTATUS(raw), 2) << log;

  std::smatch ids;
  ASSERT_TRUE(std::regex_search(log, ids, std::regex("array job ([0-9]+):[^\\n]*\\nmerge job ([0-9]+):"))) << log;
  const std::string array_id = ids[1], merge_id = ids[2];
  EXPECT_NE(array_id, merge_id);
  for (const std::string task : {"1", "2", "3", "4", "merge"}) {
    EXPECT_TRUE(fs::exists(work_ / ("out/logs/pipegrasp-nightly-" + array_id + "_" + task + ".out"))) << task;
  }

  // The merge left the main cache alone in cache/: no shard caches, journals or lock files.
  std::vector<std::string> cache_files;
  for (const auto& entry : fs::directory_iterator(work_ / "cache")) cache_files.push_back(entry.path().filename());
  EXPECT_EQ(cache_files, std::vector<std::string>{"pipegrasp.sqlite"});

  // One process over the whole batch, from a copy of the merged cache (the results do not
  // depend on the cache).
  fs::copy_file(work_ / "cache/pipegrasp.sqlite", work_ / "merged.sqlite");
  ASSERT_EQ(pipegrasp("batch '" + nightly + "' --out single --cache merged.sqlite"), 2) << stderr_of();
  const json combined = load("out/summary.json"), single = load("single/summary.json");
  EXPECT_EQ(combined["exit_status"], 2);
  EXPECT_EQ(combined["shard"], "1-4/4");
  EXPECT_EQ(combined["counts"], single["counts"]);
  json rows = combined["rows"];
  for (auto& row : rows) {
    EXPECT_TRUE(fs::exists(work_ / "out" / row["results_dir"].get<std::string>())) << row;
    row.erase("results_dir");
  }
  EXPECT_EQ(without_volatile(rows), without_volatile(single["rows"]));
  EXPECT_TRUE(fs::exists(work_ / "out/summary.md"));
  EXPECT_NE(read_file(work_ / "out/summary.html").find("/report.html\">"), std::string::npos);
}

}  // namespace

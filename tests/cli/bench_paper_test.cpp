// `pipegrasp bench paper` end to end on the shipped Pipe1, with one run of a reduced set of
// configurations: it writes its tables, CSVs and figures, its records do not depend on --jobs,
// and bad arguments exit with status 2 without writing anything.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using pipegrasp::cli_test::read_file;

// BA set 1 and set 7 with Str3 (set 7 also runs the multi-IK vs single-IK comparison) and
// pagmo's ABC with population 34, one run each on Pipe1.
const std::string kReduced =
    "bench paper --runs 1 --pipes pipe1 --sets 1,7 --strategies str3 --algorithms bees,pagmo-abc --orders '" +
    std::string(PIPEGRASP_SOURCE_DIR) + "/jobs'";

class BenchPaper : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("pipegrasp-bench-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    fs::create_directories(work_);
  }
  void TearDown() override { fs::remove_all(work_); }

  int pipegrasp(const std::string& args) { return pipegrasp::cli_test::run_pipegrasp(work_, args, 300); }
  std::string stderr_text() { return read_file(work_ / "stderr.txt"); }

  fs::path work_;
};

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// The CSV without the columns whose header names a time.
std::string without_time_columns(const std::string& text) {
  const auto rows = csv_rows(text);
  std::vector<bool> keep;
  for (const auto& name : rows.at(0)) keep.push_back(name.find("seconds") == std::string::npos);
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (keep.at(i)) out += row[i] + ",";
    }
    out += "\n";
  }
  return out;
}

TEST_F(BenchPaper, WritesTablesCsvAndFiguresIndependentlyOfJobs) {
  ASSERT_EQ(pipegrasp(kReduced + " --jobs 1 --out one"), 0) << stderr_text();
  const std::string progress = stderr_text();
  ASSERT_EQ(pipegrasp(kReduced + " --jobs 2 --out two"), 0) << stderr_text();

  const fs::path one = work_ / "one";
  for (const char* file : {"tables.md", "runs.csv", "single_ik.csv", "machine.md", "success-vs-evaluations.svg",
                           "success-vs-evaluations-pipe1.svg", "fig13-cost-pipe1.svg", "fig13-time-pipe1.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(one / file)) << file;
  }
  for (const char* file : {"success-vs-evaluations.svg", "fig13-cost-pipe1.svg", "fig13-time-pipe1.svg"}) {
    const std::string svg = read_file(one / file);
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << file;
    EXPECT_NE(svg.find("<polyline"), std::string::npos) << file;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << file;
  }

  // One row per run: BA Str3 sets 1 and 7, pagmo ABC population 34.
  const auto rows = csv_rows(read_file(one / "runs.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][0], "algorithm");
  EXPECT_EQ(rows[1][0] + " " + rows[1][2], "bees 1");
  EXPECT_EQ(rows[2][0] + " " + rows[2][2], "bees 7");
  EXPECT_EQ(rows[3][0] + " " + rows[3][2], "pagmo-abc 1");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    EXPECT_EQ(rows[i][4], "pipe1");
    EXPECT_EQ(rows[i][5], "1");
    EXPECT_LE(std::stoi(rows[i][7]), 1530);  // generated within the budget
    EXPECT_LE(std::stoi(rows[i][6]), std::stoi(rows[i][7]));
    if (rows[i][10] == "1") {
      EXPECT_LE(std::stod(rows[i][11]), 7.013882848689689 * 1.001);
    }
  }
  // 30 iterations in each mode.
  EXPECT_EQ(csv_rows(read_file(one / "single_ik.csv")).size(), 61u);

  const std::string tables = read_file(one / "tables.md");
  for (const char* heading : {"## Table 7", "## Table 8", "## Table 9", "## Table 10", "## Table 11", "## Fig. 13"}) {
    EXPECT_NE(tables.find(heading), std::string::npos) << heading;
  }
  EXPECT_NE(tables.find("| Grasp Evaluations (paper) | 1100 | 845 | 832 | 2172 | 1205 |"), std::string::npos);
  EXPECT_NE(tables.find("19.6%"), std::string::npos);
  {
    // The paired comparison of one seed repeats the final costs of both modes.
    const std::size_t fig13 = tables.find("## Fig. 13");
    ASSERT_NE(fig13, std::string::npos);
    const std::size_t row = tables.find("\n| pipe1 | ", fig13);
    ASSERT_NE(row, std::string::npos);
    const std::string line = tables.substr(row + 1, tables.find('\n', row + 1) - row - 1);
    // | pipe1 | 6.2224 (1/1) | 6.2224 (1/1) | …
    std::vector<std::string> cells;
    for (std::size_t at = 1; at < line.size();) {
      const std::size_t end = line.find(" |", at + 1);
      if (end == std::string::npos) break;
      cells.push_back(line.substr(at + 1, end - at - 1));
      at = end + 2;
    }
    ASSERT_GE(cells.size(), 3u) << line;
    ASSERT_EQ(cells[1].substr(cells[1].find(' ')), " (1/1)") << line;
    ASSERT_EQ(cells[2].substr(cells[2].find(' ')), " (1/1)") << line;
    const std::string multi = cells[1].substr(0, cells[1].find(' ')), single = cells[2].substr(0, cells[2].find(' '));
    EXPECT_NE(tables.find("Paired by seed"), std::string::npos);
    EXPECT_NE(tables.find("| pipe1 | 1 | " + multi + " | " + single + " |", row + 1), std::string::npos) << tables;
  }
  const std::string machine = read_file(one / "machine.md");
  EXPECT_NE(machine.find("--runs 1 --pipes pipe1"), std::string::npos);
  EXPECT_NE(machine.find("logical CPUs"), std::string::npos);
  // A progress line per configuration: two BA sets, ABC, and the two IK modes.
  EXPECT_NE(progress.find("[2/2] "), std::string::npos) << progress;
  EXPECT_NE(progress.find("single-IK on pipe1"), std::string::npos) << progress;

  EXPECT_EQ(without_time_columns(read_file(one / "runs.csv")),
            without_time_columns(read_file(work_ / "two" / "runs.csv")));
  EXPECT_EQ(without_time_columns(read_file(one / "single_ik.csv")),
            without_time_columns(read_file(work_ / "two" / "single_ik.csv")));
}

// The paper's success test on its own problems: BA with set No. 7 and Str3 reaches the
// certified optimum of each paper pipe (jobs/benchmark/known_optima.yaml) within ±0.1% on
// every seed 1–10.
TEST_F(BenchPaper, BeesStr3Set7ReachesTheCertifiedOptimumOfEveryPipeOnSeedsOneToTen) {
  ASSERT_EQ(pipegrasp("bench paper --runs 10 --sets 7 --strategies str3 --algorithms bees --no-single-ik --jobs 2 "
                      "--out out --orders '" + std::string(PIPEGRASP_SOURCE_DIR) + "/jobs'"),
            0)
      << stderr_text();
  const auto rows = csv_rows(read_file(work_ / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 1u + 3 * 10);
  const auto column = [&](const std::string& name) {
    const auto& header = rows.front();
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t pipe = column("pipe"), seed = column("seed"), success = column("success"),
                    best = column("best_grasp"), total = column("best_total");
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].at(success), "1") << rows[r].at(pipe) << " seed " << rows[r].at(seed) << ": best "
                                        << rows[r].at(best) << " at " << rows[r].at(total);
  }
}

// Str4 away from what it was tuned on: two nightly orders of other robots and cells, whose
// optima the exhaustive search certified (jobs/benchmark/held_out_optima.yaml), on seeds 101–110
// with set No. 7. Str4 reaches each optimum on every seed, with fewer evaluations than Str3.
TEST_F(BenchPaper, BeesStr4ReachesTheHeldOutOptimaOnSeedsItWasNotTunedOn) {
  const std::string source(PIPEGRASP_SOURCE_DIR);
  ASSERT_EQ(pipegrasp("bench paper --runs 10 --first-seed 101 --sets 7 --strategies str3,str4 --algorithms bees "
                      "--no-single-ik --jobs 2 --out out --pipes elbow-kr6-bench,pipe1-kuka --orders '" + source +
                      "/jobs/nightly' --optima '" + source + "/jobs/benchmark/held_out_optima.yaml'"),
            0)
      << stderr_text();
  const auto rows = csv_rows(read_file(work_ / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 10);
  const auto column = [&](const std::string& name) {
    const auto& header = rows.front();
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t strategy = column("strategy"), pipe = column("pipe"), seed = column("seed"),
                    success = column("success"), evaluations = column("evaluations"), bounds = column("bounds"),
                    best = column("best_grasp");
  std::map<std::string, double> spent;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    EXPECT_GE(std::stoi(row.at(seed)), 101);
    spent[row.at(strategy) + " " + row.at(pipe)] += std::stod(row.at(evaluations));
    if (row.at(strategy) != "str4") {
      EXPECT_EQ(row.at(bounds), "0");
      continue;
    }
    EXPECT_GT(std::stoi(row.at(bounds)), 0);
    EXPECT_EQ(row.at(success), "1") << row.at(pipe) << " seed " << row.at(seed) << ": best " << row.at(best);
  }
  for (const char* name : {"elbow-kr6-bench", "pipe1-kuka"}) {
    EXPECT_LT(spent[std::string("str4 ") + name], spent[std::string("str3 ") + name]) << name;
  }
}

TEST_F(BenchPaper, BadArgumentsExitTwoAndWriteNothing) {
  std::ofstream(work_ / "blocked") << "a file where the output directory's parent should be\n";
  const std::string orders = " --orders '" + std::string(PIPEGRASP_SOURCE_DIR) + "/jobs'";
  const std::pair<std::string, std::string> cases[] = {
      {"--runs 0 --pipes pipe1", "--runs"},
      {"--jobs 0 --pipes pipe1", "--jobs"},
      {"--pipes pipe1,pipe9", "pipe9"},
      {"--pipes pipe1,pipe1", "--pipes"},
      {"--sets 10 --pipes pipe1", "--sets"},
      {"--algorithms bees,annealing --pipes pipe1", "annealing"},
      {"--strategies str5 --pipes pipe1", "str5"},
      {"--first-seed 0 --pipes pipe1", "--first-seed"},
      {"--runs many", "--runs"},
      {"--runs 1 --pipes pipe1 --sets 7 --strategies str3 --algorithms bees --out blocked/out", "--out"},
  };
  for (const auto& [args, named] : cases) {
    SCOPED_TRACE(args);
    const std::string out = args.find("--out") == std::string::npos ? " --out out" : "";
    EXPECT_EQ(pipegrasp("bench paper " + args + orders + out), 2);
    EXPECT_NE(stderr_text().find(named), std::string::npos) << stderr_text();
    EXPECT_FALSE(fs::exists(work_ / "out"));
    EXPECT_TRUE(fs::is_regular_file(work_ / "blocked"));
  }
}

}  // namespace

// `run` writing the order's export formats and report.html, and `pipegrasp export` end to end on
// a coarse copy of the paper's Pipe1 order (default robot: the ABB IRB 2400-10).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using pipegrasp::cli_test::read_file;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The same order asking for a KUKA program from the ABB robot (export: [krl, report]).
std::string wrong_vendor_order(std::string order) {
  order.replace(order.find("export: [rapid, csv, report]"), 28, "export: [krl, report]");
  order.replace(order.find("id: pipe1-fiab"), 14, "id: pipe1-krl");
  return order;
}

// One coarse run shared by the tests of this file (it is the slow part).
class Export : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = fs::temp_directory_path() / ("pipegrasp-export-" + std::to_string(::getpid()));
    fs::remove_all(work_);
    pipegrasp::cli_test::copy_robots_and_cells(work_ / "jobs");
    const std::string order = pipegrasp::cli_test::coarse_pipe1_order();
    std::ofstream(work_ / "jobs" / "coarse.yaml") << order;
    std::ofstream(work_ / "jobs" / "krl.yaml") << wrong_vendor_order(order);
    run_status_ = pipegrasp("run jobs/coarse.yaml --out out --threads 2 --cache off");
  }
  static void TearDownTestSuite() { fs::remove_all(work_); }

  static int pipegrasp(const std::string& args, std::string* out = nullptr) {
    const int status = pipegrasp::cli_test::run_pipegrasp(work_, args, 300);
    if (out) *out = read_file(work_ / "stdout.txt");
    return status;
  }
  static std::string stderr_text() { return read_file(work_ / "stderr.txt"); }

  static fs::path work_;
  static int run_status_;
};
fs::path Export::work_;
int Export::run_status_ = -1;

TEST_F(Export, RunWritesTheOrdersFormatsAndTheReport) {
  ASSERT_EQ(run_status_, 0) << stderr_text();
  const fs::path dir = work_ / "out" / "pipe1-fiab";
  const nlohmann::json result = nlohmann::json::parse(read_file(dir / "result.json"));
  ASSERT_EQ(result["status"], "optimal") << "the coarse order is expected to be feasible";
  EXPECT_EQ(result["order_file"], "jobs/coarse.yaml");
  EXPECT_EQ(result["approach"]["status"], "ok");
  EXPECT_EQ(result["approach"]["checked"], false);  // planned for the programs, not a constraint
  EXPECT_EQ(result["approach"]["approach_samples"], 20);
  EXPECT_TRUE(fs::exists(dir / "pipe1_fiab.mod"));
  EXPECT_TRUE(fs::exists(dir / "pipe1_fiab.csv"));
  const std::string report = read_file(dir / "report.html");
  EXPECT_NE(report.find("id=\"plot-convergence\""), std::string::npos);
  EXPECT_NE(report.find("id=\"plot-deformation\""), std::string::npos);
  EXPECT_EQ(report.find("http"), std::string::npos);
  EXPECT_NE(report.find("pipe1_fiab.mod"), std::string::npos);
}

TEST_F(Export, CsvAndRosFromAResultReproduceItsJointPath) {
  ASSERT_EQ(run_status_, 0) << stderr_text();
  const nlohmann::json result = nlohmann::json::parse(read_file(work_ / "out" / "pipe1-fiab" / "result.json"));
  ASSERT_EQ(result["status"], "optimal");
  std::string out;
  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format csv --out exported", &out), 0) << stderr_text();
  EXPECT_EQ(out, (work_ / "exported").lexically_relative(work_).string() + "/pipe1_fiab.csv\n");
  const std::vector<std::string> csv = lines(read_file(work_ / "exported" / "pipe1_fiab.csv"));
  ASSERT_GT(csv.size(), result["waypoints"].size() + 2);
  EXPECT_EQ(csv[0].rfind("time_s,", 0), 0u);
  // Every waypoint's joints appear in the CSV (9 decimals), in order.
  std::size_t at = 1;
  for (const auto& wp : result["waypoints"]) {
    char q1[32];
    std::snprintf(q1, sizeof q1, "%.9f", wp["joints_rad"][0].get<double>());
    while (at < csv.size() && csv[at].find(std::string(",") + q1 + ",") == std::string::npos) ++at;
    EXPECT_LT(at, csv.size()) << "waypoint joint " << q1 << " not found in order";
  }
  // Same result, same bytes; --order given explicitly gives the same program.
  const std::string first = read_file(work_ / "exported" / "pipe1_fiab.csv");
  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format csv --order jobs/coarse.yaml --out again"), 0)
      << stderr_text();
  EXPECT_EQ(read_file(work_ / "again" / "pipe1_fiab.csv"), first);

  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format ros --out exported"), 0) << stderr_text();
  const std::string ros = read_file(work_ / "exported" / "pipe1_fiab.joint_trajectory.yaml");
  EXPECT_NE(ros.find("joint_names"), std::string::npos);
  EXPECT_NE(ros.find("time_from_start"), std::string::npos);

  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format report --out exported"), 0) << stderr_text();
  EXPECT_NE(read_file(work_ / "exported" / "report.html").find("<svg"), std::string::npos);
}

TEST_F(Export, WrongVendorIsBadInput) {
  ASSERT_EQ(run_status_, 0) << stderr_text();
  EXPECT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format krl --out refused"), 2);
  EXPECT_NE(stderr_text().find("krl export needs a KUKA robot"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(work_ / "refused"));
  EXPECT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format gcode"), 2);
  EXPECT_EQ(pipegrasp("export missing.json --format csv"), 2);
  // An order asking for krl of the ABB robot: the run ends with exit 2 and writes no program
  // and no report (result.json is the run's answer and is kept).
  EXPECT_EQ(pipegrasp("run jobs/krl.yaml --out out --threads 2 --cache off"), 2);
  EXPECT_NE(stderr_text().find("krl export needs a KUKA robot"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(work_ / "out" / "pipe1-krl" / "pipe1_krl.src"));
  EXPECT_FALSE(fs::exists(work_ / "out" / "pipe1-krl" / "report.html"));
}

}  // namespace

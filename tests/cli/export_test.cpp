// `run` writing the order's export formats and report.html, and `pipegrasp export` end to end on
// a coarse copy of the paper's Pipe1 order (default robot: the ABB IRB 2400-10).
#include <gtest/gtest.h>

#include <regex>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "export/program.hpp"

namespace {

namespace fs = std::filesystem;

using pipegrasp::cli_test::read_file;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The name of order `id`'s program in `format`.
std::string program(const std::string& format, const std::string& id = "pipe1-fiab") {
  return pipegrasp::exporter::program_name_for(*pipegrasp::exporter::find_export_format(format), id);
}

// The same order with an approach distance that takes the pre-grasp pose into the cell or out
// of reach: its approach is not checked during the search, but before any export.
std::string far_approach_order(std::string order) {
  order.replace(order.find("approach: {checked: false}"), 26, "approach: {checked: false, distance_mm: 1500}");
  order.replace(order.find("id: pipe1-fiab"), 14, "id: pipe1-far");
  return order;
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
    std::ofstream(work_ / "jobs" / "far.yaml") << far_approach_order(order);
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
  ASSERT_EQ(result["status"], "best_found") << "the coarse order is expected to be feasible";
  EXPECT_EQ(result["certified"], false);
  EXPECT_EQ(result["programs"]["status"], "written");
  EXPECT_EQ(result["order_file"], "jobs/coarse.yaml");
  EXPECT_EQ(result["approach"]["status"], "ok");
  EXPECT_EQ(result["approach"]["checked"], false);  // planned for the programs, not a constraint
  EXPECT_EQ(result["approach"]["approach_samples"], 20);
  const std::string rapid = program("rapid");
  EXPECT_EQ(rapid.rfind("pipe1_fiab_", 0), 0u) << rapid;
  ASSERT_TRUE(fs::exists(dir / (rapid + ".mod")));
  EXPECT_TRUE(fs::exists(dir / (program("csv") + ".csv")));
  // The module says where it comes from and carries the gripper and the pipe as loads.
  const std::vector<std::string> mod = lines(read_file(dir / (rapid + ".mod")));
  ASSERT_GE(mod.size(), 3u);
  EXPECT_EQ(mod[0], "MODULE " + rapid);
  EXPECT_EQ(mod[1], "  ! RAPID program " + rapid + " for abb_irb2400_10, written by pipegrasp " PIPEGRASP_TEST_VERSION);
  EXPECT_EQ(mod[2], "  ! order pipe1-fiab, input hash " + result["input_hash"].get<std::string>());
  const std::string text = read_file(dir / (rapid + ".mod"));
  EXPECT_NE(text.find("PROC " + rapid + "_run()"), std::string::npos);
  EXPECT_NE(text.find("LOCAL PERS tooldata tGripper:=[TRUE,[[0.000,0.000,165.000],"), std::string::npos);
  EXPECT_NE(text.find("GripLoad loadPipe;"), std::string::npos);
  // The job starts and ends at the robot file's home pose, checked like the approach.
  EXPECT_EQ(result["approach"]["home"]["status"], "ok");
  EXPECT_NE(text.find("    ! move 0: home\n    MoveAbsJ jt1,"), std::string::npos);
  EXPECT_EQ(text.find(": home\n", text.find(": home\n") + 1), text.rfind(": home\n"));  // first and last move
  const std::string report = read_file(dir / "report.html");
  EXPECT_NE(report.find("id=\"plot-convergence\""), std::string::npos);
  EXPECT_NE(report.find("id=\"plot-deformation\""), std::string::npos);
  // Self-contained: scripts and styles inline (three.js's own strings name URLs, none is loaded).
  EXPECT_FALSE(std::regex_search(report, std::regex(R"(<(script|img|iframe)[^>]*\ssrc=)")));
  EXPECT_EQ(report.find("<link"), std::string::npos);
  EXPECT_NE(report.find("<a class=\"program\" href=\"" + rapid + ".mod\">"), std::string::npos);
  if (fs::exists("/usr/share/javascript/three/three.min.js")) {
    EXPECT_NE(report.find("<canvas id=\"view3d\""), std::string::npos);
    EXPECT_NE(report.find("\"name\":\"gripper_body\",\"group\":\"gripper\""), std::string::npos);
    EXPECT_NE(report.find("\"name\":\"pipe S1\",\"group\":\"pipe\""), std::string::npos);
    EXPECT_NE(report.find("\"0: home\""), std::string::npos);
  }
}

TEST_F(Export, AnApproachThatFailsRefusesThePrograms) {
  ASSERT_EQ(pipegrasp("run jobs/far.yaml --out out --threads 2 --cache off"), 0) << stderr_text();
  const fs::path dir = work_ / "out" / "pipe1-far";
  const nlohmann::json result = nlohmann::json::parse(read_file(dir / "result.json"));
  ASSERT_EQ(result["status"], "best_found");  // the search does not count the approach
  EXPECT_EQ(result["approach"]["status"], "failed");
  EXPECT_EQ(result["programs"]["status"], "refused");
  EXPECT_EQ(result["programs"]["reason"], result["approach"]["failure"]);
  EXPECT_NE(stderr_text().find("pipe1-far: no robot program: "), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(dir / (program("rapid", "pipe1-far") + ".mod")));
  EXPECT_FALSE(fs::exists(dir / (program("csv", "pipe1-far") + ".csv")));
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  // `export` refuses it too, as bad input.
  EXPECT_EQ(pipegrasp("export out/pipe1-far/result.json --format csv --out refused-far"), 2);
  EXPECT_NE(stderr_text().find("nothing that fails its approach, retreat or home check is exported"), std::string::npos)
      << stderr_text();
  EXPECT_FALSE(fs::exists(work_ / "refused-far"));
}

TEST_F(Export, CsvAndRosFromAResultReproduceItsJointPath) {
  ASSERT_EQ(run_status_, 0) << stderr_text();
  const nlohmann::json result = nlohmann::json::parse(read_file(work_ / "out" / "pipe1-fiab" / "result.json"));
  ASSERT_EQ(result["status"], "best_found");
  const std::string csv_file = program("csv") + ".csv";
  std::string out;
  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format csv --out exported", &out), 0) << stderr_text();
  EXPECT_EQ(out, (work_ / "exported").lexically_relative(work_).string() + "/" + csv_file + "\n");
  std::vector<std::string> csv = lines(read_file(work_ / "exported" / csv_file));
  ASSERT_GT(csv.size(), result["waypoints"].size() + 4);
  EXPECT_EQ(csv[0].rfind("# CSV joint trajectory " + program("csv"), 0), 0u) << csv[0];
  csv.erase(csv.begin(), csv.begin() + 2);  // the header lines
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
  const std::string first = read_file(work_ / "exported" / csv_file);
  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format csv --order jobs/coarse.yaml --out again"), 0)
      << stderr_text();
  EXPECT_EQ(read_file(work_ / "again" / csv_file), first);

  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format ros --out exported"), 0) << stderr_text();
  const std::string ros = read_file(work_ / "exported" / (program("ros") + ".joint_trajectory.yaml"));
  EXPECT_NE(ros.find("joint_names"), std::string::npos);
  EXPECT_NE(ros.find("time_from_start: {sec: "), std::string::npos);
  EXPECT_EQ(ros.find("seq:"), std::string::npos);
  ASSERT_EQ(pipegrasp("export out/pipe1-fiab/result.json --format ros1 --out exported"), 0) << stderr_text();
  const std::string ros1 = read_file(work_ / "exported" / (program("ros1") + ".ros1.joint_trajectory.yaml"));
  EXPECT_NE(ros1.find("  seq: 0\n"), std::string::npos);
  EXPECT_NE(ros1.find("time_from_start: {secs: "), std::string::npos);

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
  EXPECT_FALSE(fs::exists(work_ / "out" / "pipe1-krl" / (program("krl", "pipe1-krl") + ".src")));
  EXPECT_FALSE(fs::exists(work_ / "out" / "pipe1-krl" / "report.html"));
}

}  // namespace

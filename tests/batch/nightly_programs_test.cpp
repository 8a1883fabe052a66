// The nightly batch as shipped: every robot in jobs/robots/ has a feasible nightly order, and
// the programs those orders ask for are written and read back by the project's readers, with
// the moves of every vendor program equal to the CSV's through the robot's controller
// conventions and the result's waypoint configurations among them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "cli/cli_support.hpp"
#include "kinematics/robot.hpp"
#include "readers.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pipegrasp::exporter::test::ReadProgram;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The one file in dir whose name ends in suffix, or an empty path.
fs::path file_ending(const fs::path& dir, const std::string& suffix) {
  fs::path found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      EXPECT_TRUE(found.empty()) << "two files end in " << suffix << " in " << dir;
      found = entry.path();
    }
  }
  return found;
}

class NightlyPrograms : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / ("pipegrasp-nightly-programs-" + std::to_string(::getpid()));
    fs::remove_all(out_);
    const std::string command = "cd '" + std::string(PIPEGRASP_SOURCE_DIR) + "' && timeout " +
                                std::to_string(pipegrasp::cli_test::scaled_timeout(600)) + " '" +
                                PIPEGRASP_BINARY_DIR + "/pipegrasp' batch jobs/nightly --out '" + out_.string() +
                                "' --cache off >'" + out_.string() + ".stdout' 2>'" + out_.string() + ".stderr'";
    const int raw = std::system(command.c_str());
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  static void TearDownTestSuite() {
    fs::remove_all(out_);
    fs::remove(out_.string() + ".stdout");
    fs::remove(out_.string() + ".stderr");
  }
  static fs::path out_;
  static int status_;
};
fs::path NightlyPrograms::out_;
int NightlyPrograms::status_ = -1;

TEST_F(NightlyPrograms, EveryRobotWritesItsVendorsProgramAndTheReadersAgreeWithTheResult) {
  // jobs/nightly/invalid-order.yaml breaks the schema on purpose.
  ASSERT_EQ(status_, 2) << read_file(out_.string() + ".stderr");

  std::set<std::string> robots_with_feasible_order, vendor_formats_read, carriage_travels;
  bool transfer_read = false, kuka_transfer_read = false;
  int orders_read = 0;
  for (const auto& entry : fs::directory_iterator(out_)) {
    const fs::path result_file = entry.path() / "result.json";
    if (!entry.is_directory() || !fs::exists(result_file)) continue;
    const json result = json::parse(read_file(result_file));
    if (result["cost"]["total"].is_null()) continue;  // infeasible on purpose
    SCOPED_TRACE(result["order"].get<std::string>());

    const fs::path order_file = fs::path(PIPEGRASP_SOURCE_DIR) / result["order_file"].get<std::string>();
    const YAML::Node order = YAML::LoadFile(order_file.string());
    const fs::path robot_file = order_file.parent_path() / order["robot"].as<std::string>();
    pipegrasp::kinematics::RobotLoadOptions options;
    options.allowed_root = fs::path(PIPEGRASP_SOURCE_DIR) / "jobs";
    const auto robot = pipegrasp::kinematics::Robot::load(robot_file, options);
    robots_with_feasible_order.insert(fs::canonical(robot_file).filename().string());

    const fs::path csv = file_ending(entry.path(), ".csv");
    ASSERT_FALSE(csv.empty()) << "every nightly order exports csv";
    const ReadProgram reference = pipegrasp::exporter::test::read_csv(read_file(csv));

    // The result's waypoint configurations are the carry moves, in order.
    std::size_t next_move = 0;
    for (const auto& waypoint : result["waypoints"]) {
      const auto q = waypoint["joints_rad"].get<std::vector<double>>();
      bool found = false;
      for (; next_move < reference.moves.size() && !found; ++next_move) {
        found = true;
        for (std::size_t j = 0; j < 6; ++j) found = found && std::abs(reference.moves[next_move].angles[j] - q[j]) <= 1e-9;
        if (q.size() > 6) {  // a free carriage: the CSV's carriage column
          found = found && reference.moves[next_move].carriage && std::abs(*reference.moves[next_move].carriage - q[6]) <= 1e-9;
        }
      }
      EXPECT_TRUE(found) << "a waypoint's configuration is not among the CSV's moves";
    }

    std::map<std::string, ReadProgram> programs;
    if (const fs::path mod = file_ending(entry.path(), ".mod"); !mod.empty())
      programs["rapid"] = pipegrasp::exporter::test::read_rapid(read_file(mod));
    if (const fs::path src = file_ending(entry.path(), ".src"); !src.empty())
      programs["krl"] = pipegrasp::exporter::test::read_krl(read_file(src), read_file(file_ending(entry.path(), ".dat")));
    if (const fs::path script = file_ending(entry.path(), ".script"); !script.empty())
      programs["urscript"] = pipegrasp::exporter::test::read_urscript(read_file(script));
    if (const fs::path ros = file_ending(entry.path(), ".joint_trajectory.yaml"); !ros.empty())
      programs["ros"] = pipegrasp::exporter::test::read_ros(read_file(ros));
    for (const auto& [format, program] : programs) {
      SCOPED_TRACE(format);
      const bool vendor = format != "ros";
      if (vendor) vendor_formats_read.insert(format);
      const double unit = format == "krl" || format == "rapid" ? std::numbers::pi / 180.0 : 1.0;
      const double tolerance = unit == 1.0 ? 1e-9 : 1e-8;
      ASSERT_EQ(program.moves.size(), reference.moves.size());
      for (std::size_t k = 0; k < program.moves.size(); ++k) {
        for (std::size_t j = 0; j < 6; ++j) {
          const auto& convention = robot.controller();
          const double q = (program.moves[k].angles[j] * unit - (vendor ? convention.offset[j] : 0.0)) /
                           (vendor ? convention.sign[j] : 1.0);
          EXPECT_NEAR(q, reference.moves[k].angles[j], tolerance) << "move " << k << " joint " << j;
        }
        // A rail's carriage (m in the CSV and ROS, mm in RAPID and KRL) wherever the CSV has one.
        const auto& carriage = reference.moves[k].carriage;
        if (format == "urscript") continue;
        if (!carriage) {
          if (format == "krl") EXPECT_EQ(program.moves[k].carriage, 0.0) << "move " << k;
          else EXPECT_FALSE(program.moves[k].carriage) << "move " << k;
          continue;
        }
        ASSERT_TRUE(program.moves[k].carriage) << "move " << k << " has no carriage";
        EXPECT_NEAR(*program.moves[k].carriage * (vendor ? 1e-3 : 1.0), *carriage, 1e-9) << "move " << k;
        if (*carriage != reference.moves.front().carriage.value()) carriage_travels.insert(format);
      }
      if (format == "rapid") {
        EXPECT_EQ(program.signal, robot.controller().gripper_signal);
      } else if (vendor) {
        EXPECT_EQ(program.gripper_output, robot.controller().gripper_output);
      }
    }
    const std::string order_id = result["order"];
    if (order_id == "pipe1-transfer" || order_id == "pipe1-transfer-kuka") {
      // The Bees Algorithm (the order's strategy and seed) reaches the transfer's certified optimum.
      const YAML::Node known = YAML::LoadFile(std::string(PIPEGRASP_SOURCE_DIR) + "/jobs/benchmark/known_transfer_optima.yaml");
      bool recorded = false;
      for (const auto& optimum : known["optima"]) {
        if (optimum["id"].as<std::string>() != order_id) continue;
        recorded = true;
        EXPECT_EQ(result["grasp"]["label"].get<std::string>(), optimum["grasp"].as<std::string>()) << order_id;
        EXPECT_NEAR(result["cost"]["total"].get<double>(), optimum["total"].as<double>(), 1e-9) << order_id;
      }
      EXPECT_TRUE(recorded) << order_id << " has a recorded optimum";
      (order_id == "pipe1-transfer" ? transfer_read : kuka_transfer_read) = true;
      const std::string report = read_file(entry.path() / "report.html");
      EXPECT_NE(report.find("<th>carriage (mm)</th>"), std::string::npos) << "the report shows the carriage per waypoint";
      EXPECT_NE(report.find("\"name\":\"carriage\",\"group\":\"robot\""), std::string::npos)
          << "the 3D view moves the carriage with the robot";
    }
    ++orders_read;
  }
  EXPECT_TRUE(transfer_read) << "the rail transfer order is feasible";
  EXPECT_TRUE(kuka_transfer_read) << "the rail transfer on the KUKA is feasible";
  EXPECT_GE(orders_read, 3);
  EXPECT_EQ(vendor_formats_read, (std::set<std::string>{"krl", "rapid", "urscript"}));
  // The transfer orders' programs carry the rail's axis, and it moves.
  EXPECT_EQ(carriage_travels, (std::set<std::string>{"krl", "rapid", "ros"}));
  std::set<std::string> shipped;
  for (const auto& entry : fs::directory_iterator(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "robots")) {
    if (entry.path().extension() == ".yaml") shipped.insert(entry.path().filename().string());
  }
  EXPECT_EQ(robots_with_feasible_order, shipped) << "every shipped robot needs a feasible nightly order";
}

TEST_F(NightlyPrograms, TheInfeasibleOrderSaysWhatBlocksIt) {
  // jobs/nightly/pipe1-out-of-reach.yaml: the release pose 3.5 m from the robot's mount.
  const auto result = nlohmann::json::parse(read_file(out_ / "pipe1-out-of-reach" / "result.json"));
  ASSERT_EQ(result["status"], "infeasible");
  const auto& b = result["blocking"];
  EXPECT_EQ(b["grasps"], result["evaluations"]);
  ASSERT_EQ(b["waypoints"].size(), 11u);
  EXPECT_EQ(b["waypoints"][10]["unreachable"], b["grasps"]);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_LT(b["waypoints"][i]["unreachable_share"].get<double>(), 0.5) << i;
  EXPECT_GT(b["pairs"].size(), 0u);
  // The release pose's TCP is some 2.2 m beyond the IRB 2400's reach.
  const double beyond = result["waypoints"][10]["reach"]["beyond_reach_mm"].get<double>();
  EXPECT_GT(beyond, 1500);
  EXPECT_LT(beyond, 3500);
  const std::string report = read_file(out_ / "pipe1-out-of-reach" / "report.html");
  EXPECT_NE(report.find("id=\"blocking-waypoints\""), std::string::npos);
  EXPECT_NE(report.find("mm beyond the arm&#39;s reach"), std::string::npos) << "the report says how far out of reach";
}

}  // namespace

// The exporters: golden files, programs read back by the readers and checked through the FK,
// refusals and determinism.
//
// Golden files live in tests/export/golden/<robot>/. After an intended change of the output,
// regenerate them with
//   PIPEGRASP_UPDATE_GOLDEN=1 ctest --test-dir <build> -R ExportGolden
// and review the diff before committing.

#include "export/program.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "readers.hpp"
#include "test_support.hpp"

namespace pipegrasp::exporter::test {
namespace {

using kinematics::ControllerConvention;
using kinematics::Joints;
using kinematics::Robot;

const std::string kProgram = "pipegrasp_job";

// The formats a robot can take: its vendor's and the two neutral ones.
std::vector<std::string> formats_for(const Robot& r) {
  switch (r.controller().vendor) {
    case ControllerConvention::Vendor::abb: return {"rapid", "ros", "csv"};
    case ControllerConvention::Vendor::kuka: return {"krl", "ros", "csv"};
    case ControllerConvention::Vendor::ur: return {"urscript", "ros", "csv"};
  }
  return {};
}

const std::vector<std::string> kRobots = {"abb_irb2400_10", "kuka_kr6_r700_sixx", "ur10e",
                                          "abb_convention", "kuka_convention",    "ur_convention"};

const std::string& contents(const std::vector<ExportedFile>& files, const std::string& suffix) {
  for (const auto& f : files) {
    if (f.name.size() >= suffix.size() &&
        f.name.compare(f.name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return f.contents;
  }
  throw std::runtime_error("no exported file ends in " + suffix);
}

ReadProgram read_back(const std::string& format, const std::vector<ExportedFile>& files) {
  if (format == "urscript") return read_urscript(contents(files, ".script"));
  if (format == "krl") return read_krl(contents(files, ".src"), contents(files, ".dat"));
  if (format == "rapid") return read_rapid(contents(files, ".mod"));
  if (format == "ros") return read_ros(contents(files, ".joint_trajectory.yaml"));
  return read_csv(contents(files, ".csv"));
}

bool vendor_format(const std::string& format) {
  return format == "urscript" || format == "krl" || format == "rapid";
}
bool in_degrees(const std::string& format) { return format == "krl" || format == "rapid"; }

// Checks everything a read-back program says against the motion it came from.
void check_read_back(const Robot& r, const Motion& motion, const std::string& format,
                     const ReadProgram& program) {
  SCOPED_TRACE(r.name() + " " + format);
  ASSERT_EQ(program.moves.size(), motion.moves.size());
  const ControllerConvention& conv = r.controller();
  const bool vendor = vendor_format(format);
  const double unit = in_degrees(format) ? std::numbers::pi / 180.0 : 1.0;
  // Half a unit of the last written decimal: what rounding may add beyond a limit.
  const double print_slack = in_degrees(format) ? 0.5e-6 : 0.5e-9;
  for (std::size_t k = 0; k < motion.moves.size(); ++k) {
    SCOPED_TRACE("move " + std::to_string(k));
    const Move& move = motion.moves[k];
    const ReadMove& read = program.moves[k];
    Joints q(6);
    for (std::size_t i = 0; i < 6; ++i) {
      const double sign = vendor ? conv.sign[i] : 1.0;
      const double offset = vendor ? conv.offset[i] : 0.0;
      q[i] = (read.angles[i] * unit - offset) / sign;
      EXPECT_NEAR(q[i], move.q[i], in_degrees(format) ? 1e-8 : 1e-9) << "joint " << i;
      // Within the controller's limits, in the units written.
      const auto& limit = r.joints()[i].limit;
      const double lower = (std::min(sign * limit.lower, sign * limit.upper) + offset) / unit;
      const double upper = (std::max(sign * limit.lower, sign * limit.upper) + offset) / unit;
      EXPECT_GE(read.angles[i], lower - print_slack) << "joint " << i;
      EXPECT_LE(read.angles[i], upper + print_slack) << "joint " << i;
    }
    // The program's configuration reproduces the motion's TCP pose.
    const Eigen::Isometry3d expected = r.tcp_pose(move.q), actual = r.tcp_pose(q);
    EXPECT_LE((expected.translation() - actual.translation()).norm(), 1e-6);
    EXPECT_LE(Eigen::AngleAxisd(expected.linear().transpose() * actual.linear()).angle(), 1e-6);

    const bool blended = move.kind == MoveKind::carry && motion.settings.carry_blend_m > 0.0;
    if (vendor) {
      EXPECT_EQ(read.exact_stop, !blended);
    }
    if (format != "ros") {
      const int gripper = move.gripper_after == GripperAction::close  ? 1
                          : move.gripper_after == GripperAction::open ? 0
                                                                      : -1;
      EXPECT_EQ(read.gripper_after, gripper);
    }
    EXPECT_NEAR(read.hold_s, move.hold_s, 1e-9);
    if (format == "ros" || format == "csv") {
      EXPECT_NEAR(read.time_s, move.time_from_start_s, 1e-9);
    }
  }
  if (format != "ros") {
    EXPECT_EQ(program.initial_gripper, 0);  // starts open
  }
  if (vendor) {
    EXPECT_EQ(program.gripper_output, conv.gripper_output);
    EXPECT_EQ(program.name, kProgram);
  }
  if (format == "ros") {
    ASSERT_EQ(program.joint_names.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(program.joint_names[i], r.joints()[i].name);
  }
  if (format == "krl" || format == "rapid") {
    EXPECT_EQ(program.speed, 25.0);
  }
  if (format == "urscript") {
    double slowest = 1e9;
    for (const auto& j : r.joints()) slowest = std::min(slowest, j.limit.max_velocity);
    EXPECT_NEAR(program.speed, 0.25 * slowest, 1e-6);
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ExportGolden, MatchesTheGoldenFiles) {
  const bool update = std::getenv("PIPEGRASP_UPDATE_GOLDEN") != nullptr &&
                      std::string(std::getenv("PIPEGRASP_UPDATE_GOLDEN")) == "1";
  for (const std::string name : {"abb_irb2400_10", "kuka_kr6_r700_sixx", "ur10e"}) {
    const Robot& r = robot(name);
    const Motion motion = known_motion(r);
    const std::filesystem::path dir = source_path("tests/export/golden/" + name);
    for (const std::string& format : formats_for(r)) {
      for (const ExportedFile& file : export_program(r, motion, format, kProgram)) {
        const auto path = dir / file.name;
        if (update) {
          std::filesystem::create_directories(dir);
          std::ofstream(path, std::ios::binary) << file.contents;
          continue;
        }
        ASSERT_TRUE(std::filesystem::exists(path))
            << path << " is missing; regenerate with PIPEGRASP_UPDATE_GOLDEN=1";
        EXPECT_EQ(file.contents, read_file(path))
            << path << " differs; if intended, regenerate with PIPEGRASP_UPDATE_GOLDEN=1";
      }
    }
  }
}

TEST(ExportGolden, GoldenFilesReadBack) {
  // The golden files themselves pass the readers, so a regenerated file cannot silently break.
  const Robot& abb = robot("abb_irb2400_10");
  const Robot& kuka = robot("kuka_kr6_r700_sixx");
  const Robot& ur = robot("ur10e");
  const auto golden = [](const std::string& robot_name, const std::string& file) {
    return read_file(source_path("tests/export/golden/" + robot_name + "/" + file));
  };
  check_read_back(abb, known_motion(abb), "rapid",
                  read_rapid(golden(abb.name(), "pipegrasp_job.mod")));
  check_read_back(
      kuka, known_motion(kuka), "krl",
      read_krl(golden(kuka.name(), "pipegrasp_job.src"), golden(kuka.name(), "pipegrasp_job.dat")));
  check_read_back(ur, known_motion(ur), "urscript",
                  read_urscript(golden(ur.name(), "pipegrasp_job.script")));
  for (const Robot* r : {&abb, &kuka, &ur}) {
    check_read_back(*r, known_motion(*r), "ros",
                    read_ros(golden(r->name(), "pipegrasp_job.joint_trajectory.yaml")));
    check_read_back(*r, known_motion(*r), "csv", read_csv(golden(r->name(), "pipegrasp_job.csv")));
  }
}

TEST(ExportRoundTrip, EveryFormatReadsBackThroughTheFk) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    const Motion motion = known_motion(r);
    for (const std::string& format : formats_for(r)) {
      const auto files = export_program(r, motion, format, kProgram);
      ReadProgram program;
      ASSERT_NO_THROW(program = read_back(format, files)) << name << " " << format;
      check_read_back(r, motion, format, program);
    }
  }
}

TEST(ExportRoundTrip, BlendedCarryKeepsExactStopsAtTheGripper) {
  MotionSettings settings;
  settings.carry_blend_m = 0.012;
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    const Motion motion = known_motion(r, settings);
    for (const std::string& format : formats_for(r)) {
      const auto files = export_program(r, motion, format, kProgram);
      ReadProgram program;
      ASSERT_NO_THROW(program = read_back(format, files)) << name << " " << format;
      check_read_back(r, motion, format, program);
    }
  }
  const Robot& abb = robot("abb_irb2400_10");
  const std::string mod =
      export_program(abb, known_motion(abb, settings), "rapid", kProgram)[0].contents;
  EXPECT_NE(mod.find("MoveAbsJ jt4,vmax,z10,tool0;"), std::string::npos) << mod;
  const Robot& ur = robot("ur10e");
  const std::string script =
      export_program(ur, known_motion(ur, settings), "urscript", kProgram)[0].contents;
  EXPECT_NE(script.find("r=0.0120)"), std::string::npos) << script;
}

TEST(ExportRoundTrip, FileNames) {
  const Robot& kuka = robot("kuka_kr6_r700_sixx");
  const auto files = export_program(kuka, known_motion(kuka), "krl", "cell_7");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, "cell_7.src");
  EXPECT_EQ(files[1].name, "cell_7.dat");
  EXPECT_EQ(export_program(kuka, known_motion(kuka), "ros", "cell_7")[0].name,
            "cell_7.joint_trajectory.yaml");
  EXPECT_EQ(export_program(kuka, known_motion(kuka), "csv", "cell_7")[0].name, "cell_7.csv");
  const Robot& ur = robot("ur10e");
  EXPECT_EQ(export_program(ur, known_motion(ur), "urscript", "cell_7")[0].name, "cell_7.script");
  const Robot& abb = robot("abb_irb2400_10");
  EXPECT_EQ(export_program(abb, known_motion(abb), "rapid", "cell_7")[0].name, "cell_7.mod");
}

std::string export_error(const Robot& r, const Motion& m, const std::string& format,
                         const std::string& name = kProgram) {
  try {
    export_program(r, m, format, name);
  } catch (const ExportError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ExportRefusal, WrongVendor) {
  const Robot& abb = robot("abb_irb2400_10");
  const Robot& kuka = robot("kuka_kr6_r700_sixx");
  const Robot& ur = robot("ur10e");
  EXPECT_EQ(export_error(abb, known_motion(abb), "krl"),
            "krl export needs a KUKA robot; abb_irb2400_10 is ABB");
  EXPECT_EQ(export_error(ur, known_motion(ur), "krl"),
            "krl export needs a KUKA robot; ur10e is UR");
  EXPECT_EQ(export_error(kuka, known_motion(kuka), "rapid"),
            "rapid export needs an ABB robot; kuka_kr6_r700_sixx is KUKA");
  EXPECT_EQ(export_error(ur, known_motion(ur), "rapid"),
            "rapid export needs an ABB robot; ur10e is UR");
  EXPECT_EQ(export_error(abb, known_motion(abb), "urscript"),
            "urscript export needs a UR robot; abb_irb2400_10 is ABB");
  EXPECT_EQ(export_error(kuka, known_motion(kuka), "urscript"),
            "urscript export needs a UR robot; kuka_kr6_r700_sixx is KUKA");
  // The neutral formats take any robot.
  for (const Robot* r : {&abb, &kuka, &ur}) {
    EXPECT_NO_THROW(export_program(*r, known_motion(*r), "ros", kProgram));
    EXPECT_NO_THROW(export_program(*r, known_motion(*r), "csv", kProgram));
  }
}

TEST(ExportRefusal, UnknownFormat) {
  const Robot& ur = robot("ur10e");
  EXPECT_EQ(export_error(ur, known_motion(ur), "gcode"),
            "unknown export format \"gcode\"; supported: urscript, krl, rapid, ros, csv");
  EXPECT_TRUE(is_export_format("krl"));
  EXPECT_FALSE(is_export_format("KRL"));
  EXPECT_EQ(export_formats().size(), 5u);
}

TEST(ExportFormats, TheOrderSchemaOffersExactlyTheTableAndTheReport) {
  const YAML::Node schema = YAML::LoadFile(std::string(PIPEGRASP_SOURCE_DIR) + "/schemas/order.schema.yaml");
  std::vector<std::string> offered;
  for (const auto& name : schema["properties"]["export"]["items"]["enum"]) offered.push_back(name.as<std::string>());
  std::vector<std::string> table;
  for (const ExportFormat& format : export_formats()) table.emplace_back(format.name);
  table.emplace_back("report");
  EXPECT_EQ(offered, table);
}

TEST(ExportFormats, VendorFormatsRunOnTheirVendorsRobotsOnly) {
  const std::map<std::string, std::string> runs = {{"abb_irb2400_10", "rapid ros csv"},
                                                   {"kuka_kr6_r700_sixx", "krl ros csv"},
                                                   {"ur10e", "urscript ros csv"}};
  for (const auto& [name, formats] : runs) {
    std::string found;
    for (const ExportFormat& format : export_formats()) {
      if (robot_runs(robot(name), format)) found += (found.empty() ? "" : " ") + std::string(format.name);
    }
    EXPECT_EQ(found, formats) << name;
  }
  EXPECT_EQ(find_export_format("gcode"), nullptr);
}

TEST(ExportRefusal, OutsideTheControllerLimits) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    Motion m = known_motion(r);
    m.moves[4].q[2] = r.joints()[2].limit.upper + 1e-6;
    for (const std::string& format : formats_for(r)) {
      const std::string message = export_error(r, m, format);
      EXPECT_NE(
          message.find(format + " export: move 4 (carry) puts " + r.joints()[2].name + " at "),
          std::string::npos)
          << message;
      EXPECT_NE(message.find("outside the controller's limits"), std::string::npos) << message;
    }
    // Exactly at a limit is fine.
    m.moves[4].q[2] = r.joints()[2].limit.upper;
    for (const std::string& format : formats_for(r)) {
      EXPECT_NO_THROW(read_back(format, export_program(r, m, format, kProgram))) << name << format;
    }
  }
}

TEST(ExportRefusal, BadMotionIsRefusedBeforeWriting) {
  const Robot& ur = robot("ur10e");
  Motion m = known_motion(ur);
  m.moves[3].gripper_after = GripperAction::close;
  for (const std::string& format : formats_for(ur))
    EXPECT_NE(export_error(ur, m, format).find("wrong gripper event"), std::string::npos);
}

TEST(ExportRefusal, ProgramNames) {
  const Robot& ur = robot("ur10e");
  const Motion m = known_motion(ur);
  for (const std::string bad : {"", "1job", "job-7", "job 7", "main", "END", "Module",
                                "a_name_of_twenty_five_ch"
                                "x"}) {
    EXPECT_NE(export_error(ur, m, "urscript", bad).find("program name"), std::string::npos) << bad;
    EXPECT_THROW(check_program_name(bad), ExportError) << bad;
  }
  EXPECT_NO_THROW(check_program_name("a_name_of_twenty_four_ch"));
  EXPECT_EQ(program_name_from("fiab-2024/0117"), "fiab_2024_0117");
  EXPECT_EQ(program_name_from("0117"), "pg_0117");
  EXPECT_EQ(program_name_from("main"), "pg_main");
  EXPECT_EQ(program_name_from(""), "pg_");
  EXPECT_EQ(program_name_from("an_order_id_that_is_much_too_long").size(), 24u);
  for (const std::string text : {"fiab-2024/0117", "0117", "main", "", "ünïcode order"})
    EXPECT_NO_THROW(check_program_name(program_name_from(text))) << text;
}

TEST(ExportRefusal, GripperOutputTheControllerLacks) {
  kinematics::RobotLoadOptions options;
  options.allowed_root = PIPEGRASP_SOURCE_DIR;
  const Robot ur = Robot::load(source_path("tests/export/data/ur_output_9.yaml"), options);
  EXPECT_EQ(export_error(ur, known_motion(ur), "urscript"),
            "urscript export: gripper_output 9 of ur10e_output_9 is not a standard digital output "
            "of a UR controller (0 to 7)");
  EXPECT_NO_THROW(export_program(ur, known_motion(ur), "ros", kProgram));
}

TEST(ExportDeterminism, SameInputSameBytes) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    // A separately loaded robot and separately built motion: nothing may depend on addresses.
    kinematics::RobotLoadOptions options;
    options.allowed_root = PIPEGRASP_SOURCE_DIR;
    const Robot again = Robot::load(r.file(), options);
    for (const std::string& format : formats_for(r)) {
      const auto first = export_program(r, known_motion(r), format, kProgram);
      const auto second = export_program(again, known_motion(again), format, kProgram);
      ASSERT_EQ(first.size(), second.size());
      for (std::size_t f = 0; f < first.size(); ++f) {
        EXPECT_EQ(first[f].name, second[f].name);
        EXPECT_EQ(first[f].contents, second[f].contents) << name << " " << format;
        EXPECT_EQ(first[f].contents.back(), '\n');
      }
    }
  }
}

TEST(ExportDeterminism, NoNegativeZero) {
  const Robot& ur = robot("ur10e");
  Motion m = known_motion(ur);
  m.moves.back().q[3] = -1e-13;  // rounds to zero: must not print as -0.000000000
  const std::string csv = export_program(ur, m, "csv", kProgram)[0].contents;
  EXPECT_EQ(csv.find("-0.000000000"), std::string::npos);
  EXPECT_NE(csv.find(",0.000000000,"), std::string::npos);
}

}  // namespace
}  // namespace pipegrasp::exporter::test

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

const ProgramInfo kInfo = test_info();

// The name export_program gives kInfo's program in `format`.
std::string program_name(const std::string& format) {
  return program_name_for(*find_export_format(format), kInfo.order_id);
}

// The formats a robot can take: its vendor's and the two neutral ones.
std::vector<std::string> formats_for(const Robot& r) {
  switch (r.controller().vendor) {
    case ControllerConvention::Vendor::abb: return {"rapid", "ros", "ros1", "csv"};
    case ControllerConvention::Vendor::kuka: return {"krl", "ros", "ros1", "csv"};
    case ControllerConvention::Vendor::ur: return {"urscript", "ros", "ros1", "csv"};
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
  if (format == "ros1") return read_ros(contents(files, ".ros1.joint_trajectory.yaml"), true);
  if (format == "ros") return read_ros(contents(files, ".joint_trajectory.yaml"));
  return read_csv(contents(files, ".csv"));
}

bool vendor_format(const std::string& format) {
  return format == "urscript" || format == "krl" || format == "rapid";
}
bool in_degrees(const std::string& format) { return format == "krl" || format == "rapid"; }
bool is_ros(const std::string& format) { return format == "ros" || format == "ros1"; }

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
    if (!is_ros(format)) {
      const int gripper = move.gripper_after == GripperAction::close  ? 1
                          : move.gripper_after == GripperAction::open ? 0
                                                                      : -1;
      EXPECT_EQ(read.gripper_after, gripper);
    }
    EXPECT_NEAR(read.hold_s, move.hold_s, 1e-9);
    if (!vendor) {
      EXPECT_NEAR(read.time_s, move.time_from_start_s, 1e-9);
    }
    // The load changes exactly when the gripper closes (to gripper and pipe) and opens.
    if (vendor) {
      const double gripper = r.gripper_load().mass_kg;
      const double load = move.gripper_after == GripperAction::close  ? gripper + kInfo.payload_mass_kg
                          : move.gripper_after == GripperAction::open ? gripper
                                                                      : -1.0;
      EXPECT_NEAR(read.load_after_kg, load, 1e-9);
    }
  }
  if (!is_ros(format)) {
    EXPECT_EQ(program.initial_gripper, 0);  // starts open
  }
  if (vendor) {
    if (format == "rapid") {
      EXPECT_EQ(program.signal, conv.gripper_signal);
      EXPECT_EQ(program.entry, program_name(format) + "_run");
    } else {
      EXPECT_EQ(program.gripper_output, conv.gripper_output);
      EXPECT_EQ(program.entry, program_name(format));
    }
    EXPECT_EQ(program.name, program_name(format));
    EXPECT_NEAR(program.initial_load_kg, r.gripper_load().mass_kg, 1e-9);
    ASSERT_TRUE(program.tool.has_value());
    EXPECT_LE((program.tool->matrix() - r.flange_T_tcp().matrix()).cwiseAbs().maxCoeff(), 1e-6);
    if (format == "urscript") {
      ASSERT_TRUE(program.gravity.has_value());
      // 9.82 m/s² along the world's up direction, seen from the base.
      EXPECT_LE((*program.gravity - r.world_T_base().linear().transpose() * Eigen::Vector3d(0, 0, 9.82)).norm(), 1e-6);
    } else {
      ASSERT_TRUE(program.base_T_world.has_value());
      EXPECT_LE((program.base_T_world->matrix() - r.world_T_base().inverse().matrix()).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
  if (is_ros(format)) {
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
    const Motion motion = known_motion(r, {}, true);
    const std::filesystem::path dir = source_path("tests/export/golden/" + name);
    for (const std::string& format : formats_for(r)) {
      for (const ExportedFile& file : export_program(r, motion, format, kInfo)) {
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
  auto file = [](const std::string& format, const std::string& extension) {
    return program_name(format) + extension;
  };
  const auto homed = [](const Robot& r) { return known_motion(r, {}, true); };
  check_read_back(abb, homed(abb), "rapid", read_rapid(golden(abb.name(), file("rapid", ".mod"))));
  check_read_back(kuka, homed(kuka), "krl",
                  read_krl(golden(kuka.name(), file("krl", ".src")), golden(kuka.name(), file("krl", ".dat"))));
  check_read_back(ur, homed(ur), "urscript", read_urscript(golden(ur.name(), file("urscript", ".script"))));
  for (const Robot* r : {&abb, &kuka, &ur}) {
    check_read_back(*r, homed(*r), "ros", read_ros(golden(r->name(), file("ros", ".joint_trajectory.yaml"))));
    check_read_back(*r, homed(*r), "ros1",
                    read_ros(golden(r->name(), file("ros1", ".ros1.joint_trajectory.yaml")), true));
    check_read_back(*r, homed(*r), "csv", read_csv(golden(r->name(), file("csv", ".csv"))));
  }
}

TEST(ExportRoundTrip, EveryFormatReadsBackThroughTheFk) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    const Motion motion = known_motion(r);
    for (const std::string& format : formats_for(r)) {
      const auto files = export_program(r, motion, format, kInfo);
      ReadProgram program;
      ASSERT_NO_THROW(program = read_back(format, files)) << name << " " << format;
      check_read_back(r, motion, format, program);
    }
  }
}

TEST(ExportRoundTrip, AHomedJobReadsBackThroughTheFk) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    const Motion motion = known_motion(r, {}, true);
    for (const std::string& format : formats_for(r)) {
      ReadProgram program;
      ASSERT_NO_THROW(program = read_back(format, export_program(r, motion, format, kInfo))) << name << " " << format;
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
      const auto files = export_program(r, motion, format, kInfo);
      ReadProgram program;
      ASSERT_NO_THROW(program = read_back(format, files)) << name << " " << format;
      check_read_back(r, motion, format, program);
    }
  }
  const Robot& abb = robot("abb_irb2400_10");
  const std::string mod =
      export_program(abb, known_motion(abb, settings), "rapid", kInfo)[0].contents;
  EXPECT_NE(mod.find("MoveAbsJ jt4,vmax,z10,tGripper\\WObj:=wobjCell;"), std::string::npos) << mod;
  const Robot& ur = robot("ur10e");
  const std::string script =
      export_program(ur, known_motion(ur, settings), "urscript", kInfo)[0].contents;
  EXPECT_NE(script.find("r=0.0120)"), std::string::npos) << script;
}

TEST(ExportRoundTrip, FileNames) {
  const ProgramInfo info = test_info("cell-7");
  const Robot& kuka = robot("kuka_kr6_r700_sixx");
  const std::string krl = program_name_for(*find_export_format("krl"), "cell-7");
  EXPECT_EQ(krl.rfind("cell_7_", 0), 0u) << krl;
  EXPECT_EQ(krl.size(), 13u);
  const auto files = export_program(kuka, known_motion(kuka), "krl", info);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, krl + ".src");
  EXPECT_EQ(files[1].name, krl + ".dat");
  // Short ids are not cut, so every format names the program alike.
  EXPECT_EQ(export_program(kuka, known_motion(kuka), "ros", info)[0].name, krl + ".joint_trajectory.yaml");
  EXPECT_EQ(export_program(kuka, known_motion(kuka), "ros1", info)[0].name, krl + ".ros1.joint_trajectory.yaml");
  EXPECT_EQ(export_program(kuka, known_motion(kuka), "csv", info)[0].name, krl + ".csv");
  const Robot& ur = robot("ur10e");
  EXPECT_EQ(export_program(ur, known_motion(ur), "urscript", info)[0].name, krl + ".script");
  const Robot& abb = robot("abb_irb2400_10");
  EXPECT_EQ(export_program(abb, known_motion(abb), "rapid", info)[0].name, krl + ".mod");
}

TEST(ExportRoundTrip, HeaderNamesVersionOrderAndInputHash) {
  for (const std::string name : {"abb_irb2400_10", "kuka_kr6_r700_sixx", "ur10e"}) {
    const Robot& r = robot(name);
    for (const std::string& format : formats_for(r)) {
      for (const ExportedFile& file : export_program(r, known_motion(r), format, kInfo)) {
        // Within the first three lines (the first is MODULE NAME in RAPID, DEFDAT/DEF in KRL).
        std::istringstream in(file.contents);
        std::string head, line;
        for (int k = 0; k < 3 && std::getline(in, line); ++k) head += line + "\n";
        EXPECT_NE(head.find("written by pipegrasp 9.8.7"), std::string::npos) << file.name << "\n" << head;
        EXPECT_NE(head.find("order pipegrasp-job, input hash 0123456789abcdef0123456789abcdef"), std::string::npos)
            << file.name << "\n" << head;
      }
    }
  }
}

TEST(ExportRoundTrip, PayloadCentreOfGravityPerVendorConvention) {
  // RAPID: the pipe alone, centre of gravity in the tool frame (mm). KRL and URScript: gripper
  // and pipe together, in the flange frame: (1.5 kg · (0, 0, 55) + 0.75 kg · (10, −20, 30 + 165)) / 2.25 kg.
  const Robot& abb = robot("abb_irb2400_10");
  const std::string mod = export_program(abb, known_motion(abb), "rapid", kInfo)[0].contents;
  EXPECT_NE(mod.find("LOCAL PERS loaddata loadPipe:=[0.750,[10.000,-20.000,30.000],[1,0,0,0],0,0,0];"),
            std::string::npos) << mod;
  EXPECT_NE(mod.find("LOCAL PERS tooldata tGripper:=[TRUE,[[0.000,0.000,165.000],[1.000000000,0.000000000,"
                     "0.000000000,0.000000000]],[1.500,[0.000,0.000,55.000],[1,0,0,0],0,0,0]];"),
            std::string::npos) << mod;
  const Robot& kuka = robot("kuka_kr6_r700_sixx");
  const std::string src = export_program(kuka, known_motion(kuka), "krl", kInfo)[0].contents;
  EXPECT_NE(src.find("$LOAD={M 2.250,CM {X 3.333,Y -6.667,Z 101.667,A 0.0,B 0.0,C 0.0},J {X 0.0,Y 0.0,Z 0.0}}"),
            std::string::npos) << src;
  const Robot& ur = robot("ur10e");
  const std::string script = export_program(ur, known_motion(ur), "urscript", kInfo)[0].contents;
  EXPECT_NE(script.find("set_payload(2.250, [0.003333, -0.006667, 0.101667])"), std::string::npos) << script;
  EXPECT_NE(script.find("set_gravity([0.000000, 0.000000, -9.820000])"), std::string::npos) << script;  // inverted
}

TEST(ExportRefusal, RapidNeedsTheGrippersMass) {
  kinematics::RobotLoadOptions options;
  options.allowed_root = PIPEGRASP_SOURCE_DIR;
  // abb_massless.yaml gives no gripper.mass_kg: the schema's default, 0 kg.
  const Robot abb = Robot::load(source_path("tests/export/data/abb_massless.yaml"), options);
  EXPECT_EQ(abb.gripper_load().mass_kg, 0.0);
  try {
    export_program(abb, known_motion(abb), "rapid", kInfo);
    FAIL() << "exported a tool without mass";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("gives no gripper.mass_kg"), std::string::npos) << e.what();
  }
}

std::string export_error(const Robot& r, const Motion& m, const std::string& format,
                         const ProgramInfo& info = kInfo) {
  try {
    export_program(r, m, format, info);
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
    EXPECT_NO_THROW(export_program(*r, known_motion(*r), "ros", kInfo));
    EXPECT_NO_THROW(export_program(*r, known_motion(*r), "csv", kInfo));
  }
}

TEST(ExportRefusal, UnknownFormat) {
  const Robot& ur = robot("ur10e");
  EXPECT_EQ(export_error(ur, known_motion(ur), "gcode"),
            "unknown export format \"gcode\"; supported: urscript, krl, rapid, ros, ros1, csv");
  EXPECT_TRUE(is_export_format("krl"));
  EXPECT_FALSE(is_export_format("KRL"));
  EXPECT_EQ(export_formats().size(), 6u);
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
  const std::map<std::string, std::string> runs = {{"abb_irb2400_10", "rapid ros ros1 csv"},
                                                   {"kuka_kr6_r700_sixx", "krl ros ros1 csv"},
                                                   {"ur10e", "urscript ros ros1 csv"}};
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
      EXPECT_NO_THROW(read_back(format, export_program(r, m, format, kInfo))) << name << format;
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
  const ExportFormat& krl = *find_export_format("krl");
  const ExportFormat& rapid = *find_export_format("rapid");
  for (const std::string bad : {"", "1job", "job-7", "job 7", "main", "END", "Module",
                                "a_name_of_twenty_five_ch"
                                "x"}) {
    EXPECT_THROW(check_program_name(krl, bad), ExportError) << bad;
  }
  EXPECT_NO_THROW(check_program_name(krl, "a_name_of_twenty_four_ch"));
  EXPECT_NO_THROW(check_program_name(rapid, "a_name_of_twenty_eight_chars"));
  EXPECT_EQ(program_name_for(krl, "fiab-2024/0117").rfind("fiab_2024_0117_", 0), 0u);
  EXPECT_EQ(program_name_for(krl, "0117").rfind("pg_0117_", 0), 0u);
  EXPECT_EQ(program_name_for(krl, "main").rfind("main_", 0), 0u);
  EXPECT_EQ(program_name_for(krl, "").rfind("pg_", 0), 0u);
  // Orders that differ only beyond the cut get different names, within each limit.
  const std::string a = "nightly-pipe-assembly-order-000123-rev-a", b = "nightly-pipe-assembly-order-000123-rev-b";
  for (const ExportFormat& format : export_formats()) {
    const std::string na = program_name_for(format, a), nb = program_name_for(format, b);
    EXPECT_NE(na, nb) << format.name;
    EXPECT_EQ(na.size(), std::min<std::size_t>(format.max_name_length, a.size() + 7)) << format.name;
    EXPECT_EQ(na.rfind("nightly_pipe_", 0), 0u) << na;
    EXPECT_NO_THROW(check_program_name(format, na)) << format.name;
    EXPECT_EQ(program_name_for(format, a), na);  // deterministic
  }
  EXPECT_EQ(program_name_for(krl, a).size(), 24u);
  EXPECT_EQ(program_name_for(rapid, a).size() + std::string("_run").size(), 32u);
  for (const std::string text : {"fiab-2024/0117", "0117", "main", "", "ünïcode order", "end"})
    EXPECT_NO_THROW(check_program_name(krl, program_name_for(krl, text))) << text;
}

TEST(ExportRefusal, GripperOutputTheControllerLacks) {
  kinematics::RobotLoadOptions options;
  options.allowed_root = PIPEGRASP_SOURCE_DIR;
  const Robot ur = Robot::load(source_path("tests/export/data/ur_output_9.yaml"), options);
  EXPECT_EQ(export_error(ur, known_motion(ur), "urscript"),
            "urscript export: gripper_output 9 of ur10e_output_9 is not a standard digital output "
            "of a UR controller (0 to 7)");
  EXPECT_NO_THROW(export_program(ur, known_motion(ur), "ros", kInfo));
}

TEST(ExportDeterminism, SameInputSameBytes) {
  for (const std::string& name : kRobots) {
    const Robot& r = robot(name);
    // A separately loaded robot and separately built motion: nothing may depend on addresses.
    kinematics::RobotLoadOptions options;
    options.allowed_root = PIPEGRASP_SOURCE_DIR;
    const Robot again = Robot::load(r.file(), options);
    for (const std::string& format : formats_for(r)) {
      const auto first = export_program(r, known_motion(r), format, kInfo);
      const auto second = export_program(again, known_motion(again), format, kInfo);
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
  const std::string csv = export_program(ur, m, "csv", kInfo)[0].contents;
  EXPECT_EQ(csv.find("-0.000000000"), std::string::npos);
  EXPECT_NE(csv.find(",0.000000000,"), std::string::npos);
}

}  // namespace
}  // namespace pipegrasp::exporter::test

namespace pipegrasp::exporter::test {
namespace {

// The known motion on a rail: the carriage travels 0.5 m by the release, and home (arm at its
// home pose, carriage at 0) comes twice at each end, the carriage travelling between them.
Motion rail_motion(const Robot& on_rail) {
  MotionPlan plan;
  const Motion arm = known_motion(robot(on_rail.name()), {}, true);
  auto with_carriage = [](const Joints& q, double carriage_m) {
    Joints x(7);
    for (std::size_t j = 0; j < 6; ++j) x[j] = q[j];
    x[6] = carriage_m;
    return x;
  };
  std::size_t carry = 0;
  for (const Move& move : arm.moves) {
    const double s = 0.1 * static_cast<double>(carry);
    switch (move.kind) {
      case MoveKind::home: plan.home = with_carriage(move.q, 0.0); break;
      case MoveKind::pre_grasp: plan.pre_grasp = with_carriage(move.q, 0.1); break;
      case MoveKind::approach: plan.approach.push_back(with_carriage(move.q, 0.1)); break;
      case MoveKind::grasp:
      case MoveKind::carry:
      case MoveKind::release: plan.path.push_back(with_carriage(move.q, 0.1 + s)); ++carry; break;
      case MoveKind::retreat: plan.retreat.push_back(with_carriage(move.q, 0.5)); break;
    }
  }
  return build_motion(on_rail, plan);
}

Robot on_rail(const std::string& name) {
  kinematics::LinearAxis axis;
  axis.name = "fiab_rail";
  axis.limit = {-1.0, 2.0, 1.0};
  axis.max_acceleration_m_s2 = 2.0;
  return robot(name).on_rail(axis);
}

TEST(RailPrograms, EveryFormatCarriesTheCarriageAndTheReadersAgree) {
  for (const std::string name : {"abb_irb2400_10", "kuka_kr6_r700_sixx"}) {
    SCOPED_TRACE(name);
    const Robot robot = on_rail(name);
    const Motion motion = rail_motion(robot);
    ASSERT_EQ(motion.moves[0].kind, MoveKind::home);
    ASSERT_EQ(motion.moves[1].kind, MoveKind::home);
    EXPECT_EQ(motion.moves[1].q[6], 0.1);  // home beside the pre-grasp
    EXPECT_EQ(motion.moves.back().q[6], 0.0);
    EXPECT_EQ(motion.moves[motion.moves.size() - 2].q[6], 0.5);
    const bool abb = name == "abb_irb2400_10";
    std::map<std::string, ReadProgram> read;
    if (abb) {
      read["rapid"] = read_rapid(export_program(robot, motion, "rapid", kInfo)[0].contents);
    } else {
      const auto files = export_program(robot, motion, "krl", kInfo);
      read["krl"] = read_krl(files[0].contents, files[1].contents);
    }
    const std::string ros = export_program(robot, motion, "ros", kInfo)[0].contents;
    read["ros"] = read_ros(ros);
    read["csv"] = read_csv(export_program(robot, motion, "csv", kInfo)[0].contents);
    EXPECT_EQ(read["ros"].joint_names.back(), "fiab_rail");
    for (const auto& [format, program] : read) {
      SCOPED_TRACE(format);
      const double scale = format == "rapid" || format == "krl" ? 1e-3 : 1.0;
      ASSERT_EQ(program.moves.size(), motion.moves.size());
      for (std::size_t k = 0; k < motion.moves.size(); ++k) {
        ASSERT_TRUE(program.moves[k].carriage) << "move " << k;
        EXPECT_NEAR(*program.moves[k].carriage * scale, motion.moves[k].q[6], 1e-12) << "move " << k;
      }
    }
  }
}

TEST(RailPrograms, UrscriptRefusesAMovingCarriageAndLockedCarriagesAreWrittenAsConstants) {
  const Robot ur = on_rail("ur10e");
  EXPECT_THROW(
      {
        try {
          export_program(ur, rail_motion(ur), "urscript", kInfo);
        } catch (const ExportError& e) {
          EXPECT_NE(std::string(e.what()).find("drives no rail"), std::string::npos) << e.what();
          throw;
        }
      },
      ExportError);
  // The same job on a locked carriage: six joints, the position in the program info.
  ProgramInfo info = kInfo;
  info.locked_carriage = ProgramInfo::LockedCarriage{"fiab_rail", 1.25};
  const Robot& abb = robot("abb_irb2400_10");
  const ReadProgram rapid = read_rapid(export_program(abb, known_motion(abb), "rapid", info)[0].contents);
  for (const ReadMove& move : rapid.moves) EXPECT_EQ(move.carriage, 1250.0);
  const ReadProgram csv = read_csv(export_program(abb, known_motion(abb), "csv", info)[0].contents);
  for (const ReadMove& move : csv.moves) EXPECT_EQ(move.carriage, 1.25);
  // Without a rail: no carriage anywhere but KRL's E1, which is 0.
  const ReadProgram plain = read_rapid(export_program(abb, known_motion(abb), "rapid", kInfo)[0].contents);
  for (const ReadMove& move : plain.moves) EXPECT_FALSE(move.carriage);
}

TEST(RailPrograms, ACarriageOutsideTheTravelIsRefused) {
  const Robot robot = on_rail("abb_irb2400_10");
  Motion motion = rail_motion(robot);
  motion.moves[3].q[6] = 2.5;
  EXPECT_THROW(export_program(robot, motion, "rapid", kInfo), ExportError);
}

}  // namespace
}  // namespace pipegrasp::exporter::test

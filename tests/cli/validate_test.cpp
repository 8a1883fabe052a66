// The command line on bad input: each case exits 2 with one clear message on stderr, writes
// nothing, and neither crashes nor hangs (every run is bounded by `timeout`).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string out, err;
};

using pipegrasp::cli_test::read_file;

std::set<fs::path> tree(const fs::path& dir) {
  std::set<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) files.insert(entry.path());
  return files;
}

class Validate : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() /
            ("pipegrasp-cli-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    jobs_ = work_ / "jobs";
    pipegrasp::cli_test::copy_robots_and_cells(jobs_);
    base_ = read_file(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml");
  }
  void TearDown() override { fs::remove_all(work_); }

  RunResult run(const std::string& args) {
    const fs::path out = work_ / "stdout.txt", err = work_ / "stderr.txt";
    RunResult result;
    result.status = pipegrasp::cli_test::run_pipegrasp(work_, args, 30);
    result.out = read_file(out);
    result.err = read_file(err);
    fs::remove(out);
    fs::remove(err);
    return result;
  }

  // Writes `text` as jobs/<name>, runs validate on it and checks the bad-input contract.
  std::string refused(const std::string& text, const std::string& name = "order.yaml") {
    std::ofstream(jobs_ / name, std::ios::binary) << text;
    const auto before = tree(work_);
    const RunResult r = run("validate jobs/" + name);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(tree(work_), before) << "validate wrote files";
    return r.err;
  }

  // The shipped Pipe1 order with `from` replaced by `to` (which must occur once).
  std::string edited(const std::string& from, const std::string& to) {
    const auto at = base_.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    EXPECT_EQ(base_.find(from, at + 1), std::string::npos) << from << " is not unique";
    std::string text = base_;
    return text.replace(at, from.size(), to);
  }

  fs::path work_, jobs_;
  std::string base_;
};

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE((haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST_F(Validate, AcceptsTheShippedOrders) {
  for (const char* pipe : {"pipe1.yaml", "pipe2.yaml", "pipe3.yaml"}) {
    fs::copy(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / pipe, jobs_ / pipe);
  }
  const RunResult r = run("validate jobs/pipe1.yaml jobs/pipe2.yaml jobs/pipe3.yaml");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_HAS(r.out, "jobs/pipe1.yaml: ok: order pipe1-fiab, 6 sections");
  EXPECT_HAS(r.out, "jobs/pipe3.yaml: ok: order pipe3-fiab, 8 sections");
}

TEST_F(Validate, MissingRequiredField) {
  EXPECT_HAS(refused(edited("cell: cells/fiab.yaml\n", "")),
             "jobs/order.yaml:4:1: (file): missing required field 'cell'");
}

TEST_F(Validate, WrongType) {
  EXPECT_HAS(refused(edited("od_mm: 12, id_mm: 10, material: copper}\n    - {id: S2",
                            "od_mm: twelve, id_mm: 10, material: copper}\n    - {id: S2")),
             "pipe.sections[0].od_mm: expected a number, got a string 'twelve'");
}

TEST_F(Validate, UnknownFieldWithHint) {
  EXPECT_HAS(refused(edited("grid: {len_step_mm: 1", "grid: {len_stp_mm: 1")),
             "grid.len_stp_mm: unknown field 'len_stp_mm' (did you mean 'len_step_mm'?)");
}

TEST_F(Validate, NonFiniteAndNonPositiveNumbers) {
  EXPECT_HAS(refused(edited("density_kg_m3: 8960", "density_kg_m3: .nan")),
             "pipe.materials[0].density_kg_m3: expected a finite number, got '.nan'");
  EXPECT_HAS(refused(edited("{id: N2, xyz_mm: [200, 0, 0]}", "{id: N2, xyz_mm: [.inf, 0, 0]}")),
             "pipe.nodes[1].xyz_mm[0]: expected a finite number, got '.inf'");
  EXPECT_HAS(refused(edited("from: N1, to: N2, od_mm: 12", "from: N1, to: N2, od_mm: -12")),
             "pipe.sections[0].od_mm: expected a value > 0, got -12");
  EXPECT_HAS(refused(edited("from: N1, to: N2, od_mm: 12, id_mm: 10", "from: N1, to: N2, od_mm: 12, id_mm: 0")),
             "pipe.sections[0].id_mm: expected a value > 0, got 0");
  EXPECT_HAS(refused(edited("grid: {len_step_mm: 1", "grid: {len_step_mm: 0")),
             "grid.len_step_mm: expected a value > 0, got 0");
}

TEST_F(Validate, OuterDiameterNotAboveInner) {
  EXPECT_HAS(refused(edited("from: N1, to: N2, od_mm: 12, id_mm: 10", "from: N1, to: N2, od_mm: 12, id_mm: 12")),
             "pipe.sections[0]: section 'S1': outer diameter 12 mm must exceed inner diameter 12 mm");
}

TEST_F(Validate, UnknownNode) {
  EXPECT_HAS(refused(edited("{id: S6, from: N6, to: N7", "{id: S6, from: N6, to: N70")),
             "pipe.sections[5]: section 'S6': to names unknown node 'N70'");
}

TEST_F(Validate, DuplicateIds) {
  EXPECT_HAS(refused(edited("{id: N7,", "{id: N6,")),
             "pipe.nodes[6]: duplicate node id 'N6'");
  EXPECT_HAS(refused(edited("{id: S6,", "{id: S5,")),
             "pipe.sections[5]: duplicate section id 'S5'");
}

TEST_F(Validate, DisconnectedPipe) {
  EXPECT_HAS(refused(edited("{id: S6, from: N6, to: N7,", "{id: S6, from: N7, to: N5b,")
                         .replace(base_.find("  sections:"), 0, "    - {id: N5b, xyz_mm: [300, -300, 400]}\n")),
             "the pipe is not connected: section 'S6' is not joined to section 'S1'");
}

TEST_F(Validate, ZeroLengthSection) {
  EXPECT_HAS(refused(edited("{id: N7, xyz_mm: [200, -200, 250]}", "{id: N7, xyz_mm: [200, -200, 150]}")),
             "section 'S6' has zero length (N6 and N7 coincide)");
}

TEST_F(Validate, TrajectoryTooShort) {
  const auto start = base_.find("trajectory:\n");
  const auto end = base_.find("grid:");
  std::string text = base_;
  text.replace(start, end - start, "trajectory:\n  - {position_mm: [0, 0, 0], rpy_deg: [0, 0, 0]}\n");
  EXPECT_HAS(refused(text), "trajectory: expected at least 2 entries, got 1");
}

TEST_F(Validate, QuaternionNotUnit) {
  EXPECT_HAS(refused(edited("{position_mm: [1200, -650, 616], rpy_deg: [0, 0, 0]}",
                            "{position_mm: [1200, -650, 616], quaternion_wxyz: [1, 0.5, 0, 0]}")),
             "trajectory[0].quaternion_wxyz: expected a unit quaternion (norm within 1e-6 of 1), got norm 1.11803399");
}

TEST_F(Validate, ReferencedFiles) {
  EXPECT_HAS(refused(edited("robot: robots/abb_irb2400_10.yaml", "robot: robots/none.yaml")),
             "robot: file not found: 'robots/none.yaml'");
  EXPECT_HAS(refused(edited("robot: robots/abb_irb2400_10.yaml", "robot: ../../etc/passwd")),
             "robot: path '../../etc/passwd' leaves the allowed directory");
  EXPECT_HAS(refused(edited("cell: cells/fiab.yaml", "cell: /etc/passwd")),
             "cell: path '/etc/passwd' leaves the allowed directory");
}

TEST_F(Validate, UnsafeOrderId) {
  EXPECT_HAS(refused(edited("id: pipe1-fiab", "id: ../../pipe1")),
             "id: expected a safe file name");
  EXPECT_HAS(refused(edited("id: pipe1-fiab", "id: \"pipe 1\"")), "id: expected a safe file name");
}

TEST_F(Validate, EmptyGarbageAndSyntax) {
  EXPECT_HAS(refused(""), "jobs/order.yaml:1:1: (file): empty file: expected a YAML mapping");
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) % 256);
  EXPECT_HAS(refused(garbage), "jobs/order.yaml:1:1: (file): not a UTF-8 text file (binary data at byte");
  EXPECT_HAS(refused(edited("grid: {len_step_mm: 1, phi_step_deg: 1}", "grid: {len_step_mm: 1, phi_step_deg: 1")),
             "grid: YAML syntax error");
}

TEST_F(Validate, DeepNesting) {
  EXPECT_HAS(refused("id: " + std::string(5000, '[') + std::string(5000, ']') + "\n"),
             "jobs/order.yaml");
  std::string block = "id: x\nrobot:\n";
  for (int i = 1; i < 100; ++i) block += std::string(static_cast<std::size_t>(i), ' ') + "- \n";
  EXPECT_HAS(refused(block), "nested deeper than 64 levels");
}

TEST_F(Validate, AbsurdSizesAreRefusedByTheStatedLimit) {
  std::string text = base_.substr(0, base_.find("  sections:\n")) + "  sections:\n";
  for (int i = 0; i < 100000; ++i) {
    text += "    - {id: S" + std::to_string(i) + ", from: N1, to: N2, od_mm: 12, id_mm: 10, material: copper}\n";
  }
  text += base_.substr(base_.find("trajectory:"));
  EXPECT_HAS(refused(text), "pipe.sections: expected at most 1000 entries, got 100000");
}

TEST_F(Validate, FileErrors) {
  const RunResult missing = run("validate jobs/none.yaml");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "jobs/none.yaml:1:1: (file): file not found\n");
  const RunResult dir = run("validate jobs");
  EXPECT_EQ(dir.status, 2);
  EXPECT_EQ(dir.err, "jobs:1:1: (file): is a directory, expected a YAML file\n");
  const RunResult usage = run("validate");
  EXPECT_EQ(usage.status, 2);
  EXPECT_HAS(usage.err, "ORDER is required");
  const RunResult help = run("validate --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_HAS(help.out, "validate");
}

// Every message has the one form FILE:LINE:COL: field.path: what was expected.
const std::regex kMessageForm(R"(^[^\n]+:[0-9]+:[0-9]+: [^ \n]+: [^\n]+\n$)");

TEST_F(Validate, OneByteFilesAreRefusedAtOnce) {
  // yaml-cpp 0.7.0's LoadAll never returns on these; validate must answer within its timeout.
  for (const char* text : {",", "]", "}", "--- ,", "id: x\n---\n,\n"}) {
    const std::string message = refused(text);
    EXPECT_HAS(message, "YAML syntax error: ");
    EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
  }
}

TEST_F(Validate, FileLevelProblemsAreInTheOneForm) {
  for (const std::string& text : {std::string(), std::string("# nothing\n"), std::string("- 1\n"),
                                  std::string("just a string\n"), std::string("id: a\n---\nid: b\n"),
                                  std::string("\xff\xfe\x00")}) {
    const std::string message = refused(text);
    EXPECT_HAS(message, "jobs/order.yaml:1:1: (file): ");
    EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
  }
  fs::create_directories(jobs_ / "dir.yaml");
  const RunResult dir = run("validate jobs/dir.yaml");
  EXPECT_EQ(dir.status, 2);
  EXPECT_EQ(dir.err, "jobs/dir.yaml:1:1: (file): is a directory, expected a YAML file\n");
}

TEST_F(Validate, DuplicateKeysAreRefusedAtTheSecond) {
  EXPECT_HAS(refused(edited("id: pipe1-fiab\n", "id: pipe1-fiab\nid: other\n")),
             "id: duplicate key 'id': it is already given at line");
  EXPECT_HAS(refused(edited("safety_distance_mm: 10", "safety_distance_mm: 10, safety_distance_mm: 0")),
             "collision.safety_distance_mm: duplicate key 'safety_distance_mm'");
}

TEST_F(Validate, ControlCharactersAreRefusedOrEscaped) {
  // A NUL inside a path string would otherwise cut the path at the NUL.
  std::string message = refused(edited("robot: robots/abb_irb2400_10.yaml", "robot: \"robots/abb_irb2400_10.yaml\\0x\""));
  EXPECT_HAS(message, "robot: expected text without control characters, got U+0000 after 'robots/abb_irb2400_10.yaml'");
  // A line break in an id is shown escaped: the message stays one line.
  message = refused(edited("id: pipe1-fiab", "id: \"pipe1\\nfiab\""));
  EXPECT_HAS(message, "id: expected a safe file name");
  EXPECT_HAS(message, "pipe1\\nfiab");
  EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
}

TEST_F(Validate, AReferenceToTheWrongKindOfFileIsReportedAtTheReference) {
  const std::string message = refused(edited("robot: robots/abb_irb2400_10.yaml", "robot: robots/urdf/abb_irb2400.urdf"));
  EXPECT_HAS(message, "jobs/order.yaml:6:8: robot: expected a robot file, but 'robots/urdf/abb_irb2400.urdf' is not one: ");
  EXPECT_HAS(message, "abb_irb2400.urdf:");
  EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
  EXPECT_HAS(refused(edited("cell: cells/fiab.yaml", "cell: robots/urdf/abb_irb2400.urdf")),
             "cell: expected a cell file, but 'robots/urdf/abb_irb2400.urdf' is not one: ");
}

TEST_F(Validate, AnUnknownNameInAllowedCollisionsHasItsPosition) {
  std::string cell = read_file(jobs_ / "cells" / "fiab.yaml");
  const auto at = cell.find("allowed_collisions:");
  ASSERT_NE(at, std::string::npos);
  const auto entry = cell.find("- [", at);
  ASSERT_NE(entry, std::string::npos);
  const auto comma = cell.find(',', entry);
  cell.replace(comma, 1, "_typo,");
  std::ofstream(jobs_ / "cells" / "fiab.yaml", std::ios::binary) << cell;
  const std::string message = refused(base_);
  EXPECT_HAS(message, "jobs/cells/fiab.yaml:");
  EXPECT_HAS(message, ": allowed_collisions[0][0]: '");
  EXPECT_HAS(message, "_typo' is neither an obstacle");
  EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;
}

}  // namespace

// What the robot and the cell can do, checked before any work: a program its controller cannot
// run, a pipe the gripper cannot hold anywhere, a base inside the cell.
TEST_F(Validate, ExportTheRobotsControllerCannotRunIsRefusedAndRunWritesNothing) {
  const std::string text = edited("export: [rapid, csv, report]", "export: [csv, krl]");
  EXPECT_HAS(refused(text), "jobs/order.yaml:45:15: export[1]: krl export needs a KUKA robot; abb_irb2400_10 is ABB");
  const auto before = tree(work_);
  const RunResult r = run("run jobs/order.yaml --out out --cache off");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_HAS(r.err, "export[1]: krl export needs a KUKA robot");
  EXPECT_FALSE(fs::exists(work_ / "out" / "pipe1-fiab" / "result.json"));
}

TEST_F(Validate, PipeTheGripperCannotHoldAnywhereIsRefusedAtTheSections) {
  std::string text = base_;
  const std::string narrow = "od_mm: 12, id_mm: 10";
  for (std::size_t at; (at = text.find(narrow)) != std::string::npos;) text.replace(at, narrow.size(), "od_mm: 22, id_mm: 20");
  EXPECT_HAS(refused(text), "pipe.sections: no section fits the gripper of abb_irb2400_10, which closes on 6 to 20 mm OD "
                            "(S1 22 mm, S2 22 mm, S3 22 mm, S4 22 mm, S5 22 mm, S6 22 mm)");
}

TEST_F(Validate, BaseInsideAnObstacleIsRefusedAtTheMount) {
  std::string cell = read_file(jobs_ / "cells" / "fiab.yaml");
  cell.replace(cell.find("position_mm: [2000, 0, 2250]"), 28, "position_mm: [2000, 0, 2300]");
  cell.replace(cell.find("[rail, base_link]"), 17, "[floor, base_link]");
  std::ofstream(jobs_ / "cells" / "high.yaml") << cell;
  EXPECT_HAS(refused(edited("cell: cells/fiab.yaml", "cell: cells/high.yaml")),
             "jobs/cells/high.yaml:11:3: robot_mount: the base of robot abb_irb2400_10 collides with the cell in every "
             "configuration: base_link vs rail (intersecting)");
}

namespace {

// The rail: a carriage the cell cannot have, a locked position off the rail, a free carriage a
// UR controller cannot drive; each refused at the order's field.
TEST_F(Validate, CarriageSettingsTheCellOrControllerCannotHaveAreRefusedAtTheField) {
  const std::string outside = edited("export: [rapid, csv, report]", "carriage: {locked_mm: 5000}\nexport: [rapid, csv, report]");
  const std::string message = refused(outside);
  EXPECT_HAS(message, "jobs/order.yaml:45:11: carriage: the carriage is locked at 5000 mm, outside the travel [-1000, 3400] mm");
  EXPECT_TRUE(std::regex_match(message, kMessageForm)) << message;

  std::string on_bench = edited("cell: cells/fiab.yaml", "cell: cells/bench.yaml");
  on_bench.replace(on_bench.find("export: [rapid"), 0, "carriage: {free: {}}\n");
  EXPECT_HAS(refused(on_bench), "carriage: cell bench has no rail, so its robot's mount cannot travel");

  std::string ur = edited("robot: robots/abb_irb2400_10.yaml", "robot: robots/ur10e.yaml");
  ur.replace(ur.find("export: [rapid, csv, report]"), 28, "carriage: {free: {}}\nexport: [urscript, csv]");
  EXPECT_HAS(refused(ur), "export[0]: urscript cannot carry a free carriage: a UR controller drives no rail");

  // Both at once is neither form.
  EXPECT_HAS(refused(edited("export: [rapid, csv, report]", "carriage: {locked_mm: 0, free: {}}\nexport: [rapid, csv, report]")),
             "carriage");
}

}  // namespace

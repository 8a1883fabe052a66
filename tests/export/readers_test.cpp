// The readers are the syntax checkers of the tests, so they must refuse broken programs: each
// case takes a valid exported program, breaks one rule and expects the reader to throw.

#include "readers.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "export/program.hpp"
#include "test_support.hpp"

namespace pipegrasp::exporter::test {
namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: \"" + from + "\" not found");
  return text.replace(at, from.size(), to);
}

struct Case {
  std::string what, from, to;
};

const ProgramInfo kInfo = test_info("job");
std::string name_in(const std::string& format) { return program_name_for(*find_export_format(format), "job"); }

void expect_refused(const std::function<void(const std::string&)>& read, const std::string& valid,
                    const std::vector<Case>& cases) {
  ASSERT_NO_THROW(read(valid));
  for (const Case& c : cases) {
    const std::string broken = replaced(valid, c.from, c.to);
    EXPECT_THROW(read(broken), std::runtime_error) << c.what;
  }
}

TEST(ExportReaders, UrscriptReaderRefusesBrokenPrograms) {
  const auto& r = robot("ur10e");
  const std::string valid = export_program(r, known_motion(r), "urscript", kInfo)[0].contents;
  const std::string def = "def " + name_in("urscript") + "():\n";
  expect_refused(
      [](const std::string& t) { read_urscript(t); }, valid,
      {{"no end", "\nend\n", "\n"},
       {"statement outside def", def, "sleep(1.0)\n" + def},
       {"payload while moving", "  # move 4", "  set_payload(1.0, [0.0, 0.0, 0.0])\n  # move 4"},
       {"tcp after the first move", "  # move 4", "  set_tcp(p[0.0, 0.0, 0.1, 0.0, 0.0, 0.0])\n  # move 4"},
       {"payload before the wait", "  sleep(0.500)\n  set_payload", "  set_payload(1.0, [0.0, 0.0, 0.0])\n  sleep(0.500)\n  set_payload"},
       {"unknown statement", "  sleep(0.500)\n", "  sleeep(0.500)\n"},
       {"five joints", "movej([0.312345679, ", "movej(["},
       {"zero speed", "v=0.523599", "v=0"},
       {"gripper after a blended move", "-0.867890123], a=2.094395, v=0.523599, r=0.0000)\n  set",
        "-0.867890123], a=2.094395, v=0.523599, r=0.0100)\n  set"},
       {"second def", "end\n", "end\ndef job2():\nend\n"},
       {"wait without gripper", "  # move 4", "  sleep(1.0)\n  # move 4"}});
}

TEST(ExportReaders, KrlReaderRefusesBrokenPrograms) {
  const auto& r = robot("kuka_kr6_r700_sixx");
  const auto files = export_program(r, known_motion(r), "krl", kInfo);
  const std::string src = files[0].contents, dat = files[1].contents;
  expect_refused([&](const std::string& t) { read_krl(t, dat); }, src,
                 {{"no END", "\nEND\n", "\n"},
                  {"undeclared point", "PTP XP4\n", "PTP XP44\n"},
                  {"point used twice", "PTP XP4\n", "PTP XP3\n"},
                  {"output in the advance run", "WAIT SEC 0\n$OUT[1]=TRUE", "$OUT[1]=TRUE"},
                  {"exact stop missing at grasp", "PTP XP3\n", "$APO.CPTP=10\nPTP XP3 C_PTP\n"},
                  {"override out of range", "$VEL_AXIS[3]=25", "$VEL_AXIS[3]=250"},
                  {"missing ACC", "$ACC_AXIS[6]=25\n", ""},
                  {"LIN is not written", "PTP XP5\n", "LIN XP5\n"},
                  {"BAS after overrides", "BAS(#INITMOV,0)\n$VEL_AXIS[1]=25\n",
                   "$VEL_AXIS[1]=25\nBAS(#INITMOV,0)\n"},
                  {"load in the advance run", "PTP XP4\n", "PTP XP4\n$LOAD={M 1.0,CM {X 0.0,Y 0.0,Z 0.0,A 0.0,B 0.0,C 0.0},J {X 0.0,Y 0.0,Z 0.0}}\n"},
                  {"tool after the first move", "PTP XP4\n", "PTP XP4\n$TOOL={X 0.0,Y 0.0,Z 1.0,A 0.0,B 0.0,C 0.0}\n"},
                  {"turned load frame", "A 0.0,B 0.0,C 0.0},J", "A 5.0,B 0.0,C 0.0},J"}});
  expect_refused([&](const std::string& t) { read_krl(src, t); }, dat,
                 {{"no ENDDAT", "ENDDAT\n", ""},
                  {"other name", "DEFDAT " + name_in("krl") + "\n", "DEFDAT jab\n"},
                  {"external axis", "E6 0.0}\n", "E6 1.0}\n"},
                  {"five axes", "A1 17.896089,", ""},
                  {"declared twice", "DECL E6AXIS XP2=", "DECL E6AXIS XP1="}});
}

TEST(ExportReaders, RapidReaderRefusesBrokenPrograms) {
  const auto& r = robot("abb_irb2400_10");
  const std::string valid = export_program(r, known_motion(r), "rapid", kInfo)[0].contents;
  const std::string proc = "  PROC " + name_in("rapid") + "_run()\n";
  expect_refused(
      [](const std::string& t) { read_rapid(t); }, valid,
      {{"no ENDMODULE", "ENDMODULE\n", ""},
       {"no ENDPROC", "  ENDPROC\n", ""},
       {"undeclared target", "MoveAbsJ jt4,", "MoveAbsJ jt44,"},
       {"unknown zone", "MoveAbsJ jt4,vmax,fine", "MoveAbsJ jt4,vmax,z7"},
       {"unknown speed", "MoveAbsJ jt4,vmax", "MoveAbsJ jt4,v123"},
       {"SetDO after a zone", "MoveAbsJ jt3,vmax,fine", "MoveAbsJ jt3,vmax,z10"},
       {"external axes past eax_a", "[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];\n  LOCAL CONST jointtarget jt2",
        "[9E+09,0,9E+09,9E+09,9E+09,9E+09]];\n  LOCAL CONST jointtarget jt2"},
       {"global data", "  LOCAL CONST jointtarget jt2", "  CONST jointtarget jt2"},
       {"main", proc, "  PROC main()\n"},
       {"data in a routine", proc,
        proc + "  LOCAL CONST jointtarget jx:=[[0,0,0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];\n"},
       {"missing semicolon", "WaitTime 0.500;", "WaitTime 0.500"},
       {"undeclared tool", "MoveAbsJ jt4,vmax,fine,tGripper", "MoveAbsJ jt4,vmax,fine,tool0"},
       {"undeclared load", "GripLoad loadPipe;", "GripLoad loadBox;"},
       {"tool without mass", "]],[1.500,", "]],[0.000,"},
       {"move before GripLoad", "    GripLoad load0;\n    SetDO", "    SetDO"},
       {"second signal", "SetDO doGripper1,1;", "SetDO doGripper2,1;"}});
}

TEST(ExportReaders, RosAndCsvReadersRefuseBrokenFiles) {
  const auto& r = robot("ur10e");
  const Motion m = known_motion(r);
  const std::string yaml = export_program(r, m, "ros", kInfo)[0].contents;
  expect_refused(
      [](const std::string& t) { read_ros(t); }, yaml,
      {{"time goes back", "{sec: 0, nanosec: 438000000}", "{sec: 0, nanosec: 0}"},
       {"nanosec too large", "{sec: 0, nanosec: 438000000}", "{sec: 0, nanosec: 1438000000}"},
       {"unknown field", "    time_from_start: {sec: 0, nanosec: 438000000}",
        "    velocity: []\n    time_from_start: {sec: 0, nanosec: 438000000}"},
       {"five positions", "positions: [0.312345679, ", "positions: ["},
       {"ROS 1 seq", "header:\n", "header:\n  seq: 0\n"},
       {"ROS 1 time", "{sec: 0, nanosec: 438000000}", "{secs: 0, nsecs: 438000000}"},
       {"no header", "header:\n  stamp: {sec: 0, nanosec: 0}\n  frame_id: \"\"\n", ""}});
  const std::string yaml1 = export_program(r, m, "ros1", kInfo)[0].contents;
  expect_refused(
      [](const std::string& t) { read_ros(t, true); }, yaml1,
      {{"no seq", "  seq: 0\n", ""},
       {"ROS 2 time", "{secs: 0, nsecs: 438000000}", "{sec: 0, nanosec: 438000000}"},
       {"nsecs too large", "{secs: 0, nsecs: 438000000}", "{secs: 0, nsecs: 1438000000}"}});
  const std::string csv = export_program(r, m, "csv", kInfo)[0].contents;
  expect_refused([](const std::string& t) { read_csv(t); }, csv,
                 {{"header", "q6_rad,gripper", "q6,gripper"},
                  {"gripper changes while moving", "-0.791101000,1\n", "-0.791101000,0\n"},
                  {"time goes back", "\n1.689000,", "\n0.689000,"},
                  {"seven columns", ",-0.867890123,0\n", ",0\n"},
                  {"no final newline", "0.000000000,0\n", "0.000000000,0"},
                  {"comment after the header", "gripper\n", "gripper\n# note\n"}});
}

}  // namespace
}  // namespace pipegrasp::exporter::test

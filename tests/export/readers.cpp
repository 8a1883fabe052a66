#include "readers.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pipegrasp::exporter::test {

namespace {

// A decimal number as the exporters write it (no exponent, no '+').
const std::string kNum = "(-?[0-9]+(?:\\.[0-9]+)?)";
const std::string kName = "([A-Za-z][A-Za-z0-9_]*)";

std::string repeat_joined(const std::string& item, int count, const std::string& separator) {
  std::string out;
  for (int i = 0; i < count; ++i) out += (i ? separator : "") + item;
  return out;
}

// Lines of a text file that must end in '\n' and contain no '\r' or tab.
std::vector<std::string> lines_of(const std::string& text, const std::string& file) {
  if (text.empty() || text.back() != '\n')
    throw std::runtime_error(file + ": does not end in a newline");
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_of("\r\t") != std::string::npos)
      throw std::runtime_error(file + ":" + std::to_string(lines.size() + 1) + ": CR or tab");
    lines.push_back(line);
  }
  return lines;
}

struct Where {
  std::string file;
  std::size_t line = 0;
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(file + ":" + std::to_string(line) + ": " + message);
  }
};

double number(const std::string& text) { return std::stod(text); }

bool blank(const std::string& line) { return line.find_first_not_of(' ') == std::string::npos; }

// Attaches a gripper event to the last move; only legal after an exact stop.
void gripper_event(ReadProgram& program, int output, int state, const Where& where) {
  if (program.gripper_output >= 0 && program.gripper_output != output)
    where.fail("gripper output changes from " + std::to_string(program.gripper_output) + " to " +
               std::to_string(output));
  program.gripper_output = output;
  if (program.moves.empty()) {
    if (program.initial_gripper >= 0) where.fail("second gripper command before the first move");
    program.initial_gripper = state;
    return;
  }
  ReadMove& last = program.moves.back();
  if (!last.exact_stop) where.fail("gripper switches after a blended move (the robot still moves)");
  if (last.gripper_after >= 0) where.fail("second gripper command after one move");
  last.gripper_after = state;
}

// A load change: before the first move it is the initial load; after that only right after a
// gripper event and its wait, when the robot stands still holding (or having let go of) the pipe.
void load_change(ReadProgram& program, double mass_kg, const Where& where) {
  if (!(mass_kg >= 0.0)) where.fail("a negative load");
  if (program.moves.empty()) {
    if (program.initial_load_kg >= 0.0) where.fail("second load before the first move");
    program.initial_load_kg = mass_kg;
    return;
  }
  ReadMove& last = program.moves.back();
  if (last.gripper_after < 0 || !(last.hold_s > 0.0)) where.fail("a load change not after a gripper event and wait");
  if (last.load_after_kg >= 0.0) where.fail("second load change after one move");
  last.load_after_kg = mass_kg;
}

void before_moves(const ReadProgram& program, const Where& where, const std::string& what) {
  if (!program.moves.empty()) where.fail(what + " after the first move");
}

// A pose from mm and ZYX Euler angles in degrees (KUKA) or a quaternion wxyz (RAPID).
Eigen::Isometry3d pose_mm(double x, double y, double z, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z) / 1000.0;
  pose.linear() = rotation;
  return pose;
}
Eigen::Matrix3d zyx_deg(double a, double b, double c) {
  const double k = M_PI / 180.0;
  return (Eigen::AngleAxisd(a * k, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b * k, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}
Eigen::Matrix3d unit_quaternion(double w, double x, double y, double z, const Where& where) {
  const Eigen::Quaterniond q(w, x, y, z);
  if (std::abs(q.norm() - 1.0) > 1e-6) where.fail("a quaternion that is not of unit norm");
  return q.normalized().toRotationMatrix();
}

void hold(ReadProgram& program, double seconds, const Where& where) {
  if (program.moves.empty() || program.moves.back().gripper_after < 0)
    where.fail("a wait that does not follow a gripper command");
  if (!(seconds > 0.0)) where.fail("a gripper wait must be > 0 s");
  if (program.moves.back().hold_s > 0.0) where.fail("second wait after one gripper command");
  program.moves.back().hold_s = seconds;
}

}  // namespace

ReadProgram read_urscript(const std::string& text) {
  static const std::regex comment(R"(^\s*#.*$)");
  static const std::regex def("^def " + kName + "\\(\\):$");
  static const std::regex end(R"(^end$)");
  static const std::regex movej("^\\s+movej\\(\\[" + repeat_joined(kNum, 6, ", ") +
                                "\\], a=" + kNum + ", v=" + kNum + ", r=" + kNum + "\\)$");
  static const std::regex output(R"(^\s+set_standard_digital_out\(([0-7]), (True|False)\)$)");
  static const std::regex sleep("^\\s+sleep\\(" + kNum + "\\)$");
  static const std::regex gravity("^\\s+set_gravity\\(\\[" + repeat_joined(kNum, 3, ", ") + "\\]\\)$");
  static const std::regex tcp("^\\s+set_tcp\\(p\\[" + repeat_joined(kNum, 6, ", ") + "\\]\\)$");
  static const std::regex payload("^\\s+set_payload\\(" + kNum + ", \\[" + repeat_joined(kNum, 3, ", ") + "\\]\\)$");

  ReadProgram program;
  Where where{"urscript", 0};
  int depth = 0;
  int defs = 0;
  for (const std::string& line : lines_of(text, where.file)) {
    ++where.line;
    std::smatch m;
    if (blank(line) || std::regex_match(line, comment)) continue;
    if (std::regex_match(line, m, def)) {
      if (depth != 0) where.fail("nested def");
      if (++defs > 1) where.fail("a second program");
      program.name = m[1];
      program.entry = m[1];
      depth = 1;
    } else if (std::regex_match(line, end)) {
      if (depth != 1) where.fail("end without def");
      depth = 0;
    } else if (depth != 1) {
      where.fail("statement outside def … end: " + line);
    } else if (std::regex_match(line, m, movej)) {
      ReadMove move;
      for (int i = 0; i < 6; ++i) move.angles[static_cast<std::size_t>(i)] = number(m[i + 1]);
      const double a = number(m[7]), v = number(m[8]), r = number(m[9]);
      if (!(a > 0.0 && v > 0.0 && r >= 0.0)) where.fail("movej needs a > 0, v > 0, r >= 0");
      if (program.speed > 0.0 && program.speed != v) where.fail("speed changes between moves");
      program.speed = v;
      move.exact_stop = r == 0.0;
      program.moves.push_back(move);
    } else if (std::regex_match(line, m, output)) {
      gripper_event(program, std::stoi(m[1]), m[2] == "True" ? 1 : 0, where);
    } else if (std::regex_match(line, m, sleep)) {
      hold(program, number(m[1]), where);
    } else if (std::regex_match(line, m, gravity)) {
      before_moves(program, where, "set_gravity");
      program.gravity = Eigen::Vector3d(number(m[1]), number(m[2]), number(m[3]));
    } else if (std::regex_match(line, m, tcp)) {
      before_moves(program, where, "set_tcp");
      const Eigen::Vector3d rv(number(m[4]), number(m[5]), number(m[6]));
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(number(m[1]), number(m[2]), number(m[3]));
      if (rv.norm() > 0) pose.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
      program.tool = pose;
    } else if (std::regex_match(line, m, payload)) {
      load_change(program, number(m[1]), where);
    } else {
      where.fail("not a URScript statement the exporter writes: " + line);
    }
  }
  if (depth != 0 || defs != 1) where.fail("unbalanced def … end");
  return program;
}

ReadProgram read_krl(const std::string& src, const std::string& dat) {
  static const std::regex comment(R"(^\s*;.*$)");
  static const std::regex defdat("^DEFDAT " + kName + "( PUBLIC)?$");
  static const std::regex enddat(R"(^ENDDAT$)");
  static const std::regex decl = [] {
    std::string axes;
    for (int i = 1; i <= 6; ++i) axes += (i > 1 ? ",A" : "A") + std::to_string(i) + " " + kNum;
    for (int i = 1; i <= 6; ++i) axes += ",E" + std::to_string(i) + " " + kNum;
    return std::regex("^DECL E6AXIS " + kName + "=\\{" + axes + "\\}$");
  }();
  static const std::regex def("^DEF " + kName + "\\( \\)$");
  static const std::regex end(R"(^END$)");
  static const std::regex bas(R"(^BAS\(#INITMOV,0\)$)");
  static const std::regex axis_override(R"(^\$(VEL|ACC)_AXIS\[([1-6])\]=([0-9]+)$)");
  static const std::regex apo(R"(^\$APO\.CPTP=([0-9]+)$)");
  static const std::regex ptp("^PTP " + kName + "( C_PTP)?$");
  static const std::regex out(R"(^\$OUT\[([0-9]+)\]=(TRUE|FALSE)$)");
  static const std::regex wait("^WAIT SEC " + kNum + "$");
  static const std::string frame = "\\{X " + kNum + ",Y " + kNum + ",Z " + kNum + ",A " + kNum + ",B " + kNum +
                                   ",C " + kNum + "\\}";
  static const std::regex tool("^\\$TOOL=" + frame + "$");
  static const std::regex base("^\\$BASE=" + frame + "$");
  static const std::regex load("^\\$LOAD=\\{M " + kNum + ",CM " + frame + ",J \\{X " + kNum + ",Y " + kNum + ",Z " +
                               kNum + "\\}\\}$");
  auto frame_of = [](const std::smatch& m, int first) {
    auto n = [&](int k) { return number(m[first + k]); };
    return pose_mm(n(0), n(1), n(2), zyx_deg(n(3), n(4), n(5)));
  };

  // The data list first: the points the program may use.
  std::map<std::string, std::pair<std::array<double, 6>, double>> points;  // A1..A6, E1
  std::string data_name;
  {
    Where where{"krl .dat", 0};
    int state = 0;  // 0 before DEFDAT, 1 inside, 2 after ENDDAT
    for (const std::string& line : lines_of(dat, where.file)) {
      ++where.line;
      std::smatch m;
      if (blank(line) || std::regex_match(line, comment)) continue;
      if (std::regex_match(line, m, defdat)) {
        if (state != 0) where.fail("second DEFDAT");
        data_name = m[1];
        state = 1;
      } else if (std::regex_match(line, enddat)) {
        if (state != 1) where.fail("ENDDAT without DEFDAT");
        state = 2;
      } else if (state == 1 && std::regex_match(line, m, decl)) {
        std::array<double, 6> a{};
        for (int i = 0; i < 6; ++i) a[static_cast<std::size_t>(i)] = number(m[i + 2]);
        for (int i = 7; i < 12; ++i) {
          if (number(m[i + 2]) != 0.0) where.fail("external axis E2..E6 value not 0");
        }
        if (!points.emplace(m[1], std::pair{a, number(m[8])}).second) where.fail("point declared twice: " + m[1].str());
      } else {
        where.fail("not a .dat statement the exporter writes: " + line);
      }
    }
    if (state != 2) where.fail("unbalanced DEFDAT … ENDDAT");
  }

  ReadProgram program;
  Where where{"krl .src", 0};
  int state = 0;
  bool based = false, approximation = false;
  std::set<std::string> vel, acc;
  int vel_percent = -1;
  bool advance_stop = true;  // no motion yet, nothing to wait for
  std::set<std::string> used;
  for (const std::string& line : lines_of(src, where.file)) {
    ++where.line;
    std::smatch m;
    if (blank(line) || std::regex_match(line, comment)) continue;
    if (std::regex_match(line, m, def)) {
      if (state != 0) where.fail("second DEF");
      program.name = m[1];
      program.entry = m[1];
      state = 1;
      continue;
    }
    if (std::regex_match(line, end)) {
      if (state != 1) where.fail("END without DEF");
      state = 2;
      continue;
    }
    if (state != 1) where.fail("statement outside DEF … END: " + line);
    if (std::regex_match(line, bas)) {
      if (based || !program.moves.empty()) where.fail("BAS(#INITMOV,0) must come once, first");
      based = true;
    } else if (std::regex_match(line, m, axis_override)) {
      if (!based) where.fail("axis override before BAS(#INITMOV,0) is reset by it");
      const int value = std::stoi(m[3]);
      if (value < 1 || value > 100) where.fail("axis override outside 1 … 100 %");
      (m[1] == "VEL" ? vel : acc).insert(m[2]);
      if (m[1] == "VEL") {
        if (vel_percent >= 0 && vel_percent != value) where.fail("axis speeds differ");
        vel_percent = value;
      }
    } else if (std::regex_match(line, m, apo)) {
      const int value = std::stoi(m[1]);
      if (value < 1 || value > 100) where.fail("$APO.CPTP outside 1 … 100 %");
      approximation = true;
    } else if (std::regex_match(line, m, ptp)) {
      if (vel.size() != 6 || acc.size() != 6) where.fail("PTP before all six $VEL_AXIS/$ACC_AXIS");
      const auto found = points.find(m[1]);
      if (found == points.end()) where.fail("PTP to an undeclared point " + m[1].str());
      if (!used.insert(m[1]).second) where.fail("point used twice: " + m[1].str());
      if (m[2].matched && !approximation) where.fail("C_PTP without $APO.CPTP");
      ReadMove move;
      move.angles = found->second.first;
      move.carriage = found->second.second;
      move.exact_stop = !m[2].matched;
      program.moves.push_back(move);
      advance_stop = false;
    } else if (std::regex_match(line, m, out)) {
      if (!advance_stop)
        where.fail("$OUT after a motion without WAIT SEC 0 switches in the advance run");
      gripper_event(program, std::stoi(m[1]), m[2] == "TRUE" ? 1 : 0, where);
    } else if (std::regex_match(line, m, wait)) {
      const double seconds = number(m[1]);
      if (seconds == 0.0) {
        advance_stop = true;
      } else {
        hold(program, seconds, where);
      }
    } else if (std::regex_match(line, m, tool)) {
      before_moves(program, where, "$TOOL");
      program.tool = frame_of(m, 1);
    } else if (std::regex_match(line, m, base)) {
      before_moves(program, where, "$BASE");
      program.base_T_world = frame_of(m, 1);
    } else if (std::regex_match(line, m, load)) {
      if (!program.moves.empty() && !advance_stop) where.fail("$LOAD in the advance run");
      for (int k = 5; k <= 7; ++k) {
        if (number(m[k]) != 0.0) where.fail("the load's CM frame is turned");
      }
      load_change(program, number(m[1]), where);
    } else {
      where.fail("not a KRL statement the exporter writes: " + line);
    }
  }
  if (state != 2) where.fail("unbalanced DEF … END");
  if (program.name != data_name)
    where.fail("DEF " + program.name + " and DEFDAT " + data_name + " differ");
  if (used.size() != points.size()) where.fail("declared points that no PTP uses");
  program.speed = vel_percent;
  return program;
}

ReadProgram read_rapid(const std::string& text) {
  static const std::regex comment(R"(^\s*!.*$)");
  static const std::regex module("^MODULE " + kName + "$");
  static const std::regex endmodule(R"(^ENDMODULE$)");
  static const std::regex proc("^\\s*PROC " + kName + "\\(\\)$");
  static const std::regex endproc(R"(^\s*ENDPROC$)");
  static const std::string pose = "\\[\\[" + repeat_joined(kNum, 3, ",") + "\\],\\[" + repeat_joined(kNum, 4, ",") + "\\]\\]";
  static const std::string load = "\\[" + kNum + ",\\[" + repeat_joined(kNum, 3, ",") + "\\],\\[1,0,0,0\\],0,0,0\\]";
  static const std::regex jointtarget("^\\s*LOCAL CONST jointtarget " + kName + ":=\\[\\[" +
                                      repeat_joined(kNum, 6, ",") + "\\],\\[(9E\\+09|" + kNum + ")," +
                                      repeat_joined("9E\\+09", 5, ",") + "\\]\\];$");
  static const std::regex tooldata("^\\s*LOCAL PERS tooldata " + kName + ":=\\[TRUE," + pose + "," + load + "\\];$");
  static const std::regex loaddata("^\\s*LOCAL PERS loaddata " + kName + ":=" + load + ";$");
  static const std::regex wobjdata("^\\s*LOCAL PERS wobjdata " + kName + ":=\\[FALSE,TRUE,\"\"," + pose +
                                   ",\\[\\[0,0,0\\],\\[1,0,0,0\\]\\]\\];$");
  static const std::regex move("^\\s*MoveAbsJ " + kName + ",(v[0-9]+|vmax),(fine|z[0-9]+)," + kName + "\\\\WObj:=" +
                               kName + ";$");
  static const std::regex setdo("^\\s*SetDO " + kName + ",([01]);$");
  static const std::regex gripload("^\\s*GripLoad " + kName + ";$");
  static const std::regex wait("^\\s*WaitTime " + kNum + ";$");
  static const std::regex velset(R"(^\s*VelSet ([0-9]+),([0-9]+);$)");
  static const std::regex accset(R"(^\s*AccSet ([0-9]+),([0-9]+);$)");
  static const std::set<std::string> speeds = {
      "v5",    "v10",   "v20",   "v30",   "v40",   "v50",   "v60",   "v80",   "v100",
      "v150",  "v200",  "v300",  "v400",  "v500",  "v600",  "v800",  "v1000", "v1500",
      "v2000", "v2500", "v3000", "v4000", "v5000", "v6000", "v7000", "vmax"};
  static const std::set<std::string> zones = {"fine", "z0",  "z1",   "z5",   "z10",
                                              "z15",  "z20", "z30",  "z40",  "z50",
                                              "z60",  "z80", "z100", "z150", "z200"};

  ReadProgram program;
  Where where{"rapid", 0};
  int depth = 0;  // 0 outside, 1 in MODULE, 2 in PROC
  bool seen_module = false;
  std::map<std::string, std::pair<std::array<double, 6>, std::optional<double>>> targets;  // and eax_a
  std::map<std::string, double> tools, loads = {{"load0", 0.0}};
  std::set<std::string> wobjs;
  std::string signal;
  auto pose_of = [](const std::smatch& m, int first, const Where& at) {
    auto n = [&](int k) { return number(m[first + k]); };
    return pose_mm(n(0), n(1), n(2), unit_quaternion(n(3), n(4), n(5), n(6), at));
  };
  std::vector<std::pair<std::string, std::size_t>> references;  // checked at the end
  std::set<std::string> procs;
  for (const std::string& line : lines_of(text, where.file)) {
    ++where.line;
    std::smatch m;
    if (blank(line) || std::regex_match(line, comment)) continue;
    if (std::regex_match(line, m, module)) {
      if (depth != 0 || seen_module) where.fail("second MODULE");
      program.name = m[1];
      depth = 1;
      seen_module = true;
    } else if (std::regex_match(line, endmodule)) {
      if (depth != 1) where.fail("ENDMODULE outside MODULE or inside PROC");
      depth = 0;
    } else if (std::regex_match(line, m, proc)) {
      if (depth != 1) where.fail("PROC outside MODULE or nested");
      if (!procs.insert(m[1]).second) where.fail("PROC declared twice");
      if (m[1] != program.name + "_run") where.fail("the routine is not named after the module: " + m[1].str());
      program.entry = m[1];
      depth = 2;
    } else if (std::regex_match(line, endproc)) {
      if (depth != 2) where.fail("ENDPROC without PROC");
      depth = 1;
    } else if (std::regex_match(line, m, jointtarget)) {
      if (depth != 1) where.fail("data declaration inside a routine or outside the module");
      std::array<double, 6> a{};
      for (int i = 0; i < 6; ++i) a[static_cast<std::size_t>(i)] = number(m[i + 2]);
      std::optional<double> eax_a;
      if (m[8] != "9E+09") eax_a = number(m[8]);
      if (!targets.emplace(m[1], std::pair{a, eax_a}).second) where.fail("jointtarget declared twice");
    } else if (std::regex_match(line, m, tooldata)) {
      if (depth != 1) where.fail("data declaration inside a routine or outside the module");
      const double mass = number(m[9]);
      if (!(mass > 0.0)) where.fail("a tool without mass");
      if (!tools.emplace(m[1], mass).second) where.fail("tooldata declared twice");
      program.tool = pose_of(m, 2, where);
    } else if (std::regex_match(line, m, loaddata)) {
      if (depth != 1) where.fail("data declaration inside a routine or outside the module");
      if (!loads.emplace(m[1], number(m[2])).second) where.fail("loaddata declared twice");
    } else if (std::regex_match(line, m, wobjdata)) {
      if (depth != 1) where.fail("data declaration inside a routine or outside the module");
      if (!wobjs.insert(m[1]).second) where.fail("wobjdata declared twice");
      program.base_T_world = pose_of(m, 2, where);
    } else if (depth != 2) {
      where.fail("statement outside a PROC: " + line);
    } else if (std::regex_match(line, m, move)) {
      if (!speeds.count(m[2]) || !zones.count(m[3])) where.fail("unknown speeddata or zonedata");
      if (!tools.count(m[4]) || !wobjs.count(m[5])) where.fail("an undeclared tool or work object");
      if (program.initial_load_kg < 0.0) where.fail("a move before the first GripLoad");
      references.emplace_back(m[1], where.line);
      ReadMove read;
      read.exact_stop = m[3] == "fine";
      program.moves.push_back(read);
    } else if (std::regex_match(line, m, setdo)) {
      if (!signal.empty() && signal != m[1]) where.fail("the gripper signal changes");
      signal = m[1];
      gripper_event(program, 0, std::stoi(m[2]), where);
    } else if (std::regex_match(line, m, gripload)) {
      const auto found = loads.find(m[1]);
      if (found == loads.end()) where.fail("GripLoad of an undeclared loaddata " + m[1].str());
      if (tools.size() != 1) where.fail("GripLoad needs the one tool declared first");
      load_change(program, tools.begin()->second + found->second, where);
    } else if (std::regex_match(line, m, wait)) {
      hold(program, number(m[1]), where);
    } else if (std::regex_match(line, m, velset)) {
      const int value = std::stoi(m[1]);
      if (value < 1 || value > 100 || !program.moves.empty()) where.fail("VelSet 1 … 100 % first");
      program.speed = value;
    } else if (std::regex_match(line, m, accset)) {
      const int acc = std::stoi(m[1]), ramp = std::stoi(m[2]);
      if (acc < 20 || acc > 100 || ramp < 10 || ramp > 100) where.fail("AccSet out of range");
    } else {
      where.fail("not a RAPID statement the exporter writes: " + line);
    }
  }
  if (depth != 0 || !seen_module) where.fail("unbalanced MODULE … ENDMODULE");
  if (program.entry.empty()) where.fail("no entry routine");
  program.gripper_output = -1;  // RAPID names its signal: ReadProgram::signal
  program.signal = signal;
  for (std::size_t k = 0; k < references.size(); ++k) {
    const auto found = targets.find(references[k].first);
    if (found == targets.end()) {
      where.line = references[k].second;
      where.fail("MoveAbsJ to an undeclared jointtarget " + references[k].first);
    }
    program.moves[k].angles = found->second.first;
    program.moves[k].carriage = found->second.second;
  }
  return program;
}

namespace {

// Appends a trajectory sample, folding a repeat of the previous positions into a hold.
// Returns true when the sample was a hold.
bool add_sample(ReadProgram& program, const std::array<double, 6>& q, std::optional<double> carriage, double time_s,
                const Where& where) {
  if (!program.moves.empty() && program.moves.back().angles == q && program.moves.back().carriage == carriage) {
    ReadMove& last = program.moves.back();
    if (last.hold_s > 0.0) where.fail("second hold point");
    last.hold_s = time_s - last.time_s;
    return true;
  }
  ReadMove move;
  move.angles = q;
  move.carriage = carriage;
  move.time_s = time_s;
  program.moves.push_back(move);
  return false;
}

}  // namespace

ReadProgram read_ros(const std::string& text, bool ros1) {
  Where where{"ros yaml", 0};
  const YAML::Node root = YAML::Load(text);
  auto expect_keys = [&](const YAML::Node& map, std::set<std::string> keys,
                         const std::string& what) {
    if (!map.IsMap()) where.fail(what + " is not a mapping");
    for (const auto& entry : map) {
      if (!keys.erase(entry.first.as<std::string>()))
        where.fail(what + " has an unknown field " + entry.first.as<std::string>());
    }
    if (!keys.empty()) where.fail(what + " lacks " + *keys.begin());
  };
  expect_keys(root, {"header", "joint_names", "points"}, "the message");
  const std::string sec = ros1 ? "secs" : "sec", nanosec = ros1 ? "nsecs" : "nanosec";
  if (ros1) {
    expect_keys(root["header"], {"seq", "stamp", "frame_id"}, "header");
  } else {
    expect_keys(root["header"], {"stamp", "frame_id"}, "header");
  }
  expect_keys(root["header"]["stamp"], {sec, nanosec}, "header.stamp");

  ReadProgram program;
  for (const auto& name : root["joint_names"])
    program.joint_names.push_back(name.as<std::string>());
  const std::size_t joints = program.joint_names.size();
  if (joints != 6 && joints != 7) where.fail("joint_names needs six names, or seven with a rail");
  double previous = -1.0;
  for (const auto& point : root["points"]) {
    ++where.line;  // counts points here
    expect_keys(point, {"positions", "time_from_start"}, "a point");
    expect_keys(point["time_from_start"], {sec, nanosec}, "time_from_start");
    const auto secs = point["time_from_start"][sec].as<long long>();
    const auto nsecs = point["time_from_start"][nanosec].as<long long>();
    if (secs < 0 || nsecs < 0 || nsecs >= 1'000'000'000) where.fail("bad time_from_start");
    const double t = static_cast<double>(secs) + static_cast<double>(nsecs) * 1e-9;
    if (!(t > previous)) where.fail("time_from_start does not increase");
    previous = t;
    if (point["positions"].size() != joints) where.fail("positions needs a value per joint name");
    std::array<double, 6> q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = point["positions"][i].as<double>();
    std::optional<double> carriage;
    if (joints == 7) carriage = point["positions"][6].as<double>();
    add_sample(program, q, carriage, t, where);
  }
  return program;
}

ReadProgram read_csv(const std::string& text) {
  static const std::regex row("^" + repeat_joined(kNum, 7, ",") + ",([01])$");
  static const std::regex rail_row("^" + repeat_joined(kNum, 8, ",") + ",([01])$");
  Where where{"csv", 0};
  ReadProgram program;
  auto lines = lines_of(text, where.file);
  std::size_t comments = 0;
  while (comments < lines.size() && lines[comments].rfind("# ", 0) == 0) ++comments;
  lines.erase(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(comments));
  where.line = comments;
  if (lines.empty()) where.fail("wrong header");
  const bool rail = lines[0] == "time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,carriage_m,gripper";
  if (!rail && lines[0] != "time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,gripper") where.fail("wrong header");
  int state = -1;
  double previous = -1.0;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    where.line = comments + n + 1;
    std::smatch m;
    if (!std::regex_match(lines[n], m, rail ? rail_row : row))
      where.fail(std::string("not a row of ") + (rail ? "9" : "8") + " numbers: " + lines[n]);
    const double t = number(m[1]);
    if (!(t > previous)) where.fail("time does not increase");
    previous = t;
    std::array<double, 6> q{};
    for (int i = 0; i < 6; ++i) q[static_cast<std::size_t>(i)] = number(m[i + 2]);
    std::optional<double> carriage;
    if (rail) carriage = number(m[8]);
    const int gripper = std::stoi(m[rail ? 9 : 8]);
    const bool held = add_sample(program, q, carriage, t, where);
    if (state < 0) {
      program.initial_gripper = gripper;
    } else if (gripper != state) {
      if (!held) where.fail("gripper changes while the robot moves");
      program.moves.back().gripper_after = gripper;
    }
    state = gripper;
  }
  return program;
}

}  // namespace pipegrasp::exporter::test

#include "export/program.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter {


namespace {

using kinematics::ControllerConvention;
using kinematics::kArmJoints;
using Vendor = ControllerConvention::Vendor;

constexpr std::size_t kMaxNameLength = 24;

// Keywords of URScript, KRL and RAPID that could clash with a program (module, DEF, def)
// name, plus RAPID's entry routine: a module called main would hide PROC main.
constexpr std::string_view kKeywords[] = {
    "and",       "case",    "circ",     "const", "decl",   "def",    "defdat", "deffct",
    "do",        "elif",    "else",     "end",   "enddat", "endfct", "endfor", "endif",
    "endmodule", "endproc", "endwhile", "false", "for",    "func",   "global", "goto",
    "if",        "in",      "lin",      "local", "loop",   "main",   "module", "not",
    "or",        "pers",    "proc",     "ptp",   "public", "return", "sec",    "then",
    "thread",    "true",    "var",      "wait",  "while",  "xor"};

bool is_keyword(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(std::begin(kKeywords), std::end(kKeywords), lower) != std::end(kKeywords);
}

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_name_char(char c) { return is_letter(c) || (c >= '0' && c <= '9') || c == '_'; }

}  // namespace

std::span<const ExportFormat> export_formats() noexcept {
  using Unit = ExportFormat::AngleUnit;
  static const ExportFormat formats[] = {
      {"urscript", Vendor::ur, Unit::radian, 0, 7, "a standard digital output of a UR controller", detail::write_urscript},
      {"krl", Vendor::kuka, Unit::degree, 1, 4096, "a KRC4 output $OUT[n]", detail::write_krl},
      {"rapid", Vendor::abb, Unit::degree, 0, std::numeric_limits<int>::max(), "an IRC5 signal doGripper<n>",
       detail::write_rapid},
      {"ros", std::nullopt, Unit::radian, 0, 0, "", detail::write_ros},
      {"csv", std::nullopt, Unit::radian, 0, 0, "", detail::write_csv},
  };
  return formats;
}

const ExportFormat* find_export_format(std::string_view name) noexcept {
  for (const ExportFormat& format : export_formats()) {
    if (format.name == name) return &format;
  }
  return nullptr;
}

bool is_export_format(std::string_view format) noexcept { return find_export_format(format) != nullptr; }

std::string_view vendor_label(ExportFormat::Vendor vendor) noexcept {
  switch (vendor) {
    case Vendor::abb: return "ABB";
    case Vendor::kuka: return "KUKA";
    case Vendor::ur: return "UR";
  }
  return "unknown";
}

bool robot_runs(const kinematics::Robot& robot, const ExportFormat& format) noexcept {
  return !format.vendor || *format.vendor == robot.controller().vendor;
}

void check_robot_runs(const kinematics::Robot& robot, const ExportFormat& format) {
  const std::string label(format.name);
  if (!robot_runs(robot, format)) {
    const Vendor vendor = *format.vendor;
    throw ExportError(label + " export needs a" + (vendor == Vendor::abb ? "n " : " ") +
                      std::string(vendor_label(vendor)) + " robot; " + robot.name() + " is " +
                      std::string(vendor_label(robot.controller().vendor)));
  }
  if (!format.vendor) return;
  const int n = robot.controller().gripper_output;
  if (n < format.first_output || n > format.last_output) {
    const std::string range = format.last_output == std::numeric_limits<int>::max()
                                  ? std::to_string(format.first_output) + " or more"
                                  : std::to_string(format.first_output) + " to " + std::to_string(format.last_output);
    throw ExportError(label + " export: gripper_output " + std::to_string(n) + " of " + robot.name() + " is not " +
                      std::string(format.outputs) + " (" + range + ")");
  }
}

void check_program_name(std::string_view name) {
  const std::string quoted = "program name \"" + std::string(name) + "\"";
  if (name.empty()) throw ExportError("the program name is empty");
  if (name.size() > kMaxNameLength)
    throw ExportError(quoted + " is longer than 24 characters (KRL's limit)");
  if (!is_letter(name.front())) throw ExportError(quoted + " must start with a letter");
  if (!std::all_of(name.begin(), name.end(), is_name_char))
    throw ExportError(quoted + " may contain only letters, digits and '_'");
  if (is_keyword(name)) throw ExportError(quoted + " is a keyword of URScript, KRL or RAPID");
}

std::string program_name_from(std::string_view text) {
  std::string name;
  for (char c : text) name += is_name_char(c) ? c : '_';
  if (name.empty() || !is_letter(name.front()) || is_keyword(name)) name = "pg_" + name;
  if (name.size() > kMaxNameLength) name.resize(kMaxNameLength);
  return name;
}

std::vector<ExportedFile> export_program(const kinematics::Robot& robot, const Motion& motion,
                                         std::string_view name, const std::string& program_name) {
  const ExportFormat* format = find_export_format(name);
  if (format == nullptr) {
    std::string list;
    for (const ExportFormat& f : export_formats()) list += (list.empty() ? "" : ", ") + std::string(f.name);
    throw ExportError("unknown export format \"" + std::string(name) + "\"; supported: " + list);
  }
  const std::string label(name);
  check_program_name(program_name);
  check_robot_runs(robot, *format);
  check_motion(motion);
  const bool vendor_format = format->vendor.has_value();

  const ControllerConvention& conv = robot.controller();
  detail::Job job{robot, motion, program_name, {}};
  job.controller.reserve(motion.moves.size());
  const bool in_degrees = format->unit == ExportFormat::AngleUnit::degree;
  const std::string unit = in_degrees ? " deg" : " rad";
  auto shown = [&](double rad) {
    return detail::fixed(in_degrees ? detail::degrees(rad) : rad, 6);
  };
  for (std::size_t k = 0; k < motion.moves.size(); ++k) {
    const Move& move = motion.moves[k];
    kinematics::Joints angle(kArmJoints);
    for (std::size_t i = 0; i < kArmJoints; ++i) {
      const auto& limit = robot.joints()[i].limit;
      // The neutral formats are checked against the URDF limits themselves.
      const double sign = vendor_format ? conv.sign[i] : 1.0;
      const double offset = vendor_format ? conv.offset[i] : 0.0;
      angle[i] = sign * move.q[i] + offset;
      const double lower = std::min(sign * limit.lower, sign * limit.upper) + offset;
      const double upper = std::max(sign * limit.lower, sign * limit.upper) + offset;
      // The slack only absorbs the rounding of sign · q + offset for a q exactly at a limit.
      constexpr double kSlack = 1e-12;
      if (!(angle[i] >= lower - kSlack && angle[i] <= upper + kSlack))
        throw ExportError(label + " export: move " + std::to_string(k) + " (" +
                          std::string(to_string(move.kind)) + ") puts " + robot.joints()[i].name +
                          " at " + shown(angle[i]) + unit + ", outside the controller's limits [" +
                          shown(lower) + ", " + shown(upper) + "]" + unit);
    }
    job.controller.push_back(angle);
  }
  return format->write(job);
}

}  // namespace pipegrasp::exporter

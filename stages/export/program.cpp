#include "export/program.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter {


namespace {

using kinematics::ControllerConvention;
using kinematics::kArmJoints;
using Vendor = ControllerConvention::Vendor;

// "_" and six hexadecimal digits of the id's hash end every program name.
constexpr std::size_t kHashSuffixLength = 7;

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

// FNV-1a, 64 bits: a stable hash of the id's bytes that needs no library.
std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

std::span<const ExportFormat> export_formats() noexcept {
  using Unit = ExportFormat::AngleUnit;
  static const ExportFormat formats[] = {
      {"urscript", Vendor::ur, Unit::radian, 0, 7, "a standard digital output of a UR controller", 32,
       detail::write_urscript},
      {"krl", Vendor::kuka, Unit::degree, 1, 4096, "a KRC4 output $OUT[n]", 24, detail::write_krl},
      {"rapid", Vendor::abb, Unit::degree, 0, std::numeric_limits<int>::max(), "an IRC5 digital output", 28,
       detail::write_rapid},
      {"ros", std::nullopt, Unit::radian, 0, 0, "", 64, detail::write_ros},
      {"ros1", std::nullopt, Unit::radian, 0, 0, "", 64, detail::write_ros1},
      {"csv", std::nullopt, Unit::radian, 0, 0, "", 64, detail::write_csv},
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

void check_program_name(const ExportFormat& format, std::string_view name) {
  const std::string quoted = "program name \"" + std::string(name) + "\"";
  if (name.empty()) throw ExportError("the program name is empty");
  if (name.size() > format.max_name_length)
    throw ExportError(quoted + " is longer than " + std::to_string(format.max_name_length) + " characters (" +
                      std::string(format.name) + "'s limit)");
  if (!is_letter(name.front())) throw ExportError(quoted + " must start with a letter");
  if (!std::all_of(name.begin(), name.end(), is_name_char))
    throw ExportError(quoted + " may contain only letters, digits and '_'");
  if (is_keyword(name)) throw ExportError(quoted + " is a keyword of URScript, KRL or RAPID");
}

std::string program_name_for(const ExportFormat& format, std::string_view order_id) {
  std::string prefix;
  for (char c : order_id) prefix += is_name_char(c) ? c : '_';
  if (prefix.empty() || !is_letter(prefix.front())) prefix = "pg_" + prefix;
  prefix.resize(std::min(prefix.size(), format.max_name_length - kHashSuffixLength));
  while (!prefix.empty() && prefix.back() == '_') prefix.pop_back();  // no "__" before the hash
  std::array<char, 17> hex{};
  std::snprintf(hex.data(), hex.size(), "%016llx", static_cast<unsigned long long>(fnv1a(order_id)));
  return prefix + "_" + std::string(hex.data(), 6);
}

std::vector<ExportedFile> export_program(const kinematics::Robot& robot, const Motion& motion,
                                         std::string_view name, const ProgramInfo& info) {
  const ExportFormat* format = find_export_format(name);
  if (format == nullptr) {
    std::string list;
    for (const ExportFormat& f : export_formats()) list += (list.empty() ? "" : ", ") + std::string(f.name);
    throw ExportError("unknown export format \"" + std::string(name) + "\"; supported: " + list);
  }
  const std::string label(name);
  const std::string program_name = program_name_for(*format, info.order_id);
  check_program_name(*format, program_name);
  check_robot_runs(robot, *format);
  if (!(std::isfinite(info.payload_mass_kg) && info.payload_mass_kg >= 0.0 && info.payload_cog_tcp_m.allFinite()))
    throw ExportError(label + " export: the payload's mass or centre of gravity is not finite and non-negative");
  check_motion(motion);
  const bool vendor_format = format->vendor.has_value();
  if (robot.rail() && vendor_format && robot.controller().vendor == Vendor::ur)
    throw ExportError(label + " export: a UR controller drives no rail, so it cannot run a job whose carriage moves; "
                      "lock the carriage (carriage: {locked_mm: …})");
  if (robot.rail()) {
    const auto& travel = robot.rail()->limit;
    for (std::size_t k = 0; k < motion.moves.size(); ++k) {
      const double s_m = motion.moves[k].q[kArmJoints];
      if (!(s_m >= travel.lower && s_m <= travel.upper))
        throw ExportError(label + " export: move " + std::to_string(k) + " puts the carriage at " +
                          detail::fixed(s_m * 1000.0, 3) + " mm, outside the rail's travel");
    }
  }

  const ControllerConvention& conv = robot.controller();
  detail::Job job{robot, motion, program_name, info, {}};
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

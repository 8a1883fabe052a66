#pragma once
// Internal to the export stage: what the five writers share. Not part of the public API.

#include <string>
#include <vector>

#include "export/exported_file.hpp"
#include "export/motion.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::exporter::detail {

/// Everything a writer needs, already checked by export_program(): a known format, a valid
/// program name, the right vendor, a well-formed motion within the limits and a gripper output
/// the controller has.
struct Job {
  const kinematics::Robot& robot;
  const Motion& motion;
  const std::string& name;
  /// controller[k][i] = sign_i · q_i + offset_i of move k (rad).
  std::vector<kinematics::Joints> controller;
};

/// `value` with exactly `decimals` decimals, '.' as the separator whatever the locale, and no
/// "-0.000" (a value that rounds to zero is written without a sign).
std::string fixed(double value, int decimals);
/// round(100 · fraction), clamped to [low, high]: the percent overrides the controllers take.
int percent(double fraction, int low, int high);
/// 180/π · rad.
double degrees(double rad) noexcept;

std::vector<ExportedFile> write_urscript(const Job& job);
std::vector<ExportedFile> write_krl(const Job& job);
std::vector<ExportedFile> write_rapid(const Job& job);
std::vector<ExportedFile> write_ros(const Job& job);
std::vector<ExportedFile> write_csv(const Job& job);

}  // namespace pipegrasp::exporter::detail

#pragma once
// Internal to the export stage: what the five writers share. Not part of the public API.

#include <optional>
#include <string>
#include <vector>

#include "export/exported_file.hpp"
#include "export/motion.hpp"
#include "export/program_info.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::exporter::detail {

/// Everything a writer needs, already checked by export_program(): a known format, a valid
/// program name, the right vendor, a well-formed motion within the limits and a gripper output
/// the controller has.
struct Job {
  const kinematics::Robot& robot;
  const Motion& motion;
  const std::string& name;  ///< program_name_for(format, info.order_id)
  const ProgramInfo& info;
  /// controller[k][i] = sign_i · q_i + offset_i of move k (rad).
  std::vector<kinematics::Joints> controller;
};

/// The rail's carriage at move k (m): joint 6 on a free rail, the locked position otherwise;
/// nothing without a rail.
std::optional<double> carriage_m(const Job& job, std::size_t k);
/// The rail's joint name, when there is a rail.
std::optional<std::string> carriage_joint_name(const Job& job);

/// `value` with exactly `decimals` decimals, '.' as the separator whatever the locale, and no
/// "-0.000" (a value that rounds to zero is written without a sign).
std::string fixed(double value, int decimals);
/// round(100 · fraction), clamped to [low, high]: the percent overrides the controllers take.
int percent(double fraction, int low, int high);
/// 180/π · rad.
double degrees(double rad) noexcept;

/// The header every file starts with, one line each, without the comment marker: what the
/// program is, for which robot, and its provenance (pipegrasp's version, the order, the input
/// hash), e.g. "KRL program pipe1_fiab_1a2b3c for kuka_kr6_r700_sixx, written by pipegrasp 0.1.0"
/// and "order pipe1-fiab, input hash 5f…".
std::vector<std::string> header_lines(const Job& job, std::string_view what);

/// The load the flange carries: the gripper alone, or the gripper holding the pipe (mass and
/// centre of gravity in the flange frame).
struct FlangeLoad {
  double mass_kg = 0;
  Eigen::Vector3d cog_flange_m = Eigen::Vector3d::Zero();
};
FlangeLoad gripper_load(const Job& job);
FlangeLoad gripper_and_pipe_load(const Job& job);
/// The pipe's centre of gravity in the TCP frame (m).
const Eigen::Vector3d& payload_cog_tcp(const Job& job);
/// The cell's world frame in the robot's base frame: the work object (RAPID) or base (KRL) of
/// a controller whose own world frame is its robot's base frame.
Eigen::Isometry3d base_T_world(const Job& job);

/// ZYX Euler angles (deg) A, B, C of `rotation` = Rz(A)·Ry(B)·Rx(C): KUKA's frame convention.
Eigen::Vector3d kuka_abc_deg(const Eigen::Matrix3d& rotation);
/// The rotation vector (axis · angle, rad) of `rotation`: URScript's pose convention.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& rotation);
/// [w, x, y, z] of `rotation`, w ≥ 0: RAPID's orient.
Eigen::Vector4d quaternion_wxyz(const Eigen::Matrix3d& rotation);

std::vector<ExportedFile> write_urscript(const Job& job);
std::vector<ExportedFile> write_krl(const Job& job);
std::vector<ExportedFile> write_rapid(const Job& job);
std::vector<ExportedFile> write_ros(const Job& job);
std::vector<ExportedFile> write_ros1(const Job& job);
std::vector<ExportedFile> write_csv(const Job& job);

}  // namespace pipegrasp::exporter::detail

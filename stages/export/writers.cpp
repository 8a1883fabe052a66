#include "export/detail/writers.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

namespace pipegrasp::exporter {

namespace detail {

std::string fixed(double value, int decimals) {
  std::array<char, 128> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::fixed, decimals);
  if (result.ec != std::errc())
    throw ExportError("cannot format the number " + std::to_string(value));
  std::string text(buffer.data(), result.ptr);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

std::optional<double> carriage_m(const Job& job, std::size_t k) {
  if (job.robot.rail()) return job.motion.moves[k].q[kinematics::kArmJoints];
  if (job.info.locked_carriage) return job.info.locked_carriage->position_m;
  return std::nullopt;
}

std::optional<std::string> carriage_joint_name(const Job& job) {
  if (job.robot.rail()) return job.robot.rail()->name;
  if (job.info.locked_carriage) return job.info.locked_carriage->joint_name;
  return std::nullopt;
}

int percent(double fraction, int low, int high) {
  return std::clamp(static_cast<int>(std::lround(100.0 * fraction)), low, high);
}

double degrees(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

std::vector<std::string> header_lines(const Job& job, std::string_view what) {
  const ProgramInfo& info = job.info;
  return {std::string(what) + " " + job.name + " for " + job.robot.name() + ", written by pipegrasp " +
              info.pipegrasp_version,
          "order " + info.order_id + ", input hash " + (info.input_hash.empty() ? "none" : info.input_hash)};
}

FlangeLoad gripper_load(const Job& job) {
  const auto& gripper = job.robot.gripper_load();
  return {gripper.mass_kg, gripper.cog_flange_m};
}

FlangeLoad gripper_and_pipe_load(const Job& job) {
  const FlangeLoad gripper = gripper_load(job);
  const double pipe_mass = job.info.payload_mass_kg;
  const Eigen::Vector3d pipe_cog = job.robot.flange_T_tcp() * job.info.payload_cog_tcp_m;
  const double mass = gripper.mass_kg + pipe_mass;
  if (!(mass > 0.0)) return gripper;
  return {mass, (gripper.mass_kg * gripper.cog_flange_m + pipe_mass * pipe_cog) / mass};
}

const Eigen::Vector3d& payload_cog_tcp(const Job& job) { return job.info.payload_cog_tcp_m; }

Eigen::Isometry3d base_T_world(const Job& job) { return job.robot.world_T_base().inverse(); }

Eigen::Vector3d kuka_abc_deg(const Eigen::Matrix3d& r) {
  // R = Rz(A)·Ry(B)·Rx(C); at B = ±90° only A − C (or A + C) is defined: C is taken as 0.
  const double b = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  double a = 0, c = 0;
  if (std::hypot(r(0, 0), r(1, 0)) > 1e-12) {
    a = std::atan2(r(1, 0), r(0, 0));
    c = std::atan2(r(2, 1), r(2, 2));
  } else {
    a = std::atan2(-r(0, 1), r(1, 1));
  }
  return {degrees(a), degrees(b), degrees(c)};
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

Eigen::Vector4d quaternion_wxyz(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace detail

}  // namespace pipegrasp::exporter

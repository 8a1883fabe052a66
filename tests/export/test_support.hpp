#pragma once
// Shared helpers of the export tests: the robots (shipped, and copies with a non-trivial
// controller convention in tests/export/data/), and one small known motion per robot.

#include <map>
#include <string>

#include "export/motion.hpp"
#include "export/program.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::exporter::test {

inline std::string source_path(const std::string& relative) {
  return std::string(PIPEGRASP_SOURCE_DIR) + "/" + relative;
}

/// A robot by name: "abb_irb2400_10", "kuka_kr6_r700_sixx", "ur10e" from jobs/robots/, or
/// "abb_convention", "kuka_convention", "ur_convention" from tests/export/data/. Loaded once.
inline const kinematics::Robot& robot(const std::string& name) {
  static std::map<std::string, kinematics::Robot> cache;
  auto found = cache.find(name);
  if (found == cache.end()) {
    const bool shipped = name.find("_convention") == std::string::npos;
    const std::string file = shipped ? source_path("jobs/robots/" + name + ".yaml")
                                     : source_path("tests/export/data/" + name + ".yaml");
    kinematics::RobotLoadOptions options;
    options.allowed_root = PIPEGRASP_SOURCE_DIR;  // the test copies point into jobs/robots/urdf
    found = cache.emplace(name, kinematics::Robot::load(file, options)).first;
  }
  return found->second;
}

/// The provenance and payload the export tests give every program: a pipe of 0.75 kg whose
/// centre of gravity is off the TCP in every axis.
inline ProgramInfo test_info(const std::string& order_id = "pipegrasp-job") {
  ProgramInfo info;
  info.order_id = order_id;
  info.pipegrasp_version = "9.8.7";
  info.input_hash = "0123456789abcdef0123456789abcdef";
  info.payload_mass_kg = 0.75;
  info.payload_cog_tcp_m = Eigen::Vector3d(0.01, -0.02, 0.03);
  return info;
}

/// A small job from known joint values, within the limits of every shipped robot: pre-grasp,
/// one approach point, the grasp, a 3-waypoint carry, the release and two retreat points.
/// The values carry 12 digits so that the exporters' precision is exercised.
/// With `homed`, the job starts and ends at a home pose.
inline Motion known_motion(const kinematics::Robot& r, const MotionSettings& settings = {}, bool homed = false) {
  const kinematics::Joints grasp{0.312345678901,  -0.423456789012, 0.534567890123,
                                 -0.645678901234, 0.756789012345,  -0.867890123456};
  const kinematics::Joints step{0.051234567891, -0.032345678912, 0.043456789123,
                                0.064567891234, -0.055678912345, 0.076789123456};
  auto offset = [&](double k, const kinematics::Joints& base) {
    kinematics::Joints q = base;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += k * step[i];
    return q;
  };
  MotionPlan plan;
  plan.pre_grasp = {grasp[0], grasp[1] - 0.2, grasp[2] + 0.15, grasp[3], grasp[4] + 0.1, grasp[5]};
  plan.approach = {
      {grasp[0], grasp[1] - 0.1, grasp[2] + 0.075, grasp[3], grasp[4] + 0.05, grasp[5]}};
  for (int k = 0; k < 5; ++k) plan.path.push_back(offset(k, grasp));
  const kinematics::Joints release = plan.path.back();
  plan.retreat = {
      {release[0], release[1] - 0.1, release[2] + 0.07, release[3], release[4], release[5]},
      {release[0] - 0.3, release[1] - 0.25, release[2] + 0.2, 0.0, release[4], 0.0}};
  if (homed) plan.home = kinematics::Joints{0.2, -0.7, 0.8, -0.5, 0.9, -0.6};
  return build_motion(r, plan, settings);
}

}  // namespace pipegrasp::exporter::test

#pragma once
// Shared helpers of the kinematics tests: the shipped robots, random configurations, pose
// comparison.

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "kinematics/robot.hpp"

namespace pipegrasp::kinematics::test {

inline std::string robot_path(const std::string& name) {
  return std::string(PIPEGRASP_SOURCE_DIR) + "/jobs/robots/" + name + ".yaml";
}
inline std::string data_path(const std::string& name) {
  return std::string(PIPEGRASP_SOURCE_DIR) + "/tests/kinematics/data/" + name;
}

/// The shipped robots, loaded once per test program.
inline const Robot& shipped(const std::string& name) {
  static std::map<std::string, Robot> cache;
  auto found = cache.find(name);
  if (found == cache.end()) found = cache.emplace(name, Robot::load(robot_path(name))).first;
  return found->second;
}

/// Uniform within the limits shrunk by `margin` on each side.
inline Joints random_joints(const Robot& robot, std::mt19937_64& rng, double margin = 0.0) {
  Joints q = robot.zero_configuration();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const JointLimit& lim = robot.joints()[i].limit;
    q[i] = std::uniform_real_distribution<double>(lim.lower + margin, lim.upper - margin)(rng);
  }
  return q;
}

inline double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
inline double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

template <typename Values>
bool all_finite(const Values& q) {
  for (double v : q) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

template <typename Values>
std::string to_string(const Values& q) {
  std::string s = "[";
  for (std::size_t i = 0; i < q.size(); ++i) s += (i ? ", " : "") + std::to_string(q[i]);
  return s + "]";
}

}  // namespace pipegrasp::kinematics::test

#pragma once
// Shared set-up for the collision tests: the shipped ABB robot, cells written to a temporary
// directory, and a straight test pipe.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "collision/collision_model.hpp"
#include "kinematics/ik.hpp"

namespace pipegrasp::collision::test {

namespace fs = std::filesystem;

inline fs::path source_jobs() { return fs::path(PIPEGRASP_SOURCE_DIR) / "jobs"; }

class TempDir {
 public:
  explicit TempDir(const std::string& purpose = "") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // A parameterised test's name ("Name/0") would nest a directory the destructor leaves behind.
    std::string name = info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = fs::temp_directory_path() / ("pipegrasp-collision-" + std::to_string(::getpid()) + "-" + name + purpose);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  fs::path path_;
};

/// A pipe of straight sections from (0,0,0) along the given points (mm, pipe frame).
inline frame::PipeFrame pipe_through(const std::vector<Eigen::Vector3d>& points_mm) {
  frame::PipeSpec spec;
  spec.materials = {{"copper", 8960, 110e9, 40e9}};
  for (std::size_t i = 0; i < points_mm.size(); ++i) {
    spec.nodes.push_back({"N" + std::to_string(i + 1), points_mm[i] / 1000.0});
    if (i > 0) {
      spec.sections.push_back({"S" + std::to_string(i), "N" + std::to_string(i),
                               "N" + std::to_string(i + 1), 0.012, 0.010, "copper", {}});
    }
  }
  return frame::PipeFrame::build(spec);
}

inline kinematics::Robot abb_robot(const Cell& cell) {
  kinematics::RobotLoadOptions options;
  options.allowed_root = source_jobs();
  options.world_T_mount = cell.robot_mount();
  return kinematics::Robot::load(source_jobs() / "robots" / "abb_irb2400_10.yaml", options);
}

/// A TCP pose with the approach (z) pointing straight down and x along world x.
inline Eigen::Isometry3d tcp_down(const Eigen::Vector3d& position_m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d::UnitX();
  pose.linear().col(2) = -Eigen::Vector3d::UnitZ();
  pose.linear().col(1) = pose.linear().col(2).cross(pose.linear().col(0));
  pose.translation() = position_m;
  return pose;
}

/// The first IK solution for `pose`; fails the test when there is none.
inline kinematics::Joints some_solution(const kinematics::Robot& robot, const Eigen::Isometry3d& pose) {
  kinematics::IkSolutions solutions;
  kinematics::solve_ik(robot, pose, solutions);
  EXPECT_GT(solutions.count, 0) << "unreachable test pose " << pose.translation().transpose();
  return solutions.count > 0 ? solutions.q[0] : robot.zero_configuration();
}

/// A cell holding only a far-away fixture and the given obstacle lines (YAML list items).
inline std::string cell_with(const std::string& obstacles, const std::string& allowed = "[]") {
  return "id: test\n"
         "robot_mount: {position_mm: [2000, 0, 2250], rpy_deg: [0, 0, 0]}\n"
         "fixture: [rest]\n"
         "allowed_collisions: " + allowed + "\n"
         "obstacles:\n"
         "  - {name: rest, sphere: {radius_mm: 10}, pose: {position_mm: [-5000, 0, 0], rpy_deg: [0, 0, 0]}}\n" +
         obstacles;
}

inline std::string box_line(const std::string& name, const Eigen::Vector3d& size_mm,
                            const Eigen::Vector3d& center_mm) {
  std::ostringstream out;
  out.precision(17);
  out << "  - {name: " << name << ", box: {size_mm: [" << size_mm.x() << ", " << size_mm.y()
      << ", " << size_mm.z() << "]}, pose: {position_mm: [" << center_mm.x() << ", "
      << center_mm.y() << ", " << center_mm.z() << "], rpy_deg: [0, 0, 0]}}\n";
  return out.str();
}

}  // namespace pipegrasp::collision::test

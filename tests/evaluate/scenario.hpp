#pragma once
// A jobs/ tree in a temporary directory for evaluator tests: the shipped robots, a test cell
// holding a far-away fixture plus `obstacles`, and one straight 200 mm pipe order along
// `trajectory`, with `extra` order lines (weights by default).

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::evaluate::test {

inline const char* kDefaultWeights =
    "objective: {weights: {joint_motion: 0.5, deformation: 0.2, manipulability: 0.3}}\n";

class Scenario {
 public:
  Scenario(const std::string& obstacles, const std::string& trajectory,
           const std::string& extra = kDefaultWeights, const std::string& tag = "") {
    namespace fs = std::filesystem;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("pipegrasp-evaluate-" + std::to_string(::getpid()) + "-" + info->name() + tag) / "jobs";
    fs::remove_all(root_.parent_path());
    fs::create_directories(root_ / "cells");
    fs::copy(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "robots", root_ / "robots", fs::copy_options::recursive);
    std::ofstream(root_ / "cells" / "test.yaml")
        << "id: test\nrobot_mount: {position_mm: [2000, 0, 2250], rpy_deg: [0, 0, 0]}\n"
           "fixture: [rest]\nobstacles:\n"
           "  - {name: rest, sphere: {radius_mm: 10}, pose: {position_mm: [-5000, 0, 0], rpy_deg: [0, 0, 0]}}\n"
        << obstacles;
    std::ofstream(root_ / "order.yaml")
        << "id: test\nrobot: robots/abb_irb2400_10.yaml\ncell: cells/test.yaml\n"
           "pipe:\n"
           "  materials: [{name: cu, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}]\n"
           "  nodes: [{id: A, xyz_mm: [0, 0, 0]}, {id: B, xyz_mm: [200, 0, 0]}]\n"
           "  sections: [{id: S1, from: A, to: B, od_mm: 12, id_mm: 10, material: cu}]\n"
           "trajectory:\n" << trajectory
        << "grid: {len_step_mm: 50, phi_step_deg: 30}\n" << extra;
    order_ = parse::load_order(root_ / "order.yaml");
    cell_ = std::make_unique<collision::Cell>(collision::Cell::load(order_.cell_file, order_.allowed_root));
    kinematics::RobotLoadOptions options;
    options.allowed_root = order_.allowed_root;
    options.world_T_mount = cell_->robot_mount();
    robot_ = std::make_unique<kinematics::Robot>(kinematics::Robot::load(order_.robot_file, options));
    problem_ = std::make_unique<Problem>(order_, *robot_, *cell_);
  }
  ~Scenario() { std::filesystem::remove_all(root_.parent_path()); }
  Scenario(const Scenario&) = delete;
  Scenario& operator=(const Scenario&) = delete;

  const Problem& problem() const { return *problem_; }
  const kinematics::Robot& robot() const { return *robot_; }

 private:
  std::filesystem::path root_;
  parse::Order order_;
  std::unique_ptr<collision::Cell> cell_;
  std::unique_ptr<kinematics::Robot> robot_;
  std::unique_ptr<Problem> problem_;
};

// Two waypoints below the robot: the pipe lifted 100 mm and moved 50 mm sideways.
inline const char* kTwoWaypoints =
    "  - {position_mm: [1900, -700, 500], rpy_deg: [0, 0, 0]}\n"
    "  - {position_mm: [1900, -650, 600], rpy_deg: [0, 0, 10]}\n";

}  // namespace pipegrasp::evaluate::test

// `pipegrasp ik`: a debugging window on the kinematics stage. Given a robot file and either a
// configuration or a TCP pose, prints the TCP pose (world frame, metres) and every IK solution
// (radians) as JSON on stdout. Without a cell the robot's mount plate is the world origin.

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "kinematics/ik.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::cli {
namespace {

namespace kin = pipegrasp::kinematics;

struct IkOptions {
  std::string robot;
  std::string root;
  std::vector<double> joints;
  std::vector<double> tcp;
  std::vector<double> seed;
};

[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  throw InputError({"<command line>"}, option, message);
}

void check_values(const std::vector<double>& values, std::size_t expected,
                  const std::string& option, const std::string& what) {
  if (values.size() != expected) {
    bad_option(option, "expected " + std::to_string(expected) + " comma-separated numbers (" +
                           what + "), got " + std::to_string(values.size()));
  }
  for (const double v : values) {
    if (!std::isfinite(v)) bad_option(option, "values must be finite numbers");
  }
}

kin::Joints to_joints(const std::vector<double>& values) {
  kin::Joints q(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) q[i] = values[i];
  return q;
}

nlohmann::json matrix_json(const Eigen::Isometry3d& pose) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(pose.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json joints_json(const kin::Joints& q) {
  nlohmann::json values = nlohmann::json::array();
  for (const double v : q) values.push_back(v);
  return values;
}

void run_ik(const IkOptions& options) {
  kin::RobotLoadOptions load;
  load.allowed_root = options.root;
  const kin::Robot robot = kin::Robot::load(options.robot, load);

  nlohmann::json out;
  out["robot"] = robot.name();
  out["frame"] = "world (the robot mount plate when no cell is given)";
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  if (!options.joints.empty()) {
    check_values(options.joints, robot.joint_count(), "--joints", "q1..q6 in radians");
    const kin::Joints q = to_joints(options.joints);
    out["joints"] = joints_json(q);
    out["within_limits"] = robot.within_limits(q);
    target = robot.tcp_pose(q);
  } else {
    check_values(options.tcp, 7, "--tcp", "x,y,z in metres and a unit quaternion qw,qx,qy,qz");
    const Eigen::Quaterniond rotation(options.tcp[3], options.tcp[4], options.tcp[5],
                                      options.tcp[6]);
    if (std::fabs(rotation.norm() - 1.0) > 1e-6) {
      bad_option("--tcp", "the quaternion qw,qx,qy,qz must have unit norm (within 1e-6)");
    }
    target.linear() = rotation.normalized().toRotationMatrix();
    target.translation() << options.tcp[0], options.tcp[1], options.tcp[2];
  }
  out["tcp"] = matrix_json(target);

  auto solutions = std::make_unique<kin::IkSolutions>();
  kin::solve_ik(robot, target, *solutions);
  nlohmann::json list = nlohmann::json::array();
  for (int s = 0; s < solutions->count; ++s) {
    list.push_back(joints_json(solutions->q[static_cast<std::size_t>(s)]));
  }
  out["solutions"] = list;
  out["count"] = solutions->count;
  out["truncated"] = solutions->truncated;

  if (!options.seed.empty()) {
    check_values(options.seed, robot.joint_count(), "--seed", "q1..q6 in radians");
    const auto numeric = kin::numeric_ik(robot, target, to_joints(options.seed));
    out["numeric"] = numeric ? joints_json(*numeric) : nlohmann::json(nullptr);
  }
  std::cout << out.dump(2) << '\n';
}

}  // namespace

void add_ik_command(CLI::App& app) {
  auto options = std::make_shared<IkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ik", "Print the TCP pose and every IK solution of a robot for a configuration or a pose");
  cmd->add_option("--robot", options->robot, "Robot file (jobs/robots/*.yaml)")->required();
  cmd->add_option("--root", options->root,
                  "Directory tree the robot file may reference (default: its jobs/ tree)");
  auto* joints = cmd->add_option("--joints", options->joints, "q1,...,q6 in radians")
                     ->delimiter(',')
                     ->allow_extra_args(false);
  auto* tcp = cmd->add_option("--tcp", options->tcp,
                              "x,y,z,qw,qx,qy,qz: TCP position (m) and orientation in the world")
                  ->delimiter(',')
                  ->allow_extra_args(false);
  joints->excludes(tcp);
  cmd->add_option("--seed", options->seed,
                  "q1,...,q6 in radians: also run the numeric single IK from this seed")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->callback([options] {
    if (options->joints.empty() && options->tcp.empty()) {
      bad_option("--joints/--tcp", "give either --joints or --tcp");
    }
    run_ik(*options);
  });
}

}  // namespace pipegrasp::cli

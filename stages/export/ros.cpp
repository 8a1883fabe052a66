// trajectory_msgs/JointTrajectory as YAML, ROS 2 (the form `ros2 topic pub` and rclpy's message
// fields take) and ROS 1 (rostopic pub -f, genpy), and CSV.

#include <cmath>
#include <cstdint>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

namespace {

// One row of the time table both neutral formats write: the moves' arrivals, and a second row
// hold_s later wherever the robot stands still for the gripper.
struct Sample {
  double time_s;
  const kinematics::Joints* q;
  std::size_t move;  ///< index of the move it belongs to
  bool closed;  ///< gripper state while moving into (or holding at) this sample
  std::string note;
};

std::vector<Sample> samples(const Job& job) {
  std::vector<Sample> out;
  bool closed = false;
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    const Move& move = job.motion.moves[k];
    const std::string label =
        "move " + std::to_string(k) + ": " + std::string(to_string(move.kind));
    out.push_back({move.time_from_start_s, &move.q, k, closed, label});
    if (move.gripper_after != GripperAction::none) {
      closed = move.gripper_after == GripperAction::close;
      out.push_back({move.time_from_start_s + move.hold_s, &move.q, k, closed,
                     label + ", holding while the gripper " + (closed ? "closes" : "opens")});
    }
  }
  return out;
}

// ROS 2 (trajectory_msgs/msg/JointTrajectory: builtin_interfaces/Time {sec, nanosec}, no seq)
// or ROS 1 (header.seq, time {secs, nsecs}).
std::string joint_trajectory_yaml(const Job& job, bool ros1) {
  const std::string sec = ros1 ? "secs" : "sec", nanosec = ros1 ? "nsecs" : "nanosec";
  std::string out;
  for (const std::string& line : header_lines(job, ros1 ? "ROS 1 trajectory_msgs/JointTrajectory"
                                                       : "ROS 2 trajectory_msgs/msg/JointTrajectory"))
    out += "# " + line + "\n";
  out += "# Positions are URDF joint values (rad). The robot must stand at the first point when\n";
  out += "# the trajectory starts. The gripper is not part of the message: it closes and opens\n";
  out += "# while the robot holds still between two points with equal positions.\n";
  out += "header:\n";
  if (ros1) out += "  seq: 0\n";
  out += "  stamp: {" + sec + ": 0, " + nanosec + ": 0}\n  frame_id: \"\"\n";
  // A rail is the last joint (m), also when its carriage stands still.
  const std::optional<std::string> rail = carriage_joint_name(job);
  out += "joint_names: [";
  for (std::size_t i = 0; i < kinematics::kArmJoints; ++i)
    out += (i ? ", " : "") + std::string("\"") + job.robot.joints()[i].name + "\"";
  if (rail) out += ", \"" + *rail + "\"";
  out += "]\npoints:\n";
  for (const Sample& sample : samples(job)) {
    const auto ns = static_cast<std::int64_t>(std::llround(sample.time_s * 1e9));
    out += "  # " + sample.note + "\n";
    out += "  - positions: [";
    for (std::size_t i = 0; i < kinematics::kArmJoints; ++i) out += (i ? ", " : "") + fixed((*sample.q)[i], 9);
    if (rail) out += ", " + fixed(*carriage_m(job, sample.move), 9);
    out += "]\n    time_from_start: {" + sec + ": " + std::to_string(ns / 1'000'000'000) + ", " + nanosec + ": " +
           std::to_string(ns % 1'000'000'000) + "}\n";
  }
  return out;
}

}  // namespace

std::vector<ExportedFile> write_ros(const Job& job) {
  return {ExportedFile{job.name + ".joint_trajectory.yaml", joint_trajectory_yaml(job, false)}};
}

std::vector<ExportedFile> write_ros1(const Job& job) {
  return {ExportedFile{job.name + ".ros1.joint_trajectory.yaml", joint_trajectory_yaml(job, true)}};
}

std::vector<ExportedFile> write_csv(const Job& job) {
  std::string out;
  for (const std::string& line : header_lines(job, "CSV joint trajectory")) out += "# " + line + "\n";
  const bool rail = carriage_joint_name(job).has_value();
  out += std::string("time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,") + (rail ? "carriage_m," : "") + "gripper\n";
  for (const Sample& sample : samples(job)) {
    out += fixed(sample.time_s, 6);
    for (std::size_t i = 0; i < kinematics::kArmJoints; ++i) out += "," + fixed((*sample.q)[i], 9);
    if (rail) out += "," + fixed(*carriage_m(job, sample.move), 9);
    out += sample.closed ? ",1\n" : ",0\n";
  }
  return {ExportedFile{job.name + ".csv", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

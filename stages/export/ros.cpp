// trajectory_msgs/JointTrajectory as YAML (the form rostopic pub -f and genpy read), and CSV.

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
    out.push_back({move.time_from_start_s, &move.q, closed, label});
    if (move.gripper_after != GripperAction::none) {
      closed = move.gripper_after == GripperAction::close;
      out.push_back({move.time_from_start_s + move.hold_s, &move.q, closed,
                     label + ", holding while the gripper " + (closed ? "closes" : "opens")});
    }
  }
  return out;
}

}  // namespace

std::vector<ExportedFile> write_ros(const Job& job) {
  std::string out;
  out += "# trajectory_msgs/JointTrajectory: " + job.name + " for " + job.robot.name() +
         ", written by pipegrasp.\n";
  out += "# Positions are URDF joint values (rad). The robot must stand at the first point when\n";
  out += "# the trajectory starts. The gripper is not part of the message: it closes and opens\n";
  out += "# while the robot holds still between two points with equal positions.\n";
  out += "header:\n  seq: 0\n  stamp: {secs: 0, nsecs: 0}\n  frame_id: \"\"\n";
  out += "joint_names: [";
  for (std::size_t i = 0; i < job.robot.joints().size(); ++i)
    out += (i ? ", " : "") + std::string("\"") + job.robot.joints()[i].name + "\"";
  out += "]\npoints:\n";
  for (const Sample& sample : samples(job)) {
    const auto ns = static_cast<std::int64_t>(std::llround(sample.time_s * 1e9));
    out += "  # " + sample.note + "\n";
    out += "  - positions: [";
    for (std::size_t i = 0; i < sample.q->size(); ++i)
      out += (i ? ", " : "") + fixed((*sample.q)[i], 9);
    out += "]\n    time_from_start: {secs: " + std::to_string(ns / 1'000'000'000) +
           ", nsecs: " + std::to_string(ns % 1'000'000'000) + "}\n";
  }
  return {ExportedFile{job.name + ".joint_trajectory.yaml", std::move(out)}};
}

std::vector<ExportedFile> write_csv(const Job& job) {
  std::string out = "time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,gripper\n";
  for (const Sample& sample : samples(job)) {
    out += fixed(sample.time_s, 6);
    for (double q : *sample.q) out += "," + fixed(q, 9);
    out += sample.closed ? ",1\n" : ",0\n";
  }
  return {ExportedFile{job.name + ".csv", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

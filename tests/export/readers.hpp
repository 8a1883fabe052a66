#pragma once
// Readers of the exported programs, for the tests. No syntax checker for URScript, KRL or RAPID
// is packaged for this machine, so each reader knows its language's statement forms: every line
// must be a comment, blank, or one of the statements the exporter may write (in its exact form);
// blocks must be balanced (def/end, DEF/END, DEFDAT/ENDDAT, MODULE/ENDMODULE, PROC/ENDPROC);
// every referenced point must be declared. A reader also enforces the program's safety rules:
// the gripper output switches only after an exact stop (and, in KRL, after an advance-run stop).
// Any violation throws std::runtime_error naming the file and line.
//
// What a reader returns is the program's meaning: the moves in order with the angles as written
// (controller units), stops, gripper events and holds.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pipegrasp::exporter::test {

struct ReadMove {
  std::array<double, 6> angles{};  ///< as written: rad (URScript, ROS, CSV) or deg (KRL, RAPID)
  /// A rail's carriage as written: mm (RAPID eax_a, KRL E1), m (ROS's seventh joint, CSV's
  /// carriage_m); nothing where the program has none (RAPID 9E+09). KRL always has E1.
  std::optional<double> carriage;
  bool exact_stop = true;          ///< no blending into the next move
  int gripper_after = -1;          ///< −1 none, 1 closes, 0 opens (after the robot stopped)
  double hold_s = 0.0;             ///< wait after the gripper event / hold point
  double time_s = -1.0;            ///< arrival time (ROS, CSV only)
  /// The mass (kg) the controller is told the flange carries from here on, when the program
  /// changes it after this move's gripper event; −1 when it does not. RAPID: the tool's mass
  /// plus the GripLoad.
  double load_after_kg = -1.0;
};

struct ReadProgram {
  std::string name;  ///< def / DEF / MODULE name; empty for ROS and CSV
  std::vector<ReadMove> moves;
  int initial_gripper = -1;  ///< gripper state set before the first move (−1: not set)
  int gripper_output = -1;   ///< output number the program switches (URScript, KRL)
  std::string signal;        ///< the output signal's name (RAPID)
  std::vector<std::string> joint_names;  ///< ROS only
  double speed = 0.0;  ///< URScript v (rad/s), KRL $VEL_AXIS (%), RAPID VelSet (%)
  /// Vendor programs: the TCP in the flange frame (m) they declare, the load (kg) they declare
  /// before the first move, and the base or work object (the cell's world frame in the robot's
  /// base frame, KRL and RAPID) or the gravity vector (URScript, m/s², base frame).
  std::optional<Eigen::Isometry3d> tool;
  double initial_load_kg = -1.0;
  std::optional<Eigen::Isometry3d> base_T_world;
  std::optional<Eigen::Vector3d> gravity;
  std::string entry;  ///< the routine to run: URScript def, KRL DEF, RAPID PROC
};

ReadProgram read_urscript(const std::string& text);
/// Reads the .src together with the .dat it refers to; the two names must match.
ReadProgram read_krl(const std::string& src, const std::string& dat);
ReadProgram read_rapid(const std::string& text);
/// Parses with yaml-cpp and checks the trajectory_msgs/JointTrajectory fields, ROS 2's
/// (stamp {sec, nanosec}, no seq) or with `ros1` ROS 1's (seq, {secs, nsecs}). A point with the
/// same positions as the previous one is a hold: it becomes that move's hold_s. Six joints, or
/// seven when the last is a rail's carriage.
ReadProgram read_ros(const std::string& text, bool ros1 = false);
/// '#' comment lines, then the header `time_s,q1_rad,…,q6_rad[,carriage_m],gripper`; a row with the previous row's positions is a hold,
/// and the gripper may change only on such a row.
ReadProgram read_csv(const std::string& text);

}  // namespace pipegrasp::exporter::test

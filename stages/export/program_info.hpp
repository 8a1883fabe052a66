#pragma once
// What an exported program carries besides its motion (export/program.hpp).

#include <optional>
#include <string>

#include <Eigen/Geometry>

namespace pipegrasp::exporter {

/// What a program carries besides its motion: where it comes from and the load it lifts.
struct ProgramInfo {
  /// The order the program belongs to: it names the program (program_name_for) and its header.
  std::string order_id;
  std::string pipegrasp_version;  ///< e.g. "0.1.0"
  std::string input_hash;         ///< the digest of the order's inputs (result.json input_hash)
  /// The pipe held from grasp to release: its mass and centre of gravity in the TCP frame.
  double payload_mass_kg = 0;
  Eigen::Vector3d payload_cog_tcp_m = Eigen::Vector3d::Zero();
  /// A rail whose carriage stands still through the job: its joint name and position (m). A
  /// free carriage is the robot's joint 6 instead (kinematics::Robot::on_rail).
  struct LockedCarriage {
    std::string joint_name;
    double position_m = 0;
  };
  std::optional<LockedCarriage> locked_carriage;
};

}  // namespace pipegrasp::exporter

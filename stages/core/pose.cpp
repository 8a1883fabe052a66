#include "core/pose.hpp"

#include <cmath>
#include <sstream>

namespace pipegrasp {

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d read_point_mm(const Field& xyz_mm) {
  return Eigen::Vector3d(xyz_mm[0].as_double(), xyz_mm[1].as_double(), xyz_mm[2].as_double()) /
         1000.0;
}

Eigen::Isometry3d read_pose(const Field& pose) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.translation() = read_point_mm(pose["position_mm"]);
  if (pose.has("quaternion_wxyz")) {
    const Field q = pose["quaternion_wxyz"];
    Eigen::Quaterniond quaternion(q[0].as_double(), q[1].as_double(), q[2].as_double(),
                                  q[3].as_double());
    const double norm = quaternion.norm();
    if (!(std::fabs(norm - 1.0) <= 1e-6)) {
      std::ostringstream message;
      message.precision(9);
      message << "expected a unit quaternion (norm within 1e-6 of 1), got norm " << norm;
      q.fail(message.str());
    }
    result.linear() = quaternion.normalized().toRotationMatrix();
  } else {
    const Field rpy = pose["rpy_deg"];
    result.linear() = rotation_from_rpy(deg_to_rad(rpy[0].as_double()),
                                        deg_to_rad(rpy[1].as_double()),
                                        deg_to_rad(rpy[2].as_double()));
  }
  return result;
}

}  // namespace pipegrasp

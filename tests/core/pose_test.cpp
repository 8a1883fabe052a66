#include "core/pose.hpp"

#include <gtest/gtest.h>

namespace pipegrasp {
namespace {

Eigen::Isometry3d pose_of(const std::string& yaml) {
  const Document doc = Document::parse_unchecked(yaml, "pose.yaml");
  return read_pose(root_field(doc));
}

TEST(Pose, RollPitchYawAreFixedAxesXYZ) {
  const Eigen::Isometry3d p = pose_of("{position_mm: [1000, -2000, 500], rpy_deg: [0, 0, 90]}");
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(1.0, -2.0, 0.5), 1e-15));
  EXPECT_TRUE((p.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // R = Rz(yaw) Ry(pitch) Rx(roll): roll is applied first.
  const Eigen::Matrix3d r = rotation_from_rpy(deg_to_rad(90), deg_to_rad(90), 0);
  EXPECT_TRUE((r * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX(), 1e-15))
      << r * Eigen::Vector3d::UnitY();
}

TEST(Pose, QuaternionsMustBeUnit) {
  const Eigen::Isometry3d p = pose_of("{position_mm: [0, 0, 0], quaternion_wxyz: [0.7071067811865476, 0, 0, 0.7071067811865476]}");
  EXPECT_TRUE((p.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_NO_THROW(pose_of("{position_mm: [0, 0, 0], quaternion_wxyz: [1.0000005, 0, 0, 0]}"));
  try {
    pose_of("{position_mm: [0, 0, 0], quaternion_wxyz: [1, 1, 0, 0]}");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("quaternion_wxyz: expected a unit quaternion"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipegrasp

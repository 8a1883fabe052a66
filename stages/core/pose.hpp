#pragma once
// Poses in input files. A pose field is a mapping with `position_mm: [x, y, z]` and exactly one
// orientation: `rpy_deg: [roll, pitch, yaw]` (fixed axes: R = Rz(yaw) · Ry(pitch) · Rx(roll))
// or `quaternion_wxyz: [w, x, y, z]` (unit norm within 1e-6; normalised on reading).
// Internally poses are Eigen::Isometry3d in metres.

#include <Eigen/Geometry>

#include "core/document.hpp"

namespace pipegrasp {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kStandardGravity = 9.80665;  ///< m/s², the value pipegrasp uses
inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// R = Rz(yaw) · Ry(pitch) · Rx(roll), angles in radians.
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

/// Reads a pose field (see above). Throws InputError for a quaternion whose norm differs
/// from 1 by more than 1e-6.
Eigen::Isometry3d read_pose(const Field& pose);

/// Reads `[x, y, z]` in millimetres as metres.
Eigen::Vector3d read_point_mm(const Field& xyz_mm);

}  // namespace pipegrasp

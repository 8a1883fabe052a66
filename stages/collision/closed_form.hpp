#pragma once
// Closed-form geometry of the primitive shapes the segment sweep meets most: their exact
// axis-aligned boxes, and distance lower bounds (its clearance certificates need only those,
// and they cost a fraction of a GJK distance query).

#include <optional>

#include <Eigen/Geometry>
#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/bv/AABB.h>

namespace pipegrasp::collision {

/// The smallest axis-aligned box holding a box, capsule, cylinder or sphere at `pose` (FCL's
/// computeBV bounds a cylinder by the box around it instead); false for other shapes.
bool primitive_box(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose, fcl::AABBd& box);

/// All points within `radius` of the segment p–q (world, m).
struct SweptSphere {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  double radius = 0;
};

/// The swept sphere that holds a shape at `pose`: a capsule is one; a cylinder lies in the
/// capsule of its axis, length and radius; a sphere is one of zero length. Empty for others.
std::optional<SweptSphere> swept_sphere(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose);

/// Squared distance between the segment p–q and the box |x_i| ≤ half_i, both in the box's frame.
double segment_box_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& half);

/// A lower bound on the distance between two shapes (negative when they may intersect), in
/// closed form: between two swept spheres from their segments' distance, between a swept sphere
/// and a box from the segment's distance to the box. Empty for other pairs of shapes.
std::optional<double> distance_lower_bound(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& pose_a,
                                           const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& pose_b);

}  // namespace pipegrasp::collision

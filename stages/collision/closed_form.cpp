#include "collision/closed_form.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>

namespace pipegrasp::collision {

bool primitive_box(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose, fcl::AABBd& box) {
  auto around = [&](const Eigen::Vector3d& half) {
    box.min_ = pose.translation() - half;
    box.max_ = pose.translation() + half;
    return true;
  };
  const auto rotation = pose.linear();
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX:
      return around(rotation.cwiseAbs() * (static_cast<const fcl::Boxd&>(geometry).side / 2));
    case fcl::GEOM_CAPSULE: {
      const auto& capsule = static_cast<const fcl::Capsuled&>(geometry);
      return around((rotation.col(2).cwiseAbs() * (capsule.lz / 2)).array() + capsule.radius);
    }
    case fcl::GEOM_CYLINDER: {
      // Its end discs of radius r normal to the axis a span r·√(1 − a_i²) along axis i.
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      const Eigen::Vector3d axis = rotation.col(2);
      Eigen::Vector3d half;
      for (int i = 0; i < 3; ++i) {
        half[i] = std::fabs(axis[i]) * cylinder.lz / 2 + cylinder.radius * std::sqrt(std::max(0.0, 1 - axis[i] * axis[i]));
      }
      return around(half);
    }
    case fcl::GEOM_SPHERE: return around(Eigen::Vector3d::Constant(static_cast<const fcl::Sphered&>(geometry).radius));
    default: return false;
  }
}

std::optional<SweptSphere> swept_sphere(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose) {
  double half_length = 0;
  SweptSphere swept;
  switch (geometry.getNodeType()) {
    case fcl::GEOM_CAPSULE: {
      const auto& capsule = static_cast<const fcl::Capsuled&>(geometry);
      half_length = capsule.lz / 2;
      swept.radius = capsule.radius;
      break;
    }
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      half_length = cylinder.lz / 2;
      swept.radius = cylinder.radius;
      break;
    }
    case fcl::GEOM_SPHERE: swept.radius = static_cast<const fcl::Sphered&>(geometry).radius; break;
    default: return std::nullopt;
  }
  const Eigen::Vector3d half = pose.linear().col(2) * half_length;
  swept.p = pose.translation() - half;
  swept.q = pose.translation() + half;
  return swept;
}

// Along the segment each axis's excess over the box is linear between the parameters where the
// segment crosses a face plane, so the squared distance is one quadratic per piece between
// those parameters, minimised in closed form on each.
double segment_box_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& half) {
  const Eigen::Vector3d d = q - p;
  std::array<double, 8> cuts{};
  std::size_t count = 0;
  cuts[count++] = 0;
  cuts[count++] = 1;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    for (const double face : {-half[i], half[i]}) {
      const double t = (face - p[i]) / d[i];
      if (t > 0 && t < 1) cuts[count++] = t;
    }
  }
  for (std::size_t k = 1; k < count; ++k) {  // insertion sort of at most 8
    for (std::size_t m = k; m > 0 && cuts[m] < cuts[m - 1]; --m) std::swap(cuts[m], cuts[m - 1]);
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < count; ++k) {
    const double t0 = cuts[k], t1 = cuts[k + 1];
    const double middle = (t0 + t1) / 2;
    // f(t) = Σ (a_i + d_i·t)² over the axes outside the box on this piece.
    double aa = 0, ab = 0, bb = 0;
    for (int i = 0; i < 3; ++i) {
      const double x = p[i] + d[i] * middle;
      double a = 0;
      if (x > half[i]) a = p[i] - half[i];
      else if (x < -half[i]) a = p[i] + half[i];
      else continue;
      aa += a * a;
      ab += a * d[i];
      bb += d[i] * d[i];
    }
    const double t = bb > 0 ? std::clamp(-ab / bb, t0, t1) : t0;
    best = std::min(best, std::max(0.0, aa + 2 * ab * t + bb * t * t));
  }
  return best;
}

std::optional<double> distance_lower_bound(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& pose_a,
                                           const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& pose_b) {
  const std::optional<SweptSphere> swept_a = swept_sphere(a, pose_a);
  const std::optional<SweptSphere> swept_b = swept_sphere(b, pose_b);
  auto to_box = [](const SweptSphere& swept, const fcl::CollisionGeometryd& box, const Eigen::Isometry3d& box_pose) {
    const Eigen::Isometry3d box_T_world = box_pose.inverse();
    return std::sqrt(segment_box_distance_squared(box_T_world * swept.p, box_T_world * swept.q,
                                                  static_cast<const fcl::Boxd&>(box).side / 2)) -
           swept.radius;
  };
  if (swept_a && swept_b) {
    double s = 0, t = 0;
    Eigen::Vector3d closest_a, closest_b;
    const double squared = fcl::detail::closestPtSegmentSegment(swept_a->p, swept_a->q, swept_b->p, swept_b->q, &s,
                                                                &t, &closest_a, &closest_b);
    return std::sqrt(squared) - swept_a->radius - swept_b->radius;
  }
  if (swept_a && b.getNodeType() == fcl::GEOM_BOX) return to_box(*swept_a, b, pose_b);
  if (swept_b && a.getNodeType() == fcl::GEOM_BOX) return to_box(*swept_b, a, pose_a);
  return std::nullopt;
}

}  // namespace pipegrasp::collision

#include "collision/closed_form.hpp"

#include <cmath>
#include <memory>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/geometry/shape/utility.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

namespace pipegrasp::collision {
namespace {

double point_box_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& half) {
  return (x.cwiseAbs() - half).cwiseMax(0.0).norm();
}

// Rotations about z, y and x by drawn angles, and a drawn translation.
Eigen::Isometry3d random_pose(std::mt19937& random, std::uniform_real_distribution<double>& coordinate,
                              std::uniform_real_distribution<double>& angle) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(angle(random), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(angle(random), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(angle(random), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
  return pose;
}

TEST(SegmentBoxDistance, KnownCases) {
  const Eigen::Vector3d half(0.5, 0.25, 0.1);
  // Parallel to the top face, 0.3 above it, overhanging both ends.
  EXPECT_NEAR(std::sqrt(segment_box_distance_squared({-2, 0, 0.4}, {2, 0, 0.4}, half)), 0.3, 1e-15);
  // Through the box.
  EXPECT_EQ(segment_box_distance_squared({-2, 0.1, 0}, {2, -0.1, 0}, half), 0.0);
  // Nearest at an endpoint, beyond a corner: (0.5, 0.25, 0.1) + (0.3, 0.4, 0).
  EXPECT_NEAR(std::sqrt(segment_box_distance_squared({0.8, 0.65, 0.1}, {2, 2, 0.1}, half)), 0.5, 1e-15);
  // Passing a vertical edge diagonally: the edge at (0.5, 0.25) is 0.1·√2 from the line x + y = 0.95.
  EXPECT_NEAR(std::sqrt(segment_box_distance_squared({1.95, -1, 0}, {-0.05, 1, 0}, half)), 0.2 / std::sqrt(2.0), 1e-14);
  // Degenerate: a point.
  EXPECT_NEAR(std::sqrt(segment_box_distance_squared({0, 0, 1}, {0, 0, 1}, half)), 0.9, 1e-15);
}

// Against the minimum over 20001 points of the segment: the closed form may not exceed it and
// lies within the sampling step of it.
TEST(SegmentBoxDistance, EqualsTheDenselySampledMinimum) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1, 1), size(0.02, 0.6);
  constexpr int kSamples = 20001;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d half(size(random), size(random), size(random));
    const Eigen::Vector3d p(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d q(coordinate(random), coordinate(random), coordinate(random));
    double sampled = INFINITY;
    for (int k = 0; k < kSamples; ++k) {
      sampled = std::min(sampled, point_box_distance(p + (q - p) * (static_cast<double>(k) / (kSamples - 1)), half));
    }
    const double closed = std::sqrt(segment_box_distance_squared(p, q, half));
    ASSERT_LE(closed, sampled + 1e-12) << "trial " << trial;
    ASSERT_GE(closed, sampled - (q - p).norm() / (kSamples - 1) - 1e-12) << "trial " << trial;
  }
}

// distance_lower_bound never exceeds FCL's distance, and equals it where no shape is replaced by
// a larger one (capsules, spheres, boxes); cylinders are bounded by their capsules.
TEST(DistanceLowerBound, IsBelowFclsDistanceAndExactForCapsulesSpheresAndBoxes) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(-0.6, 0.6), size(0.02, 0.3), angle(-M_PI, M_PI);
  auto next_pose = [&] { return random_pose(random, coordinate, angle); };
  auto random_shape = [&](int kind) -> std::shared_ptr<fcl::CollisionGeometryd> {
    switch (kind) {
      case 0: return std::make_shared<fcl::Capsuled>(size(random), 2 * size(random));
      case 1: return std::make_shared<fcl::Sphered>(size(random));
      case 2: return std::make_shared<fcl::Cylinderd>(size(random), 2 * size(random));
      default: return std::make_shared<fcl::Boxd>(2 * size(random), 2 * size(random), 2 * size(random));
    }
  };
  int compared = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int kind_a = trial % 4, kind_b = (trial / 4) % 4;
    auto a = random_shape(kind_a);
    auto b = random_shape(kind_b);
    const Eigen::Isometry3d pose_a = next_pose(), pose_b = next_pose();
    const std::optional<double> bound = distance_lower_bound(*a, pose_a, *b, pose_b);
    if (kind_a == 3 && kind_b == 3) {
      EXPECT_FALSE(bound.has_value());
      continue;
    }
    ASSERT_TRUE(bound.has_value());
    fcl::CollisionObjectd object_a(a, pose_a), object_b(b, pose_b);
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_INDEP;
    request.distance_tolerance = 1e-10;
    fcl::DistanceResultd result;
    fcl::distance(&object_a, &object_b, request, result);
    if (result.min_distance <= 0) {
      EXPECT_LE(*bound, 1e-6) << "trial " << trial;
      continue;
    }
    ++compared;
    ASSERT_LE(*bound, result.min_distance + 1e-6) << "trial " << trial << " kinds " << kind_a << ", " << kind_b;
    if (kind_a != 2 && kind_b != 2) {
      ASSERT_NEAR(*bound, result.min_distance, 1e-5) << "trial " << trial << " kinds " << kind_a << ", " << kind_b;
    }
  }
  EXPECT_GT(compared, 1000);
}

// primitive_box equals FCL's computeBV for boxes, capsules and spheres; for a cylinder it lies
// inside FCL's box, holds the cylinder's end circles (where its extremes lie) and touches them.
TEST(PrimitiveBox, IsTheSmallestBoxAroundEachPrimitive) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> coordinate(-1, 1), size(0.01, 0.5), angle(-M_PI, M_PI);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Isometry3d pose = random_pose(random, coordinate, angle);
    fcl::AABBd fcl_box, box;
    switch (trial % 4) {
      case 0: {
        const fcl::Boxd shape(2 * size(random), 2 * size(random), 2 * size(random));
        fcl::computeBV(shape, pose, fcl_box);
        ASSERT_TRUE(primitive_box(shape, pose, box));
        break;
      }
      case 1: {
        const fcl::Capsuled shape(size(random), 2 * size(random));
        fcl::computeBV(shape, pose, fcl_box);
        ASSERT_TRUE(primitive_box(shape, pose, box));
        break;
      }
      case 2: {
        const fcl::Sphered shape(size(random));
        fcl::computeBV(shape, pose, fcl_box);
        ASSERT_TRUE(primitive_box(shape, pose, box));
        break;
      }
      default: {
        const fcl::Cylinderd shape(size(random), 2 * size(random));
        fcl::computeBV(shape, pose, fcl_box);
        ASSERT_TRUE(primitive_box(shape, pose, box));
        Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
        constexpr int kRimPoints = 3600;
        for (int end = -1; end <= 1; end += 2) {
          for (int k = 0; k < kRimPoints; ++k) {
            const double a = 2 * M_PI * k / kRimPoints;
            const Eigen::Vector3d point =
                pose * Eigen::Vector3d(shape.radius * std::cos(a), shape.radius * std::sin(a), end * shape.lz / 2);
            low = low.cwiseMin(point);
            high = high.cwiseMax(point);
          }
        }
        for (int i = 0; i < 3; ++i) {
          ASSERT_LE(box.min_[i], low[i] + 1e-12) << "trial " << trial;
          ASSERT_GE(box.max_[i], high[i] - 1e-12) << "trial " << trial;
          // The sampled circles miss the extremes by at most r·(1 − cos(π / kRimPoints)).
          ASSERT_GE(box.min_[i], low[i] - 1e-6 * shape.radius) << "trial " << trial;
          ASSERT_LE(box.max_[i], high[i] + 1e-6 * shape.radius) << "trial " << trial;
          ASSERT_GE(box.min_[i], fcl_box.min_[i] - 1e-12) << "trial " << trial;
          ASSERT_LE(box.max_[i], fcl_box.max_[i] + 1e-12) << "trial " << trial;
        }
        continue;
      }
    }
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(box.min_[i], fcl_box.min_[i], 1e-12) << "trial " << trial;
      ASSERT_NEAR(box.max_[i], fcl_box.max_[i], 1e-12) << "trial " << trial;
    }
  }
  fcl::AABBd box;
  EXPECT_FALSE(primitive_box(fcl::BVHModel<fcl::OBBRSSd>(), Eigen::Isometry3d::Identity(), box));
}

}  // namespace
}  // namespace pipegrasp::collision

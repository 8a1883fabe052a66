#pragma once
// A robot cell: named static obstacles (boxes, cylinders, spheres and triangle meshes) with
// poses in the world frame, the fixture the pipe rests on at the first waypoint, where the
// robot is mounted, and the pairs of names that may touch. Read from a cell file
// (schemas/cell.schema.yaml); immutable and shared by all threads.

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/input_error.hpp"
#include "frame/pipe_frame.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace pipegrasp::collision {

struct Obstacle {
  enum class Shape { box, cylinder, sphere, mesh };
  std::string name;
  Shape shape = Shape::box;
  Eigen::Isometry3d world_pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< m, centred on the pose
  double radius = 0;                                   ///< m (cylinder, sphere)
  double length = 0;                                   ///< m, cylinder along the pose's z
  std::filesystem::path mesh_file;                     ///< canonical (mesh)
  std::size_t triangle_count = 0;                      ///< mesh
  std::shared_ptr<const fcl::CollisionGeometry<double>> geometry;
};

class Cell {
 public:
  /// Reads a cell file. Mesh references resolve relative to the cell file and must lie inside
  /// `allowed_root`. Throws InputError (file, line, field, what was expected) for a schema
  /// violation (unknown shape, non-positive size, …), a duplicate obstacle name, a fixture
  /// entry that names no obstacle, a missing or unreadable mesh file, or a mesh without
  /// triangles.
  static Cell load(const std::filesystem::path& file, const std::filesystem::path& allowed_root);

  const std::string& id() const noexcept { return id_; }
  const std::filesystem::path& file() const noexcept { return file_; }
  const std::vector<Obstacle>& obstacles() const noexcept { return obstacles_; }
  /// Indices into obstacles() of the fixture the pipe rests on at waypoint 0.
  const std::vector<int>& fixture() const noexcept { return fixture_; }
  /// World pose of the robot's mounting plate.
  const Eigen::Isometry3d& robot_mount() const noexcept { return robot_mount_; }
  /// Where the cell file gives robot_mount, for messages about where the robot stands.
  const SourceLocation& robot_mount_location() const noexcept { return robot_mount_location_; }
  /// Pairs of names (obstacles, robot links, gripper parts, "pipe") never checked.
  const std::vector<std::pair<std::string, std::string>>& allowed_pairs() const noexcept {
    return allowed_pairs_;
  }
  /// Where each name of allowed_pairs() is given in the file (parallel to it), so that a name
  /// that turns out to match nothing once the robot is known can be reported at its field.
  const std::vector<std::array<frame::Origin, 2>>& allowed_pair_origins() const noexcept {
    return allowed_pair_origins_;
  }
  int obstacle_index(const std::string& name) const;

 private:
  std::string id_;
  std::filesystem::path file_;
  std::vector<Obstacle> obstacles_;
  std::vector<int> fixture_;
  Eigen::Isometry3d robot_mount_ = Eigen::Isometry3d::Identity();
  SourceLocation robot_mount_location_;
  std::vector<std::pair<std::string, std::string>> allowed_pairs_;
  std::vector<std::array<frame::Origin, 2>> allowed_pair_origins_;
};

}  // namespace pipegrasp::collision

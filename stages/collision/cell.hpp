#pragma once
// A robot cell: named static obstacles (boxes, cylinders, spheres and triangle meshes) with
// poses in the world frame, the fixture the pipe rests on at the first waypoint, where the
// robot is mounted, and the pairs of names that may touch. Read from a cell file
// (schemas/cell.schema.yaml); immutable and shared by all threads.

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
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

/// A linear external axis the robot's mounting plate travels on (cell file `rail`): at carriage
/// position s (m) the plate stands at Translation(direction · s) · robot_mount().
struct Rail {
  std::string name = "rail";     ///< the axis' joint name (ROS)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit, world
  double lower_m = 0, upper_m = 0;  ///< travel; lower_m ≤ 0 ≤ upper_m, lower_m < upper_m
  double max_speed_m_s = 0;
  double max_acceleration_m_s2 = 0;
  /// The carriage's collision shapes, world poses with the carriage at position 0 (no meshes).
  std::vector<Obstacle> carriage;
  SourceLocation location;  ///< of `rail` in the cell file
  /// Translation(direction · position_m) as an isometry.
  Eigen::Isometry3d offset(double position_m) const;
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
  /// The rail the robot's mount travels on, when the cell has one.
  const std::optional<Rail>& rail() const noexcept { return rail_; }
  /// The cell with its rail's carriage standing at `position_m`: the carriage shapes become
  /// obstacles there (after the others, in the file's order) and robot_mount() moves with it.
  /// Expects rail().
  Cell with_carriage_locked_at(double position_m) const;

 private:
  std::string id_;
  std::filesystem::path file_;
  std::vector<Obstacle> obstacles_;
  std::vector<int> fixture_;
  Eigen::Isometry3d robot_mount_ = Eigen::Isometry3d::Identity();
  SourceLocation robot_mount_location_;
  std::vector<std::pair<std::string, std::string>> allowed_pairs_;
  std::vector<std::array<frame::Origin, 2>> allowed_pair_origins_;
  std::optional<Rail> rail_;
};

}  // namespace pipegrasp::collision

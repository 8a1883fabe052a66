#pragma once
// Collision checking of the robot, its gripper and the carried pipe against a cell and against
// each other, with a safety distance.
//
// CollisionModel is immutable and shared by all threads: the moving bodies (every URDF
// collision primitive of the robot's chain, the gripper's primitives, one capsule of the
// pipe's outer radius per pipe section), the static obstacles of the cell in an FCL broadphase
// tree built once, and the allowed-collision matrix. CollisionWorkspace is the per-thread
// scratch: FCL objects for the moving bodies, link poses, and the pipe's attachment to the TCP.
// The workspace allocates nothing per check (FCL's narrowphase allocates internally).
//
// What is checked, with the safety distance d (a pair passes when its bodies are at least d
// apart):
// - every moving body against every obstacle, except pairs the cell allows;
// - robot links against each other, except links whose moving joints are adjacent in the
//   chain (joint indices differing by at most one; the base counts as joint −1) — the gripper
//   counts as part of the last link — and the links behind the three wrist joints against each
//   other;
// - pipe sections against robot links and the gripper, except the gripper's fingers (gripper
//   shapes named `finger…`) against the grasped section;
// - the pipe against the fixture: not at waypoint 0, where it rests on it; on the segment from
//   waypoint 0 to 1 with no margin (the pipe must lift off without pushing into the supports);
//   with the full margin after that.
//
// How d is applied: each moving body has an inflated twin (sphere and capsule radii + d; box
// edges + 2d; cylinder radius + d and length + 2d) that contains every point within d of the
// body. A pair whose inflated twin does not touch the other body is clear. For spheres and
// capsules the twin is exact, so touching means closer than d; for boxes and cylinders the
// twin is larger than needed, so a touching pair is settled by an exact FCL distance query.
// MarginMethod::distance_queries skips the twins and asks FCL for the distance of every pair
// whose bounding boxes come within d; both give the same answers (bench/collision_bench.cpp
// measures them).
//
// Between waypoints the motion is linear in joint space and checked at interior states no
// further apart than `max_joint_step_rad` in any arm joint and `max_carriage_step_m` in a rail's
// carriage (both end states are checked as waypoints by the caller).
//
// A robot on a rail (kinematics::Robot::on_rail) travels with everything on its mount: the
// cell's carriage shapes (Cell::rail) become moving bodies fixed to the base link, named and
// allowed as the cell file names them; a carriage that stands still is the cell's business
// (Cell::with_carriage_locked_at makes its shapes obstacles).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "collision/cell.hpp"
#include "frame/pipe_frame.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::collision {

/// How the safety distance is tested for a pair whose bounding boxes come within it.
enum class MarginMethod {
  inflated_shapes,   ///< collide the inflated twin first; exact distance only where needed
  distance_queries,  ///< an exact FCL distance query for every such pair
};

struct CollisionSettings {
  double safety_distance_m = 0.010;
  double max_joint_step_rad = 0.017453292519943295;  ///< 1°
  /// The largest carriage motion between checked states (m), for a robot on a rail.
  double max_carriage_step_m = 0.010;
  MarginMethod margin_method = MarginMethod::inflated_shapes;
};

/// Where along the trajectory a check is made; decides how the pipe may touch the fixture.
enum class Phase {
  at_fixture,       ///< waypoint 0: the pipe rests on the fixture
  leaving_fixture,  ///< the segment from waypoint 0 to 1: the pipe may not penetrate it
  carrying,         ///< everything after: the full margin everywhere
};

/// The pair that failed a check.
struct Contact {
  int body = -1;                   ///< moving body index
  int other = -1;                  ///< obstacle index, or moving body index
  bool other_is_obstacle = true;
  double distance_m = 0;           ///< below the margin; 0 when the bodies intersect
};

class CollisionModel {
 public:
  enum class BodyKind { link, gripper, pipe };
  struct Body {
    std::string name;      ///< as in diagnostics: "link_4", "finger_left", "pipe:S5"
    std::string acm_name;  ///< as in allowed pairs: the link name, the gripper part, "pipe"
    BodyKind kind = BodyKind::link;
    int link = -1;         ///< index into Robot::links() (links); -1 otherwise
    int joint = -1;        ///< moving joint the body follows (gripper: 5)
    int section = -1;      ///< pipe section (pipe bodies)
    bool finger = false;
  };

  /// Throws InputError if an allowed pair of the cell names neither an obstacle, a robot link,
  /// a gripper part nor "pipe".
  CollisionModel(const kinematics::Robot& robot, const Cell& cell, const frame::PipeFrame& pipe,
                 const CollisionSettings& settings);

  const std::vector<Body>& bodies() const noexcept;
  const Cell& cell() const noexcept;
  const kinematics::Robot& robot() const noexcept;
  const CollisionSettings& settings() const noexcept;
  /// "link_4 vs cabinet_north (6.3 mm)".
  std::string describe(const Contact& contact) const;
  /// Number of body pairs and body–obstacle pairs checked (allowed pairs excluded).
  std::size_t checked_pair_count() const;

 private:
  friend class CollisionWorkspace;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// For segment_free: a state to check before any other, such as where a neighbouring motion
/// failed, and where this motion failed.
struct SweepHint {
  double try_first_t = -1;  ///< segment parameter in (0, 1) of the state to try first; else none
  double failed_at_t = -1;  ///< on failure, the failing state's parameter k/steps; else −1
};

class CollisionWorkspace {
 public:
  explicit CollisionWorkspace(const CollisionModel& model);
  ~CollisionWorkspace();
  CollisionWorkspace(const CollisionWorkspace&) = delete;
  CollisionWorkspace& operator=(const CollisionWorkspace&) = delete;
  CollisionWorkspace(CollisionWorkspace&&) noexcept;

  /// Carries the pipe rigidly at the TCP: tcp_T_pipe is the inverse of the grasp pose B_e^P.
  void attach_pipe(const Eigen::Isometry3d& tcp_T_pipe, int grasped_section);
  /// Checks the robot and gripper only.
  void detach_pipe();

  /// True when configuration q keeps every checked pair at least the safety distance apart.
  /// On failure, fills `contact` (when given) with the first failing pair found.
  bool configuration_free(const kinematics::Joints& q, Phase phase, Contact* contact = nullptr);

  /// True when every interior state of the joint-space motion q0 → q1 (at the model's
  /// resolution) is free: exactly the answer of configuration_free at each of them. The middle
  /// state is checked first; then a sweep evaluates each pair only at the states where its
  /// clearance at an earlier one may have run out (see the source). A hint's state, when
  /// given, is checked before all of them. On failure `contact` gets the first failing pair of
  /// the hint's state, else of the middle state, else of the first failing state;
  /// `states_checked` (when given) receives the number of states at which anything was
  /// evaluated.
  bool segment_free(const kinematics::Joints& q0, const kinematics::Joints& q1, Phase phase,
                    Contact* contact = nullptr, int* states_checked = nullptr, SweepHint* hint = nullptr);

  /// The first pair of a body that no joint moves (the robot's base and what is fixed to it)
  /// and an obstacle closer than the safety distance, in configuration_free's order: such a
  /// pair fails every configuration. Nothing when there is none, and always nothing on a rail,
  /// which moves every body.
  std::optional<Contact> fixed_body_contact();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pipegrasp::collision

#pragma once
// The approach to the grasp and the retreat after release: the straight TCP motions that turn
// the optimised path into a whole robot job.
//
// Geometry. Let T_0 be the TCP pose at waypoint 0 (the grasp) and T_n the TCP pose at the last
// waypoint (the release), z their TCP z axes (the approach direction, from the gripper into the
// pipe) and d the approach distance (the order's approach.distance_mm). The pre-grasp pose is T_0 moved by −d·z (the
// orientation kept); the approach is the straight line pre-grasp → grasp; the retreat is the
// straight line T_n → T_n moved by −d·z. Each line is sampled at most `step_m` apart (both ends
// included); every sample gets the IK solution nearest (Euclidean in joint space) to the
// configuration of its neighbour on the side of the path, so that the samples follow the
// optimised path's IK branch: the approach is solved outwards from the grasp configuration and
// then reversed, the retreat outwards from the release configuration. A sample whose nearest
// solution moves some joint by more than `max_joint_jump_rad` from its neighbour counts as a
// failure: the branch is not continuous along the line (a wrist flip), so the joint-interpolated
// motion would leave it.
//
// Collision. Each sample is checked with configuration_free and each consecutive pair with
// segment_free (joint-space motion at the collision model's resolution), with the model's
// safety distance, in a collision workspace of its own. The pipe is not carried on either
// motion:
// - on the way in the pipe rests on the fixture and does not move with the gripper; the
//   collision model knows the pipe only as bodies carried at the TCP, so the robot and gripper
//   are checked against the cell alone;
// - the pipe travels attached only on the carry from the fixture to the release pose, which
//   the evaluator already checks with the pipe attached: the gripper opens at the last waypoint
//   before the retreat, so the pipe stays at the station and the gripper leaves without it. Checking the retreat with the pipe carried
//   would drag a pipe that no longer moves through the jig it was placed in and reject sound
//   grasps. `pipe_attached_on_retreat` gives the literal reading where a cell wants it.
// Not checked, on either motion: the robot against the stationary pipe (it is not an obstacle of
// the cell). Along the approach axis the open fingers straddle the pipe, so the gripper moves
// away from or onto it along its own axis; links far from the TCP are not covered.
//
// The outcome is deterministic: the same problem, grasp and configurations give the same
// samples, configurations and messages.

#include <optional>
#include <string>
#include <vector>

#include "collision/collision_model.hpp"
#include "frame/pipe_frame.hpp"
#include "kinematics/ik.hpp"

namespace pipegrasp::evaluate {

struct ApproachCheckSettings {
  /// Largest TCP distance (m, > 0) between consecutive samples of a line.
  double step_m = 0.005;
  /// Largest change of any joint (rad) between consecutive samples; beyond it the IK branch is
  /// taken as discontinuous along the line.
  double max_joint_jump_rad = 0.35;
  /// Check the retreat with the pipe still carried at the TCP (see the top of this file).
  bool pipe_attached_on_retreat = false;
};

/// One straight motion, approach or retreat.
struct LegResult {
  bool ok = true;
  /// Empty when ok; otherwise one sentence naming the sample or the pair of samples and the
  /// cause, e.g. "approach samples 3->4 (85 mm and 80 mm from the grasp): link_3 vs rail (4.2
  /// mm)". Samples are numbered in travel order from 0.
  std::string failure;
  /// Configurations in travel order, both ends included: the approach from the pre-grasp
  /// (front) to the grasp configuration (back), the retreat from the release configuration
  /// (front) to the retracted pose (back), `samples` + 1 entries when `complete`. A sample
  /// without a usable IK solution ends the list (and the leg fails); a failed collision check
  /// does not, so that a job whose order does not ask for checked approaches can still be
  /// exported.
  std::vector<kinematics::Joints> q;
  int samples = 0;          ///< number of intervals the line is cut into
  bool complete = false;    ///< every sample has a configuration
};

struct ApproachRetreat {
  LegResult approach;
  LegResult retreat;
  /// The joint moves home → pre-grasp and retreat end → home (q: the two ends; on a rail three,
  /// the carriage travelling with the arm at home between home and home beside the job, kinematics::with_external_axes_of), when
  /// the request names a home and the approach and retreat are complete. They belong to the job, not to
  /// the search: ok() leaves them out, job_ok() does not.
  std::optional<LegResult> from_home, to_home;
  bool ok() const noexcept { return approach.ok && retreat.ok; }
  /// The first failure ("" when ok): the approach's, else the retreat's.
  const std::string& failure() const noexcept { return approach.ok ? retreat.failure : approach.failure; }
  /// The whole job's legs, home moves included, are free and complete.
  bool job_ok() const noexcept { return job_failure().empty(); }
  /// The first failure among the approach, the retreat and the home moves ("" when none).
  const std::string& job_failure() const noexcept;
};

/// The two ends of a job's straight legs.
struct ApproachRequest {
  Eigen::Isometry3d grasp_tcp = Eigen::Isometry3d::Identity();    ///< T_0 (world, m)
  Eigen::Isometry3d release_tcp = Eigen::Isometry3d::Identity();  ///< T_n (world, m)
  kinematics::Joints grasp_q;    ///< the chosen configuration at waypoint 0, reaching T_0
  kinematics::Joints release_q;  ///< the chosen configuration at the last waypoint, reaching T_n
  double distance_m = 0;         ///< d ≥ 0
  /// The robot's home pose: when set, the joint moves home → pre-grasp and retreat end → home
  /// are checked too (ApproachRetreat::from_home, to_home), each state at the collision model's
  /// resolution like the approach, without the pipe.
  std::optional<kinematics::Joints> home;
  /// The grasp B_e^P (tcp_T_pipe is its inverse) and section, for pipe_attached_on_retreat only.
  Eigen::Isometry3d tcp_T_pipe = Eigen::Isometry3d::Identity();
  int grasped_section = -1;
};

/// Builds and checks the approach and retreat of `request` for the robot of `model`. Uses
/// `collision` (a workspace of `model` that carries no pipe, or the pipe for the retreat when
/// settings.pipe_attached_on_retreat asks; it is left so) and `ik` as scratch. With a distance
/// of 0 both legs are the single configuration given and pass.
ApproachRetreat plan_approach_retreat(const collision::CollisionModel& model, collision::CollisionWorkspace& collision,
                                      kinematics::IkSolutions& ik, const ApproachRequest& request,
                                      const ApproachCheckSettings& settings = {});

}  // namespace pipegrasp::evaluate

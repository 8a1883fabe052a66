#include "evaluate/approach.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>


namespace pipegrasp::evaluate {
namespace {

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1000.0);
  return text;
}

// One straight leg: `end_q` at `end_pose`, samples outwards along −z of that pose.
struct Leg {
  const char* name;          // "approach" / "retreat"
  const char* reference;     // "the grasp" / "the release"
  bool outward_is_travel;    // retreat: travel order = outward order; approach: reversed
};

// Distance from the path end of the sample with travel index t.
double distance_of(const Leg& leg, int t, int samples, double distance_m) {
  const int outward = leg.outward_is_travel ? t : samples - t;
  return distance_m * outward / samples;
}

std::string sample_text(const Leg& leg, int t, int samples, double distance_m) {
  return std::string(leg.name) + " sample " + std::to_string(t) + " (" +
         millimetres(distance_of(leg, t, samples, distance_m)) + " from " + leg.reference + ")";
}

LegResult plan_leg(const collision::CollisionModel& model, collision::CollisionWorkspace& collision,
                   kinematics::IkSolutions& ik, const Leg& leg, const Eigen::Isometry3d& end_pose,
                   const kinematics::Joints& end_q, double distance, collision::Phase phase,
                   const ApproachCheckSettings& settings) {
  LegResult result;
  if (!(distance > 0)) {
    result.q = {end_q};
    result.complete = true;
    return result;
  }
  const int samples = std::max(1, static_cast<int>(std::ceil(distance / settings.step_m - 1e-9)));
  result.samples = samples;
  const Eigen::Vector3d back = -end_pose.linear().col(2);

  // Outwards from the path's configuration, nearest solution to the previous sample each time.
  std::vector<kinematics::Joints> outward{end_q};
  for (int k = 1; k <= samples; ++k) {
    Eigen::Isometry3d pose = end_pose;
    pose.translation() += back * (distance * k / samples);
    // The carriage stands still on the straight legs.
    kinematics::solve_ik(model.robot(), pose, ik, model.robot().rail() ? end_q[kinematics::kArmJoints] : 0.0);
    const int t = leg.outward_is_travel ? k : samples - k;
    if (ik.count == 0) {
      result.ok = false;
      result.failure = sample_text(leg, t, samples, distance) + ": no IK solution within the joint limits";
      break;
    }
    const kinematics::Joints& previous = outward.back();
    int best = 0;
    double best_distance = kinematics::squared_distance(ik.q[0], previous);
    for (int c = 1; c < ik.count; ++c) {
      const double d = kinematics::squared_distance(ik.q[static_cast<std::size_t>(c)], previous);
      if (d < best_distance) {
        best_distance = d;
        best = c;
      }
    }
    const kinematics::Joints& q = ik.q[static_cast<std::size_t>(best)];
    std::size_t worst_joint = 0;
    for (std::size_t j = 1; j < q.size(); ++j) {
      if (std::abs(q[j] - previous[j]) > std::abs(q[worst_joint] - previous[worst_joint])) worst_joint = j;
    }
    const double jump = std::abs(q[worst_joint] - previous[worst_joint]);
    if (jump > settings.max_joint_jump_rad) {
      char text[96];
      std::snprintf(text, sizeof text, ": the nearest IK solution turns joint %zu by %.1f deg (branch not continuous)",
                    worst_joint + 1, jump * 180.0 / M_PI);
      result.ok = false;
      result.failure = sample_text(leg, t, samples, distance) + text;
      break;
    }
    outward.push_back(q);
  }
  result.q = outward;
  if (!leg.outward_is_travel) std::reverse(result.q.begin(), result.q.end());
  result.complete = static_cast<int>(outward.size()) == samples + 1;
  if (!result.complete) return result;

  for (int t = 0; t <= samples; ++t) {
    collision::Contact contact;
    if (!collision.configuration_free(result.q[static_cast<std::size_t>(t)], phase, &contact)) {
      result.ok = false;
      result.failure = sample_text(leg, t, samples, distance) + ": " + model.describe(contact);
      return result;
    }
  }
  for (int t = 0; t < samples; ++t) {
    collision::Contact contact;
    if (!collision.segment_free(result.q[static_cast<std::size_t>(t)], result.q[static_cast<std::size_t>(t + 1)],
                                phase, &contact)) {
      result.ok = false;
      result.failure = std::string(leg.name) + " samples " + std::to_string(t) + "->" + std::to_string(t + 1) + " (" +
                       millimetres(distance_of(leg, t, samples, distance)) + " and " +
                       millimetres(distance_of(leg, t + 1, samples, distance)) + " from " + leg.reference +
                       "): " + model.describe(contact);
      return result;
    }
  }
  return result;
}

// The joint moves through `q` between the home pose and the job, checked without the pipe; the
// home poses among them are checked as configurations too.
LegResult plan_home_move(const collision::CollisionModel& model, collision::CollisionWorkspace& collision,
                         std::vector<kinematics::Joints> q, std::size_t homes_from, std::size_t homes_to,
                         const char* name, collision::Phase phase) {
  LegResult result;
  result.q = std::move(q);
  result.samples = static_cast<int>(result.q.size()) - 1;
  result.complete = true;
  collision::Contact contact;
  for (std::size_t k = homes_from; k < homes_to && result.ok; ++k) {
    if (!collision.configuration_free(result.q[k], phase, &contact)) {
      result.ok = false;
      result.failure = std::string("the home pose") + (homes_to - homes_from > 1 && k > homes_from ? " beside the job" : "") +
                       ": " + model.describe(contact);
    }
  }
  for (std::size_t k = 1; k < result.q.size() && result.ok; ++k) {
    if (!collision.segment_free(result.q[k - 1], result.q[k], phase, &contact)) {
      result.ok = false;
      result.failure = std::string(name) + ": " + model.describe(contact);
    }
  }
  return result;
}

}  // namespace

const std::string& ApproachRetreat::job_failure() const noexcept {
  static const std::string none;
  for (const LegResult* leg : {&approach, &retreat}) {
    if (!leg->ok || !leg->complete) return leg->failure;
  }
  for (const std::optional<LegResult>* leg : {&from_home, &to_home}) {
    if (*leg && !(*leg)->ok) return (*leg)->failure;
  }
  return none;
}

ApproachRetreat plan_approach_retreat(const collision::CollisionModel& model, collision::CollisionWorkspace& collision,
                                      kinematics::IkSolutions& ik, const ApproachRequest& request,
                                      const ApproachCheckSettings& settings) {
  ApproachRetreat result;
  collision.detach_pipe();
  result.approach = plan_leg(model, collision, ik, Leg{"approach", "the grasp", false}, request.grasp_tcp,
                             request.grasp_q, request.distance_m, collision::Phase::at_fixture, settings);
  if (settings.pipe_attached_on_retreat) collision.attach_pipe(request.tcp_T_pipe, request.grasped_section);
  result.retreat = plan_leg(model, collision, ik, Leg{"retreat", "the release", true}, request.release_tcp,
                            request.release_q, request.distance_m, collision::Phase::carrying, settings);
  if (request.home && result.approach.complete && result.retreat.complete) {
    collision.detach_pipe();
    const kinematics::Joints& home = *request.home;
    const kinematics::Joints& pre_grasp = result.approach.q.front();
    const kinematics::Joints& retreat_end = result.retreat.q.back();
    if (home.size() > kinematics::kArmJoints) {
      // On a rail the robot travels folded at home: the carriage moves with the arm at its
      // home pose, and the arm moves with the carriage standing (motion.hpp).
      const kinematics::Joints home_at_grasp = kinematics::with_external_axes_of(home, pre_grasp);
      const kinematics::Joints home_at_release = kinematics::with_external_axes_of(home, retreat_end);
      result.from_home = plan_home_move(model, collision, {home, home_at_grasp, pre_grasp}, 0, 2,
                                        "the move from home to the pre-grasp", collision::Phase::at_fixture);
      result.to_home = plan_home_move(model, collision, {retreat_end, home_at_release, home}, 1, 3,
                                      "the move from the retreat to home", collision::Phase::carrying);
    } else {
      result.from_home = plan_home_move(model, collision, {home, pre_grasp}, 0, 1,
                                        "the move from home to the pre-grasp", collision::Phase::at_fixture);
      result.to_home = plan_home_move(model, collision, {retreat_end, home}, 1, 2,
                                      "the move from the retreat to home", collision::Phase::carrying);
    }
    if (settings.pipe_attached_on_retreat) collision.attach_pipe(request.tcp_T_pipe, request.grasped_section);
  }
  return result;
}

}  // namespace pipegrasp::evaluate

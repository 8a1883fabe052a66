// URScript for UR controllers (CB3 and e-Series): one def … end program of movej commands.

#include <algorithm>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

namespace {
// UR's own value of g (its installation's default gravity).
constexpr double kStandardGravity_m_s2 = 9.82;
}  // namespace

std::vector<ExportedFile> write_urscript(const Job& job) {
  const MotionSettings& s = job.motion.settings;
  const int output = job.robot.controller().gripper_output;
  // movej's v is the speed of the leading axis, whichever it is; the slowest joint's limit keeps
  // every joint within speed_fraction of its own limit.
  double slowest = job.robot.joints()[0].limit.max_velocity;
  for (const auto& joint : job.robot.joints())
    slowest = std::min(slowest, joint.limit.max_velocity);
  const double v = s.speed_fraction * slowest;
  const double a = v / s.acceleration_time_s;
  const std::string speed = "a=" + fixed(a, 6) + ", v=" + fixed(v, 6);
  auto gripper = [&](bool close) {
    return "  set_standard_digital_out(" + std::to_string(output) + ", " +
           (close ? "True" : "False") + ")\n";
  };

  auto payload = [](const FlangeLoad& load) {
    const Eigen::Vector3d& c = load.cog_flange_m;
    return "  set_payload(" + fixed(load.mass_kg, 3) + ", [" + fixed(c.x(), 6) + ", " + fixed(c.y(), 6) + ", " +
           fixed(c.z(), 6) + "])\n";
  };
  // set_gravity takes the acceleration that holds the robot up (g away from the earth's centre)
  // in the base frame; an inverted mount has it along the base's −z.
  const Eigen::Vector3d up = base_T_world(job).linear() * Eigen::Vector3d(0, 0, kStandardGravity_m_s2);
  const Eigen::Isometry3d& tcp = job.robot.flange_T_tcp();
  const Eigen::Vector3d rv = rotation_vector(tcp.linear());

  std::string out;
  for (const std::string& line : header_lines(job, "URScript program")) out += "# " + line + "\n";
  out += "# Joint positions are controller angles in rad; speeds " +
         std::to_string(percent(s.speed_fraction, 0, 100)) + " % of the joint limits.\n";
  out += "# Standard digital output " + std::to_string(output) +
         " drives the gripper: True closes, False opens.\n";
  out += "# set_tcp: the TCP in the flange frame; set_payload: the gripper, from the grasp to the release\n";
  out += "# the gripper holding the pipe (centre of gravity in the flange frame); set_gravity: the mounting.\n";
  out += "def " + job.name + "():\n";
  out += "  set_gravity([" + fixed(up.x(), 6) + ", " + fixed(up.y(), 6) + ", " + fixed(up.z(), 6) + "])\n";
  out += "  set_tcp(p[" + fixed(tcp.translation().x(), 6) + ", " + fixed(tcp.translation().y(), 6) + ", " +
         fixed(tcp.translation().z(), 6) + ", " + fixed(rv.x(), 9) + ", " + fixed(rv.y(), 9) + ", " +
         fixed(rv.z(), 9) + "])\n";
  out += payload(gripper_load(job));
  out += gripper(false);
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    const Move& move = job.motion.moves[k];
    const double r = move.kind == MoveKind::carry ? s.carry_blend_m : 0.0;
    out += "  # move " + std::to_string(k) + ": " + std::string(to_string(move.kind)) + "\n";
    out += "  movej([";
    for (std::size_t i = 0; i < job.controller[k].size(); ++i)
      out += (i ? ", " : "") + fixed(job.controller[k][i], 9);
    out += "], " + speed + ", r=" + fixed(r, 4) + ")\n";
    if (move.gripper_after != GripperAction::none) {
      // movej with r=0 returns only once the robot stands still, so the output switches there.
      out += gripper(move.gripper_after == GripperAction::close);
      out += "  sleep(" + fixed(move.hold_s, 3) + ")\n";
      out += payload(move.gripper_after == GripperAction::close ? gripper_and_pipe_load(job) : gripper_load(job));
    }
  }
  out += "end\n";
  return {ExportedFile{job.name + ".script", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

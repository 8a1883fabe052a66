// URScript for UR controllers (CB3 and e-Series): one def … end program of movej commands.

#include <algorithm>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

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

  std::string out;
  out +=
      "# URScript program " + job.name + " for " + job.robot.name() + ", written by pipegrasp.\n";
  out += "# Joint positions are controller angles in rad; speeds " +
         std::to_string(percent(s.speed_fraction, 0, 100)) + " % of the joint limits.\n";
  out += "# Standard digital output " + std::to_string(output) +
         " drives the gripper: True closes, False opens.\n";
  out += "def " + job.name + "():\n";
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
    }
  }
  out += "end\n";
  return {ExportedFile{job.name + ".script", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

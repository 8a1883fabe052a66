// ABB RAPID (RobotWare 6 and 7): one module with CONST jointtargets and PROC main.

#include <array>
#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

namespace {

// Radii (mm) of RAPID's predefined zonedata z0 … z200; z0 is really 0.3 mm.
constexpr std::array<int, 14> kZones = {0, 1, 5, 10, 15, 20, 30, 40, 50, 60, 80, 100, 150, 200};

// The largest predefined zone whose radius does not exceed the blend radius, or fine.
std::string zone_for(double blend_m) {
  const double blend_mm = blend_m * 1000.0;
  if (blend_mm < 0.3) return "fine";
  std::string zone = "z0";
  for (int z : kZones) {
    if (z <= blend_mm) zone = "z" + std::to_string(z);
  }
  return zone;
}

}  // namespace

std::vector<ExportedFile> write_rapid(const Job& job) {
  const MotionSettings& s = job.motion.settings;
  const std::string signal = "doGripper" + std::to_string(job.robot.controller().gripper_output);
  const std::string carry_zone = zone_for(s.carry_blend_m);
  auto target = [](std::size_t k) { return "jt" + std::to_string(k + 1); };

  std::string out;
  out += "MODULE " + job.name + "\n";
  out += "  ! RAPID program " + job.name + " for " + job.robot.name() + ", written by pipegrasp.\n";
  out += "  ! Joint angles in degrees; digital output " + signal +
         " drives the gripper: 1 closes, 0 opens.\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    out += "  CONST jointtarget " + target(k) + ":=[[";
    for (std::size_t i = 0; i < job.controller[k].size(); ++i)
      out += (i ? "," : "") + fixed(degrees(job.controller[k][i]), 6);
    out += "],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];\n";
  }
  out += "  PROC main()\n";
  // VelSet scales the programmed speed vmax to the speed fraction; AccSet takes 20 % at least.
  out += "    VelSet " + std::to_string(percent(s.speed_fraction, 1, 100)) + ",5000;\n";
  out += "    AccSet " + std::to_string(percent(s.speed_fraction, 20, 100)) + ",100;\n";
  out += "    SetDO " + signal + ",0;\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    const Move& move = job.motion.moves[k];
    const std::string zone = move.kind == MoveKind::carry ? carry_zone : "fine";
    out += "    ! move " + std::to_string(k) + ": " + std::string(to_string(move.kind)) + "\n";
    out += "    MoveAbsJ " + target(k) + ",vmax," + zone + ",tool0;\n";
    if (move.gripper_after != GripperAction::none) {
      // A fine point holds the program until the robot stands there, so SetDO switches then.
      out +=
          "    SetDO " + signal + (move.gripper_after == GripperAction::close ? ",1;\n" : ",0;\n");
      out += "    WaitTime " + fixed(move.hold_s, 3) + ";\n";
    }
  }
  out += "  ENDPROC\n";
  out += "ENDMODULE\n";
  return {ExportedFile{job.name + ".mod", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

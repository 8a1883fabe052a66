// KUKA KRL for KRC4 (KSS 8): NAME.src with the motion and NAME.dat with the E6AXIS points.

#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

std::vector<ExportedFile> write_krl(const Job& job) {
  const MotionSettings& s = job.motion.settings;
  const std::string output = "$OUT[" + std::to_string(job.robot.controller().gripper_output) + "]";
  const int speed = percent(s.speed_fraction, 1, 100);
  const bool blend = s.carry_blend_m > 0.0;
  auto point = [](std::size_t k) { return "XP" + std::to_string(k + 1); };

  std::string dat;
  dat += "DEFDAT " + job.name + "\n";
  dat += ";pipegrasp: axis angles A1..A6 of " + job.robot.name() + " in degrees\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    dat += "DECL E6AXIS " + point(k) + "={";
    for (std::size_t i = 0; i < job.controller[k].size(); ++i)
      dat +=
          (i ? ",A" : "A") + std::to_string(i + 1) + " " + fixed(degrees(job.controller[k][i]), 6);
    dat += ",E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0}\n";
  }
  dat += "ENDDAT\n";

  std::string src;
  src += "DEF " + job.name + "( )\n";
  src += ";KRL program " + job.name + " for " + job.robot.name() + ", written by pipegrasp.\n";
  src += ";Points are declared in " + job.name + ".dat; " + output +
         " drives the gripper: TRUE closes, FALSE opens.\n";
  src += "BAS(#INITMOV,0)\n";
  for (int i = 1; i <= 6; ++i)
    src += "$VEL_AXIS[" + std::to_string(i) + "]=" + std::to_string(speed) + "\n";
  for (int i = 1; i <= 6; ++i)
    src += "$ACC_AXIS[" + std::to_string(i) + "]=" + std::to_string(speed) + "\n";
  if (blend) src += "$APO.CPTP=10\n";
  src += output + "=FALSE\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    const Move& move = job.motion.moves[k];
    src += ";move " + std::to_string(k) + ": " + std::string(to_string(move.kind)) + "\n";
    src += "PTP " + point(k) + (blend && move.kind == MoveKind::carry ? " C_PTP" : "") + "\n";
    if (move.gripper_after != GripperAction::none) {
      // WAIT SEC 0 stops the advance run, so the output switches only once the robot stands at
      // the exact-stop point, not while the interpreter runs ahead of the motion.
      src += "WAIT SEC 0\n";
      src += output + (move.gripper_after == GripperAction::close ? "=TRUE\n" : "=FALSE\n");
      src += "WAIT SEC " + fixed(move.hold_s, 3) + "\n";
    }
  }
  src += "END\n";
  return {ExportedFile{job.name + ".src", std::move(src)},
          ExportedFile{job.name + ".dat", std::move(dat)}};
}

}  // namespace pipegrasp::exporter::detail

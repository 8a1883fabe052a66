// KUKA KRL for KRC4 (KSS 8): NAME.src with the motion and NAME.dat with the E6AXIS points.

#include <string>

#include "export/detail/writers.hpp"

namespace pipegrasp::exporter::detail {

namespace {

// {X …,Y …,Z …,A …,B …,C …}: mm and KUKA's ZYX Euler angles in degrees.
std::string krl_frame(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation() * 1000.0;
  const Eigen::Vector3d abc = kuka_abc_deg(pose.linear());
  return "{X " + fixed(p.x(), 3) + ",Y " + fixed(p.y(), 3) + ",Z " + fixed(p.z(), 3) + ",A " + fixed(abc[0], 6) +
         ",B " + fixed(abc[1], 6) + ",C " + fixed(abc[2], 6) + "}";
}

// The load on the flange as a point mass: $LOAD's inertia J is 0.
std::string krl_load(const FlangeLoad& load) {
  const Eigen::Vector3d c = load.cog_flange_m * 1000.0;
  return "{M " + fixed(load.mass_kg, 3) + ",CM {X " + fixed(c.x(), 3) + ",Y " + fixed(c.y(), 3) + ",Z " +
         fixed(c.z(), 3) + ",A 0.0,B 0.0,C 0.0},J {X 0.0,Y 0.0,Z 0.0}}";
}

}  // namespace

std::vector<ExportedFile> write_krl(const Job& job) {
  const MotionSettings& s = job.motion.settings;
  const std::string output = "$OUT[" + std::to_string(job.robot.controller().gripper_output) + "]";
  const int speed = percent(s.speed_fraction, 1, 100);
  const bool blend = s.carry_blend_m > 0.0;
  auto point = [](std::size_t k) { return "XP" + std::to_string(k + 1); };
  const std::string load_gripper = krl_load(gripper_load(job));
  const std::string load_held = krl_load(gripper_and_pipe_load(job));

  std::string dat;
  dat += "DEFDAT " + job.name + "\n";
  for (const std::string& line : header_lines(job, "KRL data list of")) dat += ";" + line + "\n";
  dat += ";Axis angles A1..A6 in degrees\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    dat += "DECL E6AXIS " + point(k) + "={";
    for (std::size_t i = 0; i < job.controller[k].size(); ++i)
      dat +=
          (i ? ",A" : "A") + std::to_string(i + 1) + " " + fixed(degrees(job.controller[k][i]), 6);
    // A rail is the first external axis, E1, in mm.
    const std::optional<double> rail = carriage_m(job, k);
    dat += ",E1 " + (rail ? fixed(*rail * 1000.0, 3) : std::string("0.0")) + ",E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0}\n";
  }
  dat += "ENDDAT\n";

  std::string src;
  src += "DEF " + job.name + "( )\n";
  for (const std::string& line : header_lines(job, "KRL program")) src += ";" + line + "\n";
  src += ";Points are declared in " + job.name + ".dat; " + output +
         " drives the gripper: TRUE closes, FALSE opens.\n";
  src += ";$TOOL: the TCP in the flange frame; $BASE: the cell's world frame in the robot's base frame;\n";
  src += ";$LOAD: the gripper, from the grasp to the release the gripper holding the pipe (point masses).\n";
  src += "BAS(#INITMOV,0)\n";
  for (int i = 1; i <= 6; ++i)
    src += "$VEL_AXIS[" + std::to_string(i) + "]=" + std::to_string(speed) + "\n";
  for (int i = 1; i <= 6; ++i)
    src += "$ACC_AXIS[" + std::to_string(i) + "]=" + std::to_string(speed) + "\n";
  if (blend) src += "$APO.CPTP=10\n";
  src += "$TOOL=" + krl_frame(job.robot.flange_T_tcp()) + "\n";
  src += "$BASE=" + krl_frame(base_T_world(job)) + "\n";
  src += "$LOAD=" + load_gripper + "\n";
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
      src += "$LOAD=" + (move.gripper_after == GripperAction::close ? load_held : load_gripper) + "\n";
    }
  }
  src += "END\n";
  return {ExportedFile{job.name + ".src", std::move(src)},
          ExportedFile{job.name + ".dat", std::move(dat)}};
}

}  // namespace pipegrasp::exporter::detail

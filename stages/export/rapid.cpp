// ABB RAPID (RobotWare 6 and 7): one module with its tool, load, work object and joint targets
// (all LOCAL, so that the modules of several orders load side by side) and the order's routine.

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

// [[x,y,z],[q1,q2,q3,q4]] in mm: RAPID's pose.
std::string rapid_pose(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation() * 1000.0;
  const Eigen::Vector4d q = quaternion_wxyz(pose.linear());
  return "[[" + fixed(p.x(), 3) + "," + fixed(p.y(), 3) + "," + fixed(p.z(), 3) + "],[" + fixed(q[0], 9) + "," +
         fixed(q[1], 9) + "," + fixed(q[2], 9) + "," + fixed(q[3], 9) + "]]";
}

// [mass,[cog],[1,0,0,0],0,0,0]: a point mass (the inertia is not modelled), cog in mm.
std::string rapid_load(double mass_kg, const Eigen::Vector3d& cog_m) {
  const Eigen::Vector3d c = cog_m * 1000.0;
  return "[" + fixed(mass_kg, 3) + ",[" + fixed(c.x(), 3) + "," + fixed(c.y(), 3) + "," + fixed(c.z(), 3) +
         "],[1,0,0,0],0,0,0]";
}

}  // namespace

std::vector<ExportedFile> write_rapid(const Job& job) {
  const MotionSettings& s = job.motion.settings;
  const std::string& signal = job.robot.controller().gripper_signal;
  const std::string carry_zone = zone_for(s.carry_blend_m);
  const FlangeLoad gripper = gripper_load(job);
  // A tooldata without mass stops the program at the first move.
  if (!(gripper.mass_kg > 0.0))
    throw ExportError("rapid export: " + job.robot.name() +
                      " gives no gripper.mass_kg; RAPID's tooldata needs the gripper's mass (> 0 kg)");
  auto target = [](std::size_t k) { return "jt" + std::to_string(k + 1); };

  std::string out;
  out += "MODULE " + job.name + "\n";
  for (const std::string& line : header_lines(job, "RAPID program")) out += "  ! " + line + "\n";
  out += "  ! Entry routine " + job.name + "_run. Joint angles in degrees; digital output " + signal +
         " drives the gripper: 1 closes, 0 opens.\n";
  out += "  ! tGripper: the TCP and the gripper's load on the flange; loadPipe: the pipe held from grasp to\n";
  out += "  ! release, centre of gravity in the tool frame (point masses: inertia not modelled); wobjCell:\n";
  out += "  ! the cell's world frame in the robot's base frame.\n";
  out += "  LOCAL PERS tooldata tGripper:=[TRUE," + rapid_pose(job.robot.flange_T_tcp()) + "," +
         rapid_load(gripper.mass_kg, gripper.cog_flange_m) + "];\n";
  out += "  LOCAL PERS loaddata loadPipe:=" + rapid_load(job.info.payload_mass_kg, payload_cog_tcp(job)) + ";\n";
  out += "  LOCAL PERS wobjdata wobjCell:=[FALSE,TRUE,\"\"," + rapid_pose(base_T_world(job)) +
         ",[[0,0,0],[1,0,0,0]]];\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    out += "  LOCAL CONST jointtarget " + target(k) + ":=[[";
    for (std::size_t i = 0; i < job.controller[k].size(); ++i)
      out += (i ? "," : "") + fixed(degrees(job.controller[k][i]), 6);
    // A rail is the first external axis, eax_a, in mm; the others are not connected (9E9).
    const std::optional<double> rail = carriage_m(job, k);
    out += "],[" + (rail ? fixed(*rail * 1000.0, 3) : std::string("9E+09")) + ",9E+09,9E+09,9E+09,9E+09,9E+09]];\n";
  }
  out += "  PROC " + job.name + "_run()\n";
  // VelSet scales the programmed speed vmax to the speed fraction; AccSet takes 20 % at least.
  out += "    VelSet " + std::to_string(percent(s.speed_fraction, 1, 100)) + ",5000;\n";
  out += "    AccSet " + std::to_string(percent(s.speed_fraction, 20, 100)) + ",100;\n";
  out += "    GripLoad load0;\n";
  out += "    SetDO " + signal + ",0;\n";
  for (std::size_t k = 0; k < job.motion.moves.size(); ++k) {
    const Move& move = job.motion.moves[k];
    const std::string zone = move.kind == MoveKind::carry ? carry_zone : "fine";
    out += "    ! move " + std::to_string(k) + ": " + std::string(to_string(move.kind)) + "\n";
    out += "    MoveAbsJ " + target(k) + ",vmax," + zone + ",tGripper\\WObj:=wobjCell;\n";
    if (move.gripper_after != GripperAction::none) {
      // A fine point holds the program until the robot stands there, so SetDO switches then.
      const bool close = move.gripper_after == GripperAction::close;
      out += "    SetDO " + signal + (close ? ",1;\n" : ",0;\n");
      out += "    WaitTime " + fixed(move.hold_s, 3) + ";\n";
      out += std::string("    GripLoad ") + (close ? "loadPipe" : "load0") + ";\n";
    }
  }
  out += "  ENDPROC\n";
  out += "ENDMODULE\n";
  return {ExportedFile{job.name + ".mod", std::move(out)}};
}

}  // namespace pipegrasp::exporter::detail

#pragma once
// Robot programs from a Motion: URScript, KUKA KRL (KRC4), ABB RAPID, a ROS 2 or ROS 1
// trajectory_msgs/JointTrajectory as YAML, and CSV.
//
// Units and conventions. A Motion holds URDF joint values (rad). The three vendor formats write
// controller angles, controller_i = sign_i · q_i + offset_i (robot file's `controller`), in the
// controller's unit: radians for URScript, degrees for KRL and RAPID. ROS and CSV stay in URDF
// joint values, because that is what ROS-side tools expect. Angles in degrees are written with 6
// decimals (≈1e-8 rad, far below the 1e-6 m the TCP must reproduce at ≤ 2 m reach), radians with
// 9 decimals; std::to_chars formats them, so the output does not depend on the locale and the
// same input gives byte-identical files. No date or host name is written. The controller's
// 32-bit REALs (KRL) and nums (RAPID) keep about 7 digits, ≈1e-5° at 180°; the files carry more
// so that rounding happens once, in the controller.
//
// Motion in the vendor programs. Every move is one joint-interpolated motion (movej, PTP,
// MoveAbsJ) to its target. The axis speed is motion.settings.speed_fraction of the controller's
// maximum (the URDF velocity limits model those maxima): KRL $VEL_AXIS[1..6] and RAPID VelSet
// in percent; URScript movej v = speed_fraction · the slowest joint's limit (movej's v applies
// to whichever axis leads), a = v / acceleration_time_s. KRL $ACC_AXIS and RAPID AccSet take
// the same percentage (AccSet at least 20 %, its minimum). The program's timing therefore
// matches the Motion's time stamps only approximately: each controller has its own
// acceleration model.
//
// Stops are exact everywhere, except on carry moves when settings.carry_blend_m > 0 (URScript
// r = blend; RAPID the largest standard zone z0 … z200 not above it; KRL C_PTP with
// $APO.CPTP = 10 %). Grasp and release are always exact stops, and the gripper output switches
// only once the robot stands there; then the program waits settings.gripper_dwell_s.
//
// Gripper. Output `controller.gripper_output` of the robot file; TRUE/1 closes the gripper,
// FALSE/0 opens it. Every program opens the gripper before its first move, so that it starts
// from a known state. URScript uses set_standard_digital_out(n, …) (n in 0 … 7); KRL $OUT[n]
// (n in 1 … 4096); RAPID the digital output signal `controller.gripper_signal` (default
// doGripper<n>), which the cell's I/O configuration must define.
//
// Tool, load and frames. Each vendor program declares its tool (flange_to_tcp) and the load on
// the flange, switching it when the gripper closes and opens: RAPID a tooldata with the
// gripper's mass and centre of gravity (gripper.mass_kg, gripper.cog_mm) and GripLoad of the
// pipe (centre of gravity in the tool frame) from the grasp to the release; KRL $TOOL and
// $LOAD (the gripper, then gripper and pipe together, centre of gravity in the flange frame);
// URScript set_tcp and set_payload the same way, and set_gravity for the mounting. Loads are
// point masses (no inertia). RAPID's work object and KRL's $BASE are the cell's world frame in
// the robot's base frame. Every file starts with a header comment: the format, the program
// name, the robot, pipegrasp's version, the order id and the input hash.
//
// Names. A program is named after its order: program_name_for() makes a readable prefix of the
// id plus a short hash of it, within each controller's name length. The entry routine is the
// program itself (URScript def NAME, KRL DEF NAME), in RAPID PROC NAME_run: a module and a
// routine may not share a name, and no routine is called main, so modules of several orders
// load side by side; their data are LOCAL.
//
// Files, per format (NAME = program_name_for(format, order id)):
//   urscript  NAME.script                  def NAME(): … end
//   krl       NAME.src, NAME.dat           DEF NAME( ) … END, DEFDAT NAME … ENDDAT
//   rapid     NAME.mod                     MODULE NAME … PROC NAME_run() … ENDPROC … ENDMODULE
//   ros       NAME.joint_trajectory.yaml   ROS 2: header {stamp {sec, nanosec}}, joint_names, points
//   ros1      NAME.ros1.joint_trajectory.yaml  ROS 1: header {seq, stamp {secs, nsecs}}, …
//   csv       NAME.csv                     '#' header lines, time_s,q1_rad,…,q6_rad,gripper
// In the ROS trajectories and the CSV the hold at grasp and release appears as a second point
// with the same positions hold_s later (the CSV's gripper column changes on it), so that a
// trajectory follower stands still while the gripper acts.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "export/exported_file.hpp"
#include "export/motion.hpp"
#include "export/program_info.hpp"
#include "kinematics/robot.hpp"

namespace pipegrasp::exporter {

namespace detail {
struct Job;
}

/// One program format: the only list of them. A new format is one row of export_formats()
/// (program.cpp) and its writer; the order schema's `export` enum is these names plus `report`
/// (a test holds the two together).
struct ExportFormat {
  using Vendor = kinematics::ControllerConvention::Vendor;
  enum class AngleUnit { radian, degree };

  std::string_view name;        ///< as orders' `export:` and `pipegrasp export --format` spell it
  std::optional<Vendor> vendor; ///< the controller that runs it; none for the neutral formats
  AngleUnit unit;               ///< how joint angles are written
  /// The controller's digital outputs that may close the gripper (vendor formats), inclusive.
  int first_output = 0, last_output = 0;
  std::string_view outputs;     ///< what those outputs are called, for messages
  /// The longest program name the controller takes (RAPID 32 less the entry routine's "_run",
  /// KRL 24); for the neutral formats, a file name of reasonable length.
  std::size_t max_name_length = 24;
  std::vector<ExportedFile> (*write)(const detail::Job& job);
};

/// Every program format, in the order "urscript", "krl", "rapid", "ros", "ros1", "csv".
std::span<const ExportFormat> export_formats() noexcept;
/// The format named `name`, or null.
const ExportFormat* find_export_format(std::string_view name) noexcept;
bool is_export_format(std::string_view format) noexcept;
/// "ABB", "KUKA", "UR".
std::string_view vendor_label(ExportFormat::Vendor vendor) noexcept;
/// Whether `robot`'s controller can run programs of `format` (neutral formats: any robot).
bool robot_runs(const kinematics::Robot& robot, const ExportFormat& format) noexcept;
/// Throws ExportError unless `robot` can run programs of `format`: its controller is the
/// format's vendor's and its gripper output is one the controller has. What export_program()
/// checks of the robot before it writes anything, for callers that check an order up front.
void check_robot_runs(const kinematics::Robot& robot, const ExportFormat& format);

/// The program for `motion` on `robot` in `format`, named program_name_for(format,
/// info.order_id). Throws ExportError, with a message naming the cause, when: the format is
/// unknown (the message lists the supported ones); a vendor format is asked for a robot of
/// another vendor ("krl export needs a KUKA robot; abb_irb2400_10 is ABB"); check_motion()
/// refuses the motion; a vendor format's controller angle lies outside the controller's limits
/// (the URDF limits mapped through the convention) — the message names the move, the joint and
/// the value; the gripper output number does not exist on the controller; or the payload is not
/// finite and non-negative. The result is a pure function of the arguments.
std::vector<ExportedFile> export_program(const kinematics::Robot& robot, const Motion& motion,
                                         std::string_view format, const ProgramInfo& info);

/// A program name valid in `format`: a letter, then letters, digits or '_', at most
/// format.max_name_length characters, and no keyword of the languages (def, end, main, module,
/// …), compared without regard to case because KRL and RAPID ignore case. Throws ExportError
/// otherwise.
void check_program_name(const ExportFormat& format, std::string_view program_name);

/// The name of the order `order_id`'s program in `format`: a readable prefix made from the id
/// (every character outside [A-Za-z0-9_] becomes '_', "pg_" is put in front when the id does
/// not start with a letter), cut so that '_' and six hexadecimal digits of a hash of the whole
/// id still fit the format's name length: "pipe1_fiab_1a2b3c". Orders whose ids differ only
/// beyond the cut ("…-rev-a", "…-rev-b") get different names, so on a controller one never
/// silently replaces the other.
std::string program_name_for(const ExportFormat& format, std::string_view order_id);

}  // namespace pipegrasp::exporter

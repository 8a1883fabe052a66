#pragma once
// Robot programs from a Motion: URScript, KUKA KRL (KRC4), ABB RAPID, a ROS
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
// (n in 1 … 4096); RAPID the digital output signal named "doGripper<n>" (e.g. doGripper1), which
// the cell's I/O configuration must define.
//
// Files, per format (NAME = program_name):
//   urscript  NAME.script                  def NAME(): … end
//   krl       NAME.src, NAME.dat           DEF NAME( ) … END, DEFDAT NAME … ENDDAT
//   rapid     NAME.mod                     MODULE NAME … PROC main() … ENDPROC … ENDMODULE
//   ros       NAME.joint_trajectory.yaml   header, joint_names (URDF), points
//   csv       NAME.csv                     time_s,q1_rad,…,q6_rad,gripper
// In the ROS trajectory and the CSV the hold at grasp and release appears as a second point
// with the same positions hold_s later (the CSV's gripper column changes on it), so that a
// trajectory follower stands still while the gripper acts.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "export/exported_file.hpp"
#include "export/motion.hpp"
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
  std::vector<ExportedFile> (*write)(const detail::Job& job);
};

/// Every program format, in the order "urscript", "krl", "rapid", "ros", "csv".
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

/// The program for `motion` on `robot` in `format`. Throws ExportError, with a message naming
/// the cause, when: the format is unknown (the message lists the supported ones); a vendor
/// format is asked for a robot of another vendor ("krl export needs a KUKA robot;
/// abb_irb2400_10 is ABB"); check_motion() refuses the motion; a vendor format's controller
/// angle lies outside the controller's limits (the URDF limits mapped through the convention)
/// — the message names the move, the joint and the value; the gripper output number does not
/// exist on the controller; or program_name is not valid (see check_program_name).
/// The result is a pure function of the arguments.
std::vector<ExportedFile> export_program(const kinematics::Robot& robot, const Motion& motion,
                                         std::string_view format, const std::string& program_name);

/// A program name valid in every format: a letter, then letters, digits or '_', at most 24
/// characters in all (KRL's limit), and no keyword of the languages (def, end, main, module, …),
/// compared without regard to case because KRL and RAPID ignore case. Throws ExportError
/// otherwise.
void check_program_name(std::string_view program_name);

/// A valid program name made from arbitrary text (e.g. an order id "fiab-2024/0117"): every
/// character outside [A-Za-z0-9_] becomes '_', "pg_" is put in front when the text does not
/// start with a letter or is a keyword, and the result is cut to 24 characters.
std::string program_name_from(std::string_view text);

}  // namespace pipegrasp::exporter

#pragma once
// What `run` (and `batch`) write next to an order's result.json: the robot programs in the
// order's `export:` formats and, when `report` is listed, report.html. Also the pieces the
// `export` command shares with them: the whole job's Motion and the report's data.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluate/evaluator.hpp"
#include "export/motion.hpp"
#include "export/program.hpp"
#include "export/report.hpp"
#include "order_context.hpp"

namespace pipegrasp::cli {

/// The one `export:` entry that is not a program format (exporter::export_formats()): the
/// order's report.html.
inline constexpr std::string_view kReportFormat = "report";

/// The whole job of the optimised joint path `path` (one configuration per waypoint) with
/// `planned`, its approach and retreat (evaluate/approach.hpp), stamped with default
/// MotionSettings. Throws InputError (the order file's field `field`) when the approach or
/// retreat has no continuous IK solution or collides, whether or not the order asks for checked
/// approaches: nothing known to collide is exported.
exporter::Motion job_motion(const OrderContext& context, const std::vector<kinematics::Joints>& path,
                            const evaluate::ApproachRetreat& planned, const std::string& field);

/// What the order's programs carry besides the motion: its id, pipegrasp's version, the input
/// hash (result.json's), and the pipe as payload: its mass and centre of gravity in the TCP
/// frame of grasp `g`.
exporter::ProgramInfo program_info(const OrderContext& context, const frame::GridGrasp& g,
                                   const std::string& input_hash);

/// The report's data from an evaluation of grasp `g` and its result document (the convergence
/// trace is read from `result["trace"]` when present). `program_files` lists the programs
/// written next to the report.
exporter::ReportData report_data(const OrderContext& context, const frame::GridGrasp& g,
                                 const evaluate::GraspReport& report, const nlohmann::ordered_json& result,
                                 const std::vector<std::string>& program_files);

/// Writes the order's `export:` formats into `order_dir` (OUT/<order id>/): every program format
/// via exporter::export_program, named after the order (exporter::program_name_for), built from
/// the report's path and its approach and retreat, then report.html for `report`. All files are generated before any is written, so an exporter's
/// refusal (e.g. `krl` for an ABB robot) writes none of them: it is thrown as InputError naming
/// the order file's `export` field (exit status 2). A result whose job may not be exported
/// (job_refusal: infeasible, or an approach or retreat that collides) gets no programs, with a
/// note on stderr and result.json's `programs` saying why; its report is still written. Returns the
/// paths written, in the order of the `export:` list.
std::vector<std::filesystem::path> write_order_outputs(const OrderContext& context, const frame::GridGrasp& g,
                                                       const evaluate::GraspReport& report,
                                                       const nlohmann::ordered_json& result,
                                                       const std::filesystem::path& order_dir);

}  // namespace pipegrasp::cli

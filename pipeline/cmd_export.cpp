// `pipegrasp export RESULT --format F [--order ORDER] [--out DIR]`: the robot program (or the
// report) of an existing result. The joint path is taken from result.json as it is, so the
// program reaches exactly the configurations the run chose; the approach and retreat are planned
// again from the order (they are not stored in result.json). The order is the one result.json
// names in `order_file` (relative to the working directory of the run) unless --order is given;
// its id must match the result's `order`.
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "core/input_error.hpp"
#include "export/program.hpp"
#include "order_context.hpp"
#include "order_outputs.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json read_result(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file}, "RESULT", "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::ordered_json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw InputError({file}, "RESULT", std::string("is not JSON: ") + e.what());
  }
}

}  // namespace

void add_export_command(CLI::App& app) {
  struct Options {
    std::string result, format, order, out, root;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Write the robot program (or report.html) of a result.json");
  cmd->add_option("RESULT", options->result, "result.json of a run")->required();
  std::string formats;
  for (const exporter::ExportFormat& f : exporter::export_formats()) formats += std::string(f.name) + " | ";
  cmd->add_option("--format", options->format, formats + std::string(kReportFormat))->required();
  cmd->add_option("--order", options->order, "the order file (default: the result's order_file)");
  cmd->add_option("--out", options->out, "output directory (default: the result's directory)");
  cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  cmd->callback([options] {
    const std::string& format = options->format;
    if (format != kReportFormat && !exporter::is_export_format(format)) {
      std::string names;
      for (const exporter::ExportFormat& f : exporter::export_formats()) names += std::string(f.name) + ", ";
      throw InputError({"<command line>"}, "--format",
                       "expected one of " + names + std::string(kReportFormat) + ", got '" + format + "'");
    }
    const nlohmann::ordered_json result = read_result(options->result);
    if (!result.is_object() || !result.contains("order") || !result.contains("grasp") || !result.contains("waypoints")) {
      throw InputError({options->result}, "RESULT", "is not a pipegrasp result.json");
    }
    std::string order_file = options->order;
    if (order_file.empty()) {
      if (!result.contains("order_file")) {
        throw InputError({options->result}, "order_file", "missing: name the order with --order");
      }
      order_file = result["order_file"].get<std::string>();
    }
    const OrderContext context = load_order_context(order_file, options->root);
    const evaluate::Problem& problem = *context.problem;
    if (result["order"].get<std::string>() != context.order.id) {
      throw InputError({options->result}, "order",
                       "is '" + result["order"].get<std::string>() + "' but " + order_file + " is order '" +
                           context.order.id + "'");
    }
    const frame::GridGrasp g =
        parse_grasp_label(result["grasp"]["label"].get<std::string>(), problem.pipe(), problem.grid(), "grasp.label");
    const fs::path out = options->out.empty() ? fs::path(options->result).parent_path() : fs::path(options->out);

    std::vector<exporter::ExportedFile> files;
    if (format == kReportFormat) {
      // The report needs every diagnostic, so the grasp is evaluated again (deterministic).
      evaluate::EvaluationWorkspace workspace(problem);
      evaluate::GraspReport report;
      evaluate::EvaluationOptions evaluation;
      evaluation.single_ik = result.value("single_ik", false);
      evaluate::evaluate(problem, workspace, g, evaluation, &report);
      files.push_back({"report.html", exporter::render_report_html(report_data(context, g, report, result, {}))});
    } else {
      if (!is_feasible_status(result.value("status", std::string()))) {
        throw InputError({options->result}, "status", "the result is infeasible: there is no job to export");
      }
      const auto& waypoints = result["waypoints"];
      if (waypoints.size() != problem.waypoint_count()) {
        throw InputError({options->result}, "waypoints",
                         "has " + std::to_string(waypoints.size()) + " entries, the order " +
                             std::to_string(problem.waypoint_count()));
      }
      std::vector<kinematics::Joints> path;
      const std::size_t joint_count = problem.robot().joint_count();
      for (std::size_t i = 0; i < waypoints.size(); ++i) {
        if (!waypoints[i].contains("joints_rad") || waypoints[i]["joints_rad"].size() != joint_count) {
          throw InputError({options->result}, "waypoints[" + std::to_string(i) + "].joints_rad",
                           std::to_string(joint_count) + " joint values expected");
        }
        kinematics::Joints q(joint_count);
        for (std::size_t j = 0; j < joint_count; ++j) q[j] = waypoints[i]["joints_rad"][j].get<double>();
        path.push_back(q);
      }
      const exporter::Motion motion = job_motion(
          context, path, evaluate::plan_approach_retreat(problem, g, path.front(), path.back()), "approach");
      try {
        files = exporter::export_program(problem.robot(), motion, format,
                                         program_info(context, g, result.value("input_hash", std::string())));
      } catch (const exporter::ExportError& e) {
        throw InputError({"<command line>"}, "--format", e.what());
      }
    }
    for (const auto& file : files) {
      write_file_atomically(out / file.name, file.contents);
      std::cout << (out / file.name).string() << '\n';
    }
  });
}

}  // namespace pipegrasp::cli

#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {

void add_evaluate_command(CLI::App& app) {
  struct Options {
    std::string order, grasp, root;
    bool single_ik = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Evaluate one grasp of an order and print it as result JSON");
  cmd->add_option("ORDER", options->order, "order file (YAML)")->required();
  cmd->add_option("--grasp", options->grasp, "SECTION:LEN_MM:PHI_DEG:THETA_DEG, e.g. S4:79:-155:180")->required();
  cmd->add_flag("--single-ik", options->single_ik, "one numeric IK solution per waypoint (paper §6.2.4)");
  cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  cmd->callback([options] {
    const auto started = std::chrono::steady_clock::now();
    const OrderContext context = load_order_context(options->order, options->root);
    const evaluate::Problem& problem = *context.problem;
    const frame::GridGrasp g = parse_grasp_label(options->grasp, problem.pipe(), problem.grid(), "--grasp");
    evaluate::EvaluationWorkspace workspace(problem);
    evaluate::EvaluationOptions evaluation;
    evaluation.single_ik = options->single_ik;
    evaluate::GraspReport report;
    evaluate::evaluate(problem, workspace, g, evaluation, &report);
    RunInfo run;
    run.algorithm = "evaluate";
    run.single_ik = options->single_ik;
    run.evaluations = 1;
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::cout << result_json(context, g, report, run).dump(2) << '\n';
  });
}

}  // namespace pipegrasp::cli

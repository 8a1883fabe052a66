#include <chrono>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "evaluate/parallel.hpp"
#include "optimise/exhaustive.hpp"
#include "optimise/optimiser.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

// The best grasp by Deb's rules (then grid index) over the whole grid: the answer for an
// order without a feasible grasp, where no bound can prune.
frame::GridGrasp best_infeasible(const evaluate::Problem& problem, int threads, std::uint64_t& evaluations) {
  const frame::GraspGrid& grid = problem.grid();
  evaluate::ParallelEvaluator evaluator(problem, threads);
  constexpr std::uint64_t kBatch = 4096;
  std::vector<frame::GridGrasp> grasps;
  std::vector<evaluate::GraspScore> scores;
  frame::GridGrasp best = grid.at(0);
  evaluate::GraspScore best_score;
  best_score.constraint_cost = std::numeric_limits<int>::max();
  for (std::uint64_t start = 0; start < grid.size(); start += kBatch) {
    const std::uint64_t count = std::min(kBatch, grid.size() - start);
    grasps.resize(count);
    scores.resize(count);
    for (std::uint64_t i = 0; i < count; ++i) grasps[i] = grid.at(start + i);
    evaluator.evaluate(grasps, scores);
    for (std::uint64_t i = 0; i < count; ++i) {
      if (evaluate::better(scores[i], best_score)) {
        best_score = scores[i];
        best = grasps[i];
      }
    }
  }
  evaluations = grid.size();
  return best;
}

nlohmann::ordered_json exhaustive_json(const evaluate::Problem& problem, const optimise::ExhaustiveResult& r) {
  nlohmann::ordered_json doc{{"grid_size", r.grid_size},
                             {"reachable", r.reachable},
                             {"full_evaluations", r.full_evaluations},
                             {"bounded", r.bounded}};
  nlohmann::ordered_json near = nlohmann::ordered_json::array();
  for (const auto& n : r.near_optimal) {
    near.push_back({{"grasp", problem.grid().label(problem.pipe(), n.grasp)}, {"total", n.score.total}});
  }
  doc["near_optimal"] = std::move(near);
  if (r.surveyed) {
    doc["feasible"] = r.feasible;
    doc["feasible_share"] = static_cast<double>(r.feasible) / static_cast<double>(r.grid_size);
    doc["regions"] = r.region_sizes;
  }
  return doc;
}

}  // namespace

void add_run_command(CLI::App& app) {
  struct Options {
    std::string order, root, out = "out", algo, strategy;
    std::optional<std::uint32_t> seed;
    bool single_ik = false, survey = false;
    int threads = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Optimise the grasp of an order and write OUT/<order id>/result.json");
  cmd->add_option("ORDER", options->order, "order file (YAML)")->required();
  cmd->add_option("--algo", options->algo, "bees | ga | pso | exhaustive (default: the order's)")
      ->check(CLI::IsMember({"bees", "ga", "pso", "exhaustive"}));
  cmd->add_option("--strategy", options->strategy, "str1 | str2 | str3 (bees; default: the order's)")
      ->check(CLI::IsMember({"str1", "str2", "str3"}));
  cmd->add_option("--seed", options->seed, "random seed (default: the order's)");
  cmd->add_flag("--single-ik", options->single_ik, "one numeric IK solution per waypoint (paper §6.2.4)");
  cmd->add_flag("--survey", options->survey, "exhaustive: also count the feasible grasps and their regions");
  cmd->add_option("--threads", options->threads, "evaluation threads (default: all cores)");
  cmd->add_option("--out", options->out, "output directory (default: out)");
  cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  cmd->callback([options] {
    const auto started = std::chrono::steady_clock::now();
    const OrderContext context = load_order_context(options->order, options->root);
    const evaluate::Problem& problem = *context.problem;
    parse::OptimiserSettings settings = context.order.optimiser;
    if (!options->algo.empty()) settings.algorithm = options->algo;
    if (!options->strategy.empty()) settings.strategy = options->strategy;
    if (options->seed) settings.seed = *options->seed;
    const int threads = options->threads > 0 ? options->threads
                                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    evaluate::EvaluationOptions evaluation;
    evaluation.single_ik = options->single_ik;

    RunInfo run;
    run.algorithm = settings.algorithm;
    run.single_ik = options->single_ik;
    frame::GridGrasp best;
    if (settings.algorithm == "exhaustive") {
      if (options->single_ik) {
        throw InputError({"<command line>"}, "--single-ik", "the exhaustive search certifies the multi-IK optimum only");
      }
      optimise::ExhaustiveSettings exhaustive;
      exhaustive.threads = threads;
      exhaustive.survey = options->survey;
      const optimise::ExhaustiveResult result = optimise::exhaustive(problem, exhaustive);
      run.certified = result.found;
      run.evaluations = result.full_evaluations;
      run.exhaustive = exhaustive_json(problem, result);
      best = result.found ? result.best.grasp : best_infeasible(problem, threads, run.evaluations);
    } else {
      run.strategy = settings.algorithm == "bees" ? std::optional<std::string>(settings.strategy) : std::nullopt;
      run.seed = settings.seed;
      evaluate::ParallelEvaluator evaluator(problem, threads, evaluation);
      const optimise::OptimiserResult result = optimise::optimise(
          problem.pipe(), problem.grid(), settings,
          [&](std::span<const frame::GridGrasp> grasps, std::span<evaluate::GraspScore> scores) {
            evaluator.evaluate(grasps, scores);
          });
      best = result.best;
      run.evaluations = result.evaluations;
      run.iterations = result.iterations;
      for (const auto& entry : result.trace) {
        evaluate::GraspScore score;
        score.constraint_cost = entry.best_constraint_cost;
        score.total = entry.best_total;
        run.trace.push_back({entry.iteration, entry.evaluations, score});
      }
    }
    evaluate::EvaluationWorkspace workspace(problem);
    evaluate::GraspReport report;
    evaluate::evaluate(problem, workspace, best, evaluation, &report);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto doc = result_json(problem, best, report, run);
    const std::filesystem::path file = std::filesystem::path(options->out) / context.order.id / "result.json";
    write_file_atomically(file, doc.dump(2) + "\n");
    std::cout << file.string() << ": " << doc["status"].get<std::string>() << " "
              << doc["grasp"]["label"].get<std::string>() << " cost "
              << (report.score.feasible() ? std::to_string(report.score.total) : "-") << " constraint "
              << report.score.constraint_cost << ", " << run.evaluations << " evaluations, "
              << run.seconds << " s\n";
  });
}

}  // namespace pipegrasp::cli

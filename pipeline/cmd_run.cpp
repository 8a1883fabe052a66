#include <chrono>
#include <iostream>
#include <thread>

#include "cache_keys.hpp"
#include "commands.hpp"
#include "order_context.hpp"
#include "order_outputs.hpp"
#include "order_run.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {

void add_run_command(CLI::App& app) {
  struct Options {
    std::string order, root, out = "out", algo, strategy, cache{cache::kDefaultCachePath};
    std::optional<std::uint32_t> seed;
    bool single_ik = false, survey = false, pareto = false;
    int threads = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Optimise the grasp of an order and write OUT/<order id>/result.json");
  cmd->add_option("ORDER", options->order, "order file (YAML)")->required();
  cmd->add_option("--algo", options->algo, "bees | ga | pso | exhaustive (default: the order's)")
      ->check(CLI::IsMember({"bees", "ga", "pso", "exhaustive"}));
  cmd->add_option("--strategy", options->strategy, "str1 | str2 | str3 | str4 (bees; default: the order's)")
      ->check(CLI::IsMember({"str1", "str2", "str3", "str4"}));
  cmd->add_option("--seed", options->seed, "random seed (default: the order's)");
  cmd->add_flag("--single-ik", options->single_ik, "one numeric IK solution per waypoint (paper §6.2.4)");
  cmd->add_flag("--survey", options->survey, "exhaustive: also count the feasible grasps and their regions; the others: evaluate every grasp in full and say what blocks the order also when it is feasible");
  cmd->add_flag("--pareto", options->pareto,
                "exhaustive: also find the Pareto front of the grid over the objectives (result.json's pareto)");
  cmd->add_option("--threads", options->threads, "evaluation threads (default: all cores)");
  cmd->add_option("--out", options->out, "output directory (default: out)");
  cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  cmd->add_option("--cache", options->cache,
                  "evaluation cache file, or off (default: " + std::string(cache::kDefaultCachePath) + ")");
  cmd->callback([options] {
    const auto started = std::chrono::steady_clock::now();
    const OrderContext context = load_order_context(options->order, options->root);
    const std::filesystem::path file = std::filesystem::path(options->out) / context.order.id / "result.json";
    // Before the optimisation: a bad --out is bad input, found at once.
    check_output_directory(options->out, "--out");
    remove_stale_temporaries(file.parent_path());
    parse::OptimiserSettings settings = context.order.optimiser;
    if (!options->algo.empty()) settings.algorithm = options->algo;
    if (!options->strategy.empty()) settings.strategy = options->strategy;
    if (options->seed) settings.seed = *options->seed;
    const int threads = options->threads > 0 ? options->threads
                                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    OrderRunSettings run_settings;
    run_settings.optimiser = settings;
    run_settings.threads = threads;
    run_settings.single_ik = options->single_ik;
    run_settings.survey = options->survey;
    run_settings.pareto = options->pareto;
    cache::MemoStore store = open_cache(options->cache);
    run_settings.store = &store;
    OrderRunOutcome outcome = run_order(context, run_settings);
    try {
      store.flush();
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache write failed, records not stored: " << e.what() << '\n';
    }
    RunInfo& run = outcome.run;
    const frame::GridGrasp& best = outcome.best;
    const evaluate::GraspReport& report = outcome.report;
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    auto doc = result_json(context, best, report, run);
    doc["input_hash"] = input_hash(context.order.file, context_key(*context.problem, options->single_ik), settings,
                                   options->pareto);
    publish_order_outputs(file, doc.dump(2) + "\n",
                          [&] { write_order_outputs(context, best, report, doc, file.parent_path()); });
    std::cout << file.string() << ": " << doc["status"].get<std::string>() << " "
              << doc["grasp"]["label"].get<std::string>() << " cost "
              << (report.score.feasible() ? std::to_string(report.score.total) : "-") << " constraint "
              << report.score.constraint_cost << ", " << run.evaluations << " evaluations, "
              << run.seconds << " s" << (outcome.certified_from_cache ? " (certified result from the cache)" : "")
              << '\n';
  });
}

}  // namespace pipegrasp::cli

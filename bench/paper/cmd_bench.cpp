// `pipegrasp bench paper`: the paper's benchmark protocol (protocol.hpp).

#include "paper_bench.hpp"
#include "commands.hpp"

namespace pipegrasp::cli {

void add_bench_command(CLI::App& app, const std::string& command_line) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of the whole pipeline");
  bench->require_subcommand(1);
  auto options = std::make_shared<bench::PaperBenchOptions>();
  options->command_line = command_line;
  CLI::App* paper = bench->add_subcommand(
      "paper",
      "Run the paper's experiments (Zhang & Saadat 2022, section 6) on its three pipes with BA, GA, PSO and four "
      "pagmo2 peers, and write OUT/tables.md (Tables 7-11 beside the paper's numbers), runs.csv, single_ik.csv, "
      "machine.md and SVG figures");
  paper->add_option("--runs", options->runs, "seeded runs per configuration and pipe, seeds 1..N (default 50)");
  paper
      ->add_option("--pipes", options->pipes,
                   "pipes, each ORDERS/NAME.yaml with a known optimum (default pipe1,pipe2,pipe3)")
      ->delimiter(',');
  paper->add_option("--first-seed", options->first_seed, "the first run's seed: seeds FIRST..FIRST+N-1 (default 1)");
  paper->add_option("--out", options->out, "output directory (default out/bench-paper)");
  paper->add_option("--jobs", options->jobs, "runs at once, each single-threaded (default 2)");
  paper->add_option("--orders", options->orders, "directory of the pipes' orders (default jobs)");
  paper->add_option("--optima", options->optima, "known optima (default ORDERS/benchmark/known_optima.yaml)");
  paper->add_option("--root", options->root, "directory tree that referenced files must lie in");
  const std::string subsets = "Subsets (for quick trials; default all)";
  paper
      ->add_option("--algorithms", options->algorithms,
                   "bees, ga, pso, pagmo-pso, pagmo-sga, pagmo-abc, pagmo-de (comma-separated)")
      ->delimiter(',')
      ->group(subsets);
  paper->add_option("--strategies", options->strategies, "BA strategies str1, str2, str3, str4 (comma-separated)")
      ->delimiter(',')
      ->group(subsets);
  paper->add_option("--sets", options->sets, "hyperparameter sets 1-9 (peers: 1-3 = population 34, 51, 102)")
      ->delimiter(',')
      ->group(subsets);
  auto skip_single_ik = std::make_shared<bool>(false);
  paper
      ->add_flag("--no-single-ik", *skip_single_ik,
                 "skip the multi-IK vs single-IK experiment (it runs when bees, str3 and set 7 are selected)")
      ->group(subsets);
  paper->callback([options, skip_single_ik] {
    options->single_ik = !*skip_single_ik;
    bench::run_paper_bench(*options);
  });
}

}  // namespace pipegrasp::cli

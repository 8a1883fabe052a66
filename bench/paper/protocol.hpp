#pragma once
// `pipegrasp bench paper`: the paper's experiments (§6.1–§6.2) on its three pipes, and the
// same protocol for four pagmo2 peer algorithms — what is measured, and the records. Running
// it is paper_bench.hpp, writing its tables and figures report.hpp.
//
// Protocol (§6.1). Every configuration runs `runs` times on every pipe, with seeds 1 … runs
// (--first-seed moves them, to check a configuration on seeds it was not tuned on):
//  - BA with each of the nine hyperparameter sets of Table 5 and each local search strategy
//    Str1, Str2, Str3;
//  - GA with population 34, 51, 102 × mutation rate 0.2, 0.3, 0.4 (sets 1–9, population-major);
//  - PSO with population 34, 51, 102 × connectivity 10%, 50%, 100% (sets 1–9, likewise);
//  - the peers pagmo-pso, pagmo-sga, pagmo-abc and pagmo-de with population 34, 51, 102
//    (sets 1–3) and pagmo's own hyperparameters (optimise/peers.hpp).
// Every configuration may generate 1530 grasps (population × iterations, Table 5), and a run
// stops as soon as its best grasp reaches the certified optimum of the pipe within ±0.1%
// (optimise::reaches_target against jobs/benchmark/known_optima.yaml) — that is a success.
// The paper does not give BA's stagnation limit, initial neighbourhood or shrink factor; the
// order schema's defaults are used (parse::BeesSettings says how they were chosen).
//
// Multi-IK against single-IK (§6.2.4): BA set No. 7 with Str3 for 30 iterations without the
// target stop, per pipe, evaluating every grasp with all IK solutions (Function 1) and with one
// numeric solution per waypoint (EvaluationOptions::single_ik).
//
// Measurement. A run evaluates every grasp itself, without the memo cache, single-threaded,
// with its own EvaluationWorkspace and its own evaluate::Problem — so that no run profits from
// the deformation memo another run filled; building the Problem is not part of the run's time.
// Runs are spread over `jobs` worker threads. Records do not depend on `jobs` or on timing,
// except for their time fields.

#include <array>
#include <cstdint>
#include <string_view>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "optimise/peers.hpp"
#include "order_context.hpp"
#include "parse/order.hpp"

namespace pipegrasp::cli::bench {

struct PaperBenchOptions {
  int runs = 50;
  std::uint32_t first_seed = 1;  ///< the runs' seeds are first_seed … first_seed + runs − 1
  std::vector<std::string> pipes{"pipe1", "pipe2", "pipe3"};
  std::filesystem::path out = "out/bench-paper";
  int jobs = 2;
  std::filesystem::path orders = "jobs";  ///< holds NAME.yaml for every pipe NAME
  std::filesystem::path optima;           ///< default: ORDERS/benchmark/known_optima.yaml
  std::string root;                       ///< --root for the orders, as `run` has it
  // Subsets, for quick trials; empty means all.
  std::vector<std::string> algorithms;  ///< bees ga pso pagmo-pso pagmo-sga pagmo-abc pagmo-de
  std::vector<std::string> strategies;  ///< str1 str2 str3 str4 (bees)
  std::vector<int> sets;                ///< set numbers (1–9; peers 1–3)
  bool single_ik = true;                ///< run the §6.2.4 experiment
  std::string command_line;             ///< as typed, for machine.md
};

/// The algorithms of the protocol, as --algorithms names them.
inline constexpr std::array<std::string_view, 7> kPaperAlgorithms = {"bees",      "ga",        "pso",     "pagmo-pso",
                                                                     "pagmo-sga", "pagmo-abc", "pagmo-de"};

/// One optimiser configuration of the protocol.
struct Configuration {
  std::string algorithm;                       ///< bees | ga | pso | pagmo-pso | pagmo-sga | pagmo-abc | pagmo-de
  std::string strategy;                        ///< str1 | str2 | str3 for bees, else empty
  int set = 0;                                 ///< Table 5's number (bees); 1–9 (ga, pso); 1–3 (peers)
  std::string params;                          ///< the hyperparameters as text, without commas
  int population = 0;                          ///< ns, or the population size
  int global_search_percent = 0;               ///< bees: Table 5's "Random Scout" share, 10, 30 or 45
  parse::OptimiserSettings settings;           ///< the paper's algorithms
  std::optional<optimise::PeerSettings> peer;  ///< the peers
  /// The column of the paper's tables: "Str1(BA)" … "Str3(BA)", "GA", "PSO", "pagmo-pso", …
  std::string column() const;
};

/// Every configuration of the protocol, in the order of the paper's tables.
std::vector<Configuration> paper_configurations();

/// BA set No. 7 with Str3 for 30 iterations, no target (§6.2.4).
parse::OptimiserSettings single_ik_settings();

/// `value` as an ostream writes it by default (6 significant digits), for parameter texts.
std::string format_number(double value);

/// The generated-grasp budget of every configuration (Table 5: ns × iteration).
inline constexpr int kGraspBudget = 1530;

struct PipeCase {
  std::string name;  ///< "pipe1"
  OrderContext context;
  double optimum_total = 0;  ///< certified optimum (known_optima.yaml)
  std::string optimum_grasp;
};

struct RunRecord {
  std::size_t configuration = 0;  ///< index into BenchResults::configurations
  std::size_t pipe = 0;           ///< index into BenchResults::pipes
  std::uint32_t seed = 0;
  std::uint64_t evaluations = 0;  ///< distinct grasps evaluated
  std::uint64_t generated = 0;    ///< grasps generated (fitness calls), repeats included
  std::uint64_t bounds = 0;       ///< lower bounds computed (BA Str4; not evaluations)
  int iterations = 0;
  double seconds = 0;  ///< wall time of the search
  bool success = false;
  bool feasible = false;
  double best_total = 0;  ///< meaningful when feasible
  int best_constraint_cost = 0;
  std::string best_grasp;
};

/// One run of the §6.2.4 experiment: the best so far and the time of every iteration.
struct SingleIkRun {
  std::size_t pipe = 0;
  bool single_ik = false;
  std::uint32_t seed = 0;
  std::vector<int> best_constraint_cost;   ///< per iteration
  std::vector<double> best_total;          ///< per iteration (meaningful when feasible)
  std::vector<std::uint64_t> evaluations;  ///< distinct grasps so far, per iteration
  std::vector<double> seconds;             ///< wall time of each iteration
};

struct PhaseTime {
  std::string name;
  double seconds = 0;
  std::size_t runs = 0;
};

struct BenchResults {
  PaperBenchOptions options;
  std::vector<Configuration> configurations;  ///< those selected
  std::vector<PipeCase> pipes;
  std::vector<RunRecord> runs;         ///< configuration-major, then pipe, then seed
  std::vector<SingleIkRun> single_ik;  ///< pipe-major, then multi/single, then seed
  std::vector<PhaseTime> phases;
  double problem_build_seconds = 0;  ///< mean time to build one run's evaluate::Problem
  double total_seconds = 0;
  std::string started_utc;  ///< ISO 8601
};

}  // namespace pipegrasp::cli::bench

// `pipegrasp bench paper`: loading the pipes and running the experiments. What is measured and
// how is documented in protocol.hpp; the outputs are report.cpp's.

#include "paper_bench.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/input_error.hpp"
#include "evaluate/evaluator.hpp"
#include "optimise/optimiser.hpp"
#include "report.hpp"

namespace pipegrasp::cli::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

InputError option_error(const std::string& option, const std::string& message) {
  return InputError({"<command line>"}, option, message);
}

// ---- known optima --------------------------------------------------------------------------

struct KnownOptimum {
  std::string id, grasp;
  double total = 0;
  SourceLocation where;
};

std::map<std::string, KnownOptimum> read_known_optima(const fs::path& file) {
  const std::string name = file.string();
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(name);
  } catch (const YAML::BadFile&) {
    throw InputError({name}, "", "cannot read the file of known optima");
  } catch (const YAML::Exception& e) {
    throw InputError({name, e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
  auto where = [&](const YAML::Node& node) {
    return SourceLocation{name, node.Mark().line + 1, node.Mark().column + 1};
  };
  const YAML::Node list = doc["optima"];
  if (!list || !list.IsSequence()) throw InputError({name}, "optima", "expected a list of known optima");
  std::map<std::string, KnownOptimum> optima;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry = list[i];
    const std::string path = "optima[" + std::to_string(i) + "]";
    try {
      const std::string order = entry["order"].as<std::string>();
      const fs::path order_path(order);
      if (order_path.extension() != ".yaml" || order_path.has_parent_path()) {
        throw InputError(where(entry["order"]), path + ".order", "expected a file name NAME.yaml, got '" + order + "'");
      }
      optima[order_path.stem().string()] = KnownOptimum{entry["id"].as<std::string>(), entry["grasp"].as<std::string>(),
                                                        entry["total"].as<double>(), where(entry)};
    } catch (const YAML::Exception& e) {
      throw InputError(where(entry), path, "expected order, id, grasp and total: " + e.msg);
    }
  }
  return optima;
}

// Loads a pipe's order and checks that its certified optimum still evaluates to the recorded
// total: a stale optimum would make every success test of the benchmark meaningless.
PipeCase load_pipe(const std::string& name, const KnownOptimum& optimum, const PaperBenchOptions& options) {
  PipeCase pipe{name, load_order_context(options.orders / (name + ".yaml"), options.root), optimum.total,
                optimum.grasp};
  const evaluate::Problem& problem = *pipe.context.problem;
  if (pipe.context.order.id != optimum.id) {
    throw InputError(optimum.where, "id",
                     "is '" + optimum.id + "' but " + name + ".yaml has id '" + pipe.context.order.id + "'");
  }
  frame::GridGrasp grasp;
  try {
    grasp = parse_grasp_label(optimum.grasp, problem.pipe(), problem.grid(), "grasp");
  } catch (const InputError& e) {
    throw InputError(optimum.where, "grasp", e.message());
  }
  evaluate::EvaluationWorkspace workspace(problem);
  const evaluate::GraspScore score = evaluate::evaluate(problem, workspace, grasp).score;
  if (!score.feasible() || std::abs(score.total - optimum.total) > 1e-9 * std::abs(optimum.total)) {
    std::ostringstream message;
    message.precision(17);
    message << "the certified optimum of " << name << " (" << optimum.grasp << ", total " << optimum.total
            << ") now evaluates to "
            << (score.feasible() ? "total " + format_number(score.total)
                                 : "constraint cost " + std::to_string(score.constraint_cost))
            << "; certify it again with `pipegrasp run " << name << ".yaml --algo exhaustive --cache off`";
    throw InputError(optimum.where, "total", message.str());
  }
  return pipe;
}

// ---- output directory ----------------------------------------------------------------------

void check_writable(const fs::path& out) {
  try {
    fs::create_directories(out);
    const fs::path probe = out / (".pipegrasp-write-test-" + std::to_string(::getpid()));
    write_file_atomically(probe, "");
    fs::remove(probe);
  } catch (const std::exception& e) {
    throw InputError({out.string()}, "--out", std::string("cannot write the output directory: ") + e.what());
  }
}

// ---- running -------------------------------------------------------------------------------

// Runs task(i) for i in [0, count) on `jobs` threads. The first exception stops the remaining
// tasks and is rethrown once every thread has finished.
template <typename Task>
void run_tasks(std::size_t count, int jobs, const Task& task) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i; !failed && (i = next.fetch_add(1)) < count;) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), count));
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

// One line on stderr per finished group of runs (a configuration on one pipe).
class Progress {
 public:
  Progress(std::size_t groups, std::size_t runs_per_group)
      : remaining_(groups, runs_per_group), total_groups_(groups) {}

  /// Counts one finished run of `group`; when it was the last, prints describe() on stderr.
  template <typename Describe>
  void finished(std::size_t group, const Describe& describe) {
    std::lock_guard lock(mutex_);
    if (--remaining_[group] != 0) return;
    ++done_;
    std::cerr << "bench paper: [" << done_ << '/' << total_groups_ << "] " << describe() << std::endl;
  }

 private:
  std::mutex mutex_;
  std::vector<std::size_t> remaining_;
  std::size_t total_groups_;
  std::size_t done_ = 0;
};

// Evaluates a run's grasps directly, one after another, with the run's own workspace.
struct DirectEvaluator {
  const evaluate::Problem& problem;
  evaluate::EvaluationWorkspace& workspace;
  evaluate::EvaluationOptions options;

  void operator()(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                  std::span<evaluate::GraspScore> scores) const {
    evaluate::EvaluationOptions with_cutoff = options;
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      with_cutoff.cutoff = cutoffs[i];
      scores[i] = evaluate::evaluate(problem, workspace, grasps[i], with_cutoff).score;
    }
  }
};

// Bounds a run's grasps directly, with the run's own workspace (Str4's BatchBounder).
struct DirectBounder {
  const evaluate::Problem& problem;
  evaluate::EvaluationWorkspace& workspace;

  void operator()(std::span<const frame::GridGrasp> grasps, std::span<double> bounds) const {
    for (std::size_t i = 0; i < grasps.size(); ++i) bounds[i] = evaluate::lower_bound(problem, workspace, grasps[i]);
  }
};

// A fresh Problem for one run, so that its deformation memo starts empty (see protocol.hpp).
std::unique_ptr<evaluate::Problem> fresh_problem(const PipeCase& pipe, std::atomic<double>& build_seconds) {
  const auto started = Clock::now();
  auto problem = std::make_unique<evaluate::Problem>(pipe.context.order, *pipe.context.robot, *pipe.context.cell);
  const double seconds = seconds_since(started);
  for (double old = build_seconds.load(); !build_seconds.compare_exchange_weak(old, old + seconds);) {
  }
  return problem;
}

RunRecord run_protocol(const Configuration& c, const PipeCase& pipe, std::uint32_t seed,
                       std::atomic<double>& build_seconds) {
  const auto problem = fresh_problem(pipe, build_seconds);
  evaluate::EvaluationWorkspace workspace(*problem);
  const optimise::BatchEvaluator evaluator = DirectEvaluator{*problem, workspace, {}};
  const auto started = Clock::now();
  optimise::OptimiserResult result;
  if (c.peer) {
    optimise::PeerSettings settings = *c.peer;
    settings.seed = seed;
    settings.target_cost = pipe.optimum_total;
    result = optimise::run_peer(problem->pipe(), problem->grid(), settings, evaluator);
  } else {
    parse::OptimiserSettings settings = c.settings;
    settings.seed = seed;
    settings.target_cost = pipe.optimum_total;
    result = optimise::optimise(problem->pipe(), problem->grid(), settings, evaluator, {},
                                DirectBounder{*problem, workspace});
  }
  RunRecord r;
  r.seconds = seconds_since(started);
  r.seed = seed;
  r.evaluations = result.evaluations;
  r.generated = result.generated;
  r.bounds = result.bounds;
  r.iterations = result.iterations;
  r.success = optimise::reaches_target(result.score, pipe.optimum_total);
  r.feasible = result.score.feasible();
  r.best_total = result.score.total;
  r.best_constraint_cost = result.score.constraint_cost;
  r.best_grasp = problem->grid().label(problem->pipe(), result.best);
  return r;
}

SingleIkRun run_single_ik(const PipeCase& pipe, bool single_ik, std::uint32_t seed,
                          std::atomic<double>& build_seconds) {
  const auto problem = fresh_problem(pipe, build_seconds);
  evaluate::EvaluationWorkspace workspace(*problem);
  evaluate::EvaluationOptions options;
  options.single_ik = single_ik;
  const optimise::BatchEvaluator evaluator = DirectEvaluator{*problem, workspace, options};
  parse::OptimiserSettings settings = single_ik_settings();
  settings.seed = seed;
  // The observer sees each iteration's grasps before they are evaluated: the time between two
  // such calls is one iteration (generating, evaluating and updating the sites).
  std::vector<Clock::time_point> iteration_start;
  const optimise::GenerationObserver stamp = [&](int, std::span<const optimise::Candidate>) {
    iteration_start.push_back(Clock::now());
  };
  const auto started = Clock::now();
  const optimise::OptimiserResult result =
      optimise::optimise(problem->pipe(), problem->grid(), settings, evaluator, stamp);
  const auto ended = Clock::now();
  SingleIkRun run;
  run.single_ik = single_ik;
  run.seed = seed;
  for (std::size_t i = 0; i < result.trace.size(); ++i) {
    const auto& entry = result.trace[i];
    run.best_constraint_cost.push_back(entry.best_constraint_cost);
    run.best_total.push_back(entry.best_total);
    run.evaluations.push_back(entry.evaluations);
    const auto from = i == 0 ? started : iteration_start.at(i);
    const auto to = i + 1 < iteration_start.size() ? iteration_start[i + 1] : ended;
    run.seconds.push_back(std::chrono::duration<double>(to - from).count());
  }
  return run;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string describe(const Configuration& c) {
  std::string text = c.algorithm;
  if (!c.strategy.empty()) text += " " + c.strategy;
  return text + " set " + std::to_string(c.set) + " (" + c.params + ")";
}

template <typename T>
bool selected(const std::vector<T>& subset, const T& value) {
  return subset.empty() || std::find(subset.begin(), subset.end(), value) != subset.end();
}

}  // namespace

void run_paper_bench(const PaperBenchOptions& options) {
  const auto started = Clock::now();
  BenchResults results;
  results.options = options;
  results.started_utc = utc_now();

  // Everything is checked before anything is run or written.
  if (options.runs < 1) throw option_error("--runs", "must be at least 1, got " + std::to_string(options.runs));
  if (options.first_seed < 1 || options.first_seed > std::numeric_limits<std::uint32_t>::max() - static_cast<std::uint32_t>(options.runs)) {
    throw option_error("--first-seed", "must be at least 1 and leave room for --runs seeds, got " +
                                           std::to_string(options.first_seed));
  }
  if (options.jobs < 1) throw option_error("--jobs", "must be at least 1, got " + std::to_string(options.jobs));
  if (options.pipes.empty()) throw option_error("--pipes", "name at least one pipe");
  for (const auto& a : options.algorithms) {
    if (std::find(kPaperAlgorithms.begin(), kPaperAlgorithms.end(), a) == kPaperAlgorithms.end()) {
      throw option_error("--algorithms", "unknown algorithm '" + a +
                                             "' (expected bees, ga, pso, pagmo-pso, pagmo-sga, pagmo-abc or pagmo-de)");
    }
  }
  for (const auto& s : options.strategies) {
    if (s != "str1" && s != "str2" && s != "str3" && s != "str4") {
      throw option_error("--strategies", "unknown strategy '" + s + "' (expected str1, str2, str3 or str4)");
    }
  }
  for (int s : options.sets) {
    if (s < 1 || s > 9) throw option_error("--sets", "set numbers run from 1 to 9, got " + std::to_string(s));
  }
  for (const Configuration& c : paper_configurations()) {
    if (selected(options.algorithms, c.algorithm) && (c.strategy.empty() || selected(options.strategies, c.strategy)) &&
        selected(options.sets, c.set)) {
      results.configurations.push_back(c);
    }
  }
  const bool single_ik = options.single_ik && selected(options.algorithms, std::string("bees")) &&
                         selected(options.strategies, std::string("str3")) && selected(options.sets, 7);
  if (results.configurations.empty() && !single_ik) {
    throw option_error("--sets", "no configuration is left to run by --algorithms, --strategies and --sets");
  }

  const fs::path optima_file =
      options.optima.empty() ? options.orders / "benchmark" / "known_optima.yaml" : options.optima;
  const auto optima = read_known_optima(optima_file);
  std::set<std::string> seen;
  for (const std::string& name : options.pipes) {
    if (!seen.insert(name).second) throw option_error("--pipes", "names " + name + " twice");
    if (optima.count(name) == 0) {
      std::string known;
      for (const auto& [n, o] : optima) known += (known.empty() ? "" : ", ") + n;
      throw option_error("--pipes",
                         "unknown pipe '" + name + "': " + optima_file.string() + " has known optima for " + known);
    }
  }
  for (const std::string& name : options.pipes) results.pipes.push_back(load_pipe(name, optima.at(name), options));
  check_writable(options.out);

  const auto runs = static_cast<std::size_t>(options.runs);
  const std::size_t pipes = results.pipes.size();
  std::atomic<double> build_seconds{0};
  std::size_t problems_built = 0;

  // The paper's algorithms first, then the peers: each part's wall time is reported.
  for (const bool peers : {false, true}) {
    std::vector<std::size_t> configurations;
    for (std::size_t c = 0; c < results.configurations.size(); ++c) {
      if (results.configurations[c].peer.has_value() == peers) configurations.push_back(c);
    }
    if (configurations.empty()) continue;
    const std::size_t first = results.runs.size();
    const std::size_t count = configurations.size() * pipes * runs;
    results.runs.resize(first + count);
    Progress progress(configurations.size() * pipes, runs);
    const auto phase_started = Clock::now();
    run_tasks(count, options.jobs, [&](std::size_t i) {
      const std::size_t group = i / runs;
      const std::size_t c = configurations[group / pipes], p = group % pipes;
      RunRecord record = run_protocol(results.configurations[c], results.pipes[p],
                                      static_cast<std::uint32_t>(options.first_seed + i % runs), build_seconds);
      record.configuration = c;
      record.pipe = p;
      results.runs[first + i] = record;
      progress.finished(group, [&] {
        int successes = 0;
        double evaluations = 0, seconds = 0;
        for (std::size_t k = 0; k < runs; ++k) {
          const RunRecord& r = results.runs[first + group * runs + k];
          successes += r.success ? 1 : 0;
          evaluations += static_cast<double>(r.evaluations);
          seconds += r.seconds;
        }
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(2);
        line << describe(results.configurations[c]) << " on " << results.pipes[p].name << ": " << successes << '/'
             << runs << " reached the optimum, mean " << std::setprecision(0) << evaluations / runs << " evaluations, "
             << std::setprecision(2) << seconds / runs << " s per run";
        return line.str();
      });
    });
    problems_built += count;
    results.phases.push_back(
        {peers ? "peers (pagmo2)" : "protocol (BA, GA, PSO)", seconds_since(phase_started), count});
  }

  if (single_ik) {
    const std::size_t count = pipes * 2 * runs;
    results.single_ik.resize(count);
    Progress progress(pipes * 2, runs);
    const auto phase_started = Clock::now();
    run_tasks(count, options.jobs, [&](std::size_t i) {
      const std::size_t group = i / runs;
      const std::size_t p = group / 2;
      const bool single = group % 2 == 1;
      SingleIkRun run =
          run_single_ik(results.pipes[p], single, static_cast<std::uint32_t>(options.first_seed + i % runs), build_seconds);
      run.pipe = p;
      results.single_ik[i] = std::move(run);
      progress.finished(group, [&] {
        int feasible = 0;
        double best = 0, seconds = 0;
        std::size_t iterations = 0;
        for (std::size_t k = 0; k < runs; ++k) {
          const SingleIkRun& r = results.single_ik[group * runs + k];
          if (r.best_constraint_cost.back() == 0) {
            ++feasible;
            best += r.best_total.back();
          }
          for (double s : r.seconds) seconds += s;
          iterations += r.seconds.size();
        }
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(4);
        line << "BA str3 set 7, 30 iterations, " << (single ? "single-IK" : "multi-IK") << " on "
             << results.pipes[p].name << ": " << feasible << '/' << runs << " runs feasible, mean best ";
        if (feasible > 0)
          line << best / feasible;
        else
          line << "-";
        line << ", " << std::setprecision(3) << seconds / static_cast<double>(std::max<std::size_t>(iterations, 1))
             << " s per iteration";
        return line.str();
      });
    });
    problems_built += count;
    results.phases.push_back({"multi-IK vs single-IK", seconds_since(phase_started), count});
  }

  results.problem_build_seconds = problems_built == 0 ? 0 : build_seconds.load() / static_cast<double>(problems_built);
  results.total_seconds = seconds_since(started);

  const fs::path out = options.out;
  std::vector<std::pair<std::string, std::string>> files = plots(results);
  files.emplace_back("runs.csv", runs_csv(results));
  if (single_ik) files.emplace_back("single_ik.csv", single_ik_csv(results));
  files.emplace_back("machine.md", machine_markdown(results));
  files.emplace_back("tables.md", tables_markdown(results));
  // Figures and tables of an earlier, larger run into the same directory would pass for this
  // run's: remove those this run does not write again.
  std::set<std::string> written;
  for (const auto& file : files) written.insert(file.first);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    const bool figure =
        name.ends_with(".svg") && (name.starts_with("fig13-") || name.starts_with("success-vs-evaluations"));
    if ((figure || name == "single_ik.csv") && written.count(name) == 0) fs::remove(entry.path());
  }
  for (const auto& [name, contents] : files) write_file_atomically(out / name, contents);
  std::cout << (out / "tables.md").string() << ": " << results.runs.size() << " protocol runs, "
            << results.single_ik.size() << " multi/single-IK runs, " << std::fixed << std::setprecision(1)
            << results.total_seconds << " s\n";
}

}  // namespace pipegrasp::cli::bench

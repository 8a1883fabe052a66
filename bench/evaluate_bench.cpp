// Grasp evaluation of the paper's pipes in the FIAB cell (jobs/pipeN.yaml): one full
// evaluation (IK of every waypoint, collision checks, the IK-graph path, approach and retreat,
// O2) of a feasible grasp, of an infeasible one, and the lower bound the exhaustive search
// orders by. The grasps are those of a coarse grid (10 mm, 10°) over the whole pipe, sorted
// into feasible and infeasible once at start-up; each iteration evaluates the next one in turn,
// so the time is a mean over the pipe. Evaluations are cold except for the O2 memo, which the
// start-up scan fills (it is memoised per position in every real run too). Besides the mean
// (Time), median_us and p90_us are the median and 90th percentile of single evaluations.
//
// The wrapped joints: Pipe1 on the UR10e (bench/orders/pipe1-ur10e.yaml, every joint but the
// elbow ±360°, up to 256 IK solutions per waypoint) against the ABB IRB 2400 on jobs/pipe1.yaml
// (axis 6 ±400°, up to 24), on the same grid (pipe1, pipe1_ur10e), and on every 11th grasp of it
// (the *_sample cases, which the dense search over every variant managed in minutes).
//
// A free carriage: the *_free_carriage_sample cases, against pipe1_abb_sample.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "evaluate/evaluator.hpp"

namespace {

using namespace pipegrasp;

struct Setup {
  parse::Order order;
  std::unique_ptr<collision::Cell> cell;
  std::unique_ptr<kinematics::Robot> robot;
  std::unique_ptr<evaluate::Problem> problem;
  std::unique_ptr<evaluate::EvaluationWorkspace> workspace;
  std::vector<frame::GridGrasp> feasible, infeasible;

  /// `order_file` relative to the source tree; every `sample`th grasp of the coarse grid; with
  /// `free_carriage` the rail's carriage free (its default step) instead of the order's setting.
  Setup(const std::string& order_file, std::uint64_t sample, bool free_carriage = false)
      : order(parse::load_order(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / order_file, PIPEGRASP_SOURCE_DIR)) {
    if (free_carriage) order.carriage = parse::CarriageSettings{.free = true};
    cell = std::make_unique<collision::Cell>(collision::Cell::load(order.cell_file, order.allowed_root));
    kinematics::RobotLoadOptions options;
    options.allowed_root = order.allowed_root;
    options.world_T_mount = cell->robot_mount();
    robot = std::make_unique<kinematics::Robot>(kinematics::Robot::load(order.robot_file, options));
    problem = std::make_unique<evaluate::Problem>(order, *robot, *cell);
    workspace = std::make_unique<evaluate::EvaluationWorkspace>(*problem);
    const frame::GraspGrid& grid = problem->grid();
    const auto len_stride = static_cast<std::uint64_t>(10.0 / order.grid.len_step_mm);
    const auto phi_stride = static_cast<std::uint64_t>(10.0 / order.grid.phi_step_deg);
    std::uint64_t coarse = 0;
    for (std::uint64_t i = 0; i < grid.size(); ++i) {
      const frame::GridGrasp g = grid.at(i);
      if (static_cast<std::uint64_t>(g.len_index) % len_stride != 0 ||
          static_cast<std::uint64_t>(g.phi_index) % phi_stride != 0 || coarse++ % sample != 0) {
        continue;
      }
      const bool ok = evaluate::evaluate(*problem, *workspace, g).score.feasible();
      (ok ? feasible : infeasible).push_back(g);
    }
  }
};

// "pipeN": jobs/pipeN.yaml, the whole coarse grid; "pipe1-ur10e" the UR10e's Pipe1 on it;
// "pipe1-sample", "pipe1-ur10e-sample": every 11th grasp of it.
Setup& setup(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Setup>> setups;
  auto& entry = setups[name];
  if (!entry) {
    if (name == "pipe1-sample") {
      entry = std::make_unique<Setup>("jobs/pipe1.yaml", 11);
    } else if (name == "pipe1-free-sample") {
      entry = std::make_unique<Setup>("jobs/pipe1.yaml", 11, true);
    } else if (name == "pipe1-ur10e-sample") {
      entry = std::make_unique<Setup>("bench/orders/pipe1-ur10e.yaml", 11);
    } else if (name == "pipe1-ur10e") {
      entry = std::make_unique<Setup>("bench/orders/pipe1-ur10e.yaml", 1);
    } else {
      entry = std::make_unique<Setup>("jobs/" + name + ".yaml", 1);
    }
  }
  return *entry;
}

std::vector<double> sorted_seconds(benchmark::State& state) {
  std::vector<double> seconds;
  seconds.reserve(static_cast<std::size_t>(state.max_iterations));
  return seconds;
}

void count_spread(benchmark::State& state, std::vector<double>& seconds) {
  std::sort(seconds.begin(), seconds.end());
  if (!seconds.empty()) {
    state.counters["median_us"] = seconds[seconds.size() / 2] * 1e6;
    state.counters["p90_us"] = seconds[seconds.size() * 9 / 10] * 1e6;
  }
}

void run(benchmark::State& state, const std::string& pipe, bool feasible) {
  Setup& s = setup(pipe);
  const auto& grasps = feasible ? s.feasible : s.infeasible;
  std::size_t next = 0;
  // The mean hides a skewed spread (a few grasps cost many failed edges): the typical grasp is
  // the median of single evaluations.
  std::vector<double> seconds = sorted_seconds(state);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(evaluate::evaluate(*s.problem, *s.workspace, grasps[next]));
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    next = (next + 1) % grasps.size();
  }
  count_spread(state, seconds);
  state.counters["grasps"] = static_cast<double>(grasps.size());
  state.counters["waypoints"] = static_cast<double>(s.problem->waypoint_count());
}

void BM_EvaluateFeasible(benchmark::State& state, const std::string& pipe) { run(state, pipe, true); }
void BM_EvaluateInfeasible(benchmark::State& state, const std::string& pipe) { run(state, pipe, false); }

void BM_LowerBound(benchmark::State& state, const std::string& pipe) {
  Setup& s = setup(pipe);
  std::size_t next = 0;
  std::vector<double> seconds = sorted_seconds(state);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(evaluate::lower_bound(*s.problem, *s.workspace, s.feasible[next]));
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    next = (next + 1) % s.feasible.size();
  }
  count_spread(state, seconds);
}

}  // namespace

BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe1, std::string("pipe1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe2, std::string("pipe2"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe3, std::string("pipe3"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateInfeasible, pipe1, std::string("pipe1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateInfeasible, pipe2, std::string("pipe2"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateInfeasible, pipe3, std::string("pipe3"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LowerBound, pipe1, std::string("pipe1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe1_ur10e, std::string("pipe1-ur10e"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LowerBound, pipe1_ur10e, std::string("pipe1-ur10e"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe1_abb_sample, std::string("pipe1-sample"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe1_ur10e_sample, std::string("pipe1-ur10e-sample"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LowerBound, pipe1_abb_sample, std::string("pipe1-sample"))->Unit(benchmark::kMicrosecond);
// The rail: the same sample of Pipe1 with the carriage free (every 200 mm of the FIAB's travel).
BENCHMARK_CAPTURE(BM_EvaluateFeasible, pipe1_abb_free_carriage_sample, std::string("pipe1-free-sample"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LowerBound, pipe1_abb_free_carriage_sample, std::string("pipe1-free-sample"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LowerBound, pipe1_ur10e_sample, std::string("pipe1-ur10e-sample"))->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

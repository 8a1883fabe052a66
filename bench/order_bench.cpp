// The fixed cost of one order in `run` and `batch`, paid whatever the cache holds: reading the
// order, loading its cell and robot (the robot's load-time check of its analytic IK against the
// URDF on 256 configurations), building the evaluation problem (grid, collision model, FEA
// model), the context key (hashing the robot, URDF and cell files), and all of it together as
// pipeline/order_context.cpp does it, for each paper pipe (jobs/pipeN.yaml).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "cache_keys.hpp"
#include "order_context.hpp"

namespace {

using namespace pipegrasp;
const std::filesystem::path kJobs = std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs";

std::filesystem::path pipe_file(const benchmark::State& state) {
  return kJobs / ("pipe" + std::to_string(state.range(0)) + ".yaml");
}

void BM_ReadOrder(benchmark::State& state) {
  const auto file = pipe_file(state);
  for (auto _ : state) benchmark::DoNotOptimize(parse::load_order(file, {}));
}

void BM_LoadCell(benchmark::State& state) {
  const parse::Order order = parse::load_order(pipe_file(state), {});
  for (auto _ : state) benchmark::DoNotOptimize(cli::load_order_cell(order));
}

void BM_LoadRobot(benchmark::State& state) {
  const parse::Order order = parse::load_order(pipe_file(state), {});
  const collision::Cell cell = cli::load_order_cell(order);
  for (auto _ : state) benchmark::DoNotOptimize(cli::load_order_robot(order, cell));
}

void BM_BuildProblem(benchmark::State& state) {
  const parse::Order order = parse::load_order(pipe_file(state), {});
  const collision::Cell cell = cli::load_order_cell(order);
  const kinematics::Robot robot = cli::load_order_robot(order, cell);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate::Problem(order, robot, cell));
}

void BM_ContextKey(benchmark::State& state) {
  const cli::OrderContext context = cli::load_order_context(pipe_file(state), {});
  for (auto _ : state) benchmark::DoNotOptimize(cli::context_key(*context.problem, false));
}

void BM_LoadOrderContext(benchmark::State& state) {
  const auto file = pipe_file(state);
  for (auto _ : state) benchmark::DoNotOptimize(cli::load_order_context(file, {}));
}

}  // namespace

BENCHMARK(BM_ReadOrder)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadCell)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadRobot)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildProblem)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContextKey)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadOrderContext)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

// Micro-benchmarks of the kinematics stage on the shipped robots. Each iteration handles one
// pose or configuration from a pool of 1024 random reachable ones (fixed seed), so the times
// are per call, averaged over varied inputs. The *Before benchmarks time the OPW closed form as it
// was before its branches shared their trigonometry (bench/reference/), for the side-by-side.
//   kinematics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "kinematics/ik.hpp"
#include "kinematics/robot.hpp"
#include "reference/ik_before.hpp"

namespace {

using namespace pipegrasp::kinematics;

constexpr std::size_t kPool = 1024;

struct Fixture {
  Robot robot;
  std::vector<Joints> configurations;
  std::vector<Joints> seeds;  // configurations perturbed by up to ±0.05 rad
  std::vector<Eigen::Isometry3d> poses;
};

const Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[name];
  if (!slot) {
    Robot robot = Robot::load(std::string(PIPEGRASP_SOURCE_DIR) + "/jobs/robots/" + name + ".yaml");
    slot = std::make_unique<Fixture>(Fixture{std::move(robot), {}, {}, {}});
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    for (std::size_t n = 0; n < kPool; ++n) {
      Joints q = slot->robot.zero_configuration(), seed = q;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const JointLimit& lim = slot->robot.joints()[i].limit;
        q[i] = std::uniform_real_distribution<double>(lim.lower + 0.1, lim.upper - 0.1)(rng);
        seed[i] = q[i] + noise(rng);
      }
      slot->configurations.push_back(q);
      slot->seeds.push_back(seed);
      slot->poses.push_back(slot->robot.tcp_pose(q));
    }
  }
  return *slot;
}

template <auto solve>
void ik_all_solutions(benchmark::State& state, const std::string& name) {
  const Fixture& f = fixture(name);
  auto solutions = std::make_unique<IkSolutions>();
  std::size_t i = 0;
  long total = 0;
  for (auto _ : state) {
    solve(f.robot, f.poses[i++ % kPool], *solutions);
    benchmark::DoNotOptimize(solutions->count);
    total += solutions->count;
  }
  state.counters["solutions"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kAvgIterations);
}

void BM_IkAllSolutions(benchmark::State& state, const std::string& name) {
  ik_all_solutions<[](const Robot& robot, const Eigen::Isometry3d& pose, IkSolutions& out) {
    solve_ik(robot, pose, out);
  }>(state, name);
}
void BM_IkAllSolutionsBefore(benchmark::State& state, const std::string& name) {
  ik_all_solutions<pipegrasp::reference::solve_ik_before>(state, name);
}

// The closed form alone (≤ 8 branches, no limits, no turn variants).
template <typename Solve>
void analytic_branches(benchmark::State& state, const std::string& name, Solve&& solve) {
  const Fixture& f = fixture(name);
  std::vector<Eigen::Isometry3d> flanges;
  for (const auto& pose : f.poses) flanges.push_back(f.robot.base_T_world() * pose * f.robot.tcp_T_flange());
  AnalyticSolutions raw;
  std::size_t i = 0;
  for (auto _ : state) {
    solve(flanges[i++ % kPool], raw);
    benchmark::DoNotOptimize(raw.count);
  }
}

void BM_AnalyticBranches(benchmark::State& state, const std::string& name) {
  const Robot& robot = fixture(name).robot;
  analytic_branches(state, name, [&](const Eigen::Isometry3d& flange, AnalyticSolutions& raw) {
    analytic_inverse(robot.analytic_model(), flange, raw);
  });
}
void BM_AnalyticBranchesBefore(benchmark::State& state, const std::string& name) {
  const OpwModel& model = std::get<OpwModel>(fixture(name).robot.analytic_model());
  analytic_branches(state, name, [&](const Eigen::Isometry3d& flange, AnalyticSolutions& raw) {
    pipegrasp::reference::opw_inverse_before(model, flange, raw);
  });
}

void BM_Fk(benchmark::State& state, const std::string& name) {
  const Fixture& f = fixture(name);
  std::size_t i = 0;
  for (auto _ : state) {
    Eigen::Isometry3d pose = f.robot.tcp_pose(f.configurations[i++ % kPool]);
    benchmark::DoNotOptimize(pose);
  }
}

void BM_Jacobian(benchmark::State& state, const std::string& name) {
  const Fixture& f = fixture(name);
  Jacobian jac;
  std::size_t i = 0;
  for (auto _ : state) {
    f.robot.jacobian(f.configurations[i++ % kPool], jac);
    benchmark::DoNotOptimize(jac);
  }
}

void BM_LinkPoses(benchmark::State& state, const std::string& name) {
  const Fixture& f = fixture(name);
  std::vector<Eigen::Isometry3d> poses(f.robot.links().size());
  std::size_t i = 0;
  for (auto _ : state) {
    f.robot.link_poses(f.configurations[i++ % kPool], poses);
    benchmark::DoNotOptimize(poses.data());
  }
}

void BM_NumericIk(benchmark::State& state, const std::string& name) {
  const Fixture& f = fixture(name);
  std::size_t i = 0;
  long failures = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kPool;
    const auto q = numeric_ik(f.robot, f.poses[k], f.seeds[k]);
    failures += !q.has_value();
    benchmark::DoNotOptimize(q);
  }
  state.counters["failures"] =
      benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}

#define PIPEGRASP_ROBOT_BENCH(fn)                                               \
  BENCHMARK_CAPTURE(fn, abb_irb2400_10, std::string("abb_irb2400_10"));         \
  BENCHMARK_CAPTURE(fn, kuka_kr16_2, std::string("kuka_kr16_2"));               \
  BENCHMARK_CAPTURE(fn, kuka_kr6_r700_sixx, std::string("kuka_kr6_r700_sixx")); \
  BENCHMARK_CAPTURE(fn, ur10e, std::string("ur10e"))

#define PIPEGRASP_OPW_BENCH(fn)                                                 \
  BENCHMARK_CAPTURE(fn, abb_irb2400_10, std::string("abb_irb2400_10"));         \
  BENCHMARK_CAPTURE(fn, kuka_kr16_2, std::string("kuka_kr16_2"));               \
  BENCHMARK_CAPTURE(fn, kuka_kr6_r700_sixx, std::string("kuka_kr6_r700_sixx"))

PIPEGRASP_ROBOT_BENCH(BM_IkAllSolutions);
PIPEGRASP_OPW_BENCH(BM_IkAllSolutionsBefore);
PIPEGRASP_ROBOT_BENCH(BM_AnalyticBranches);
PIPEGRASP_OPW_BENCH(BM_AnalyticBranchesBefore);
PIPEGRASP_ROBOT_BENCH(BM_Fk);
PIPEGRASP_ROBOT_BENCH(BM_Jacobian);
PIPEGRASP_ROBOT_BENCH(BM_LinkPoses);
PIPEGRASP_ROBOT_BENCH(BM_NumericIk);

}  // namespace

BENCHMARK_MAIN();

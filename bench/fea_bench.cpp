// FEA stage micro-benchmarks on the paper's Pipe1 (copper OD 12 / ID 10, 25 mm elements,
// ≈300 DOF). Targets: one grasp position build + factor + 3 solves ≤ 60 µs median;
// every position of Pipe1 on the 1 mm grid ≤ 0.2 s.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <vector>

#include "fea/deformation.hpp"

namespace {

using namespace pipegrasp;

frame::PipeFrame pipe1() {
  frame::PipeSpec spec;
  spec.materials = {{"copper", 8960.0, 110e9, 40e9}};
  const std::pair<const char*, Eigen::Vector3d> nodes[] = {
      {"N1", {0, 0, 0}},       {"N2", {200, 0, 0}},     {"N3", {200, 200, 0}},
      {"N4", {200, 200, 150}}, {"N5", {400, 200, 150}}, {"N6", {200, -200, 150}},
      {"N7", {200, -200, 250}}};
  for (const auto& [id, p] : nodes) spec.nodes.push_back({id, p / 1000.0});
  const std::pair<const char*, const char*> sections[] = {{"N1", "N2"}, {"N2", "N3"}, {"N3", "N4"},
                                                          {"N4", "N5"}, {"N4", "N6"}, {"N6", "N7"}};
  int i = 0;
  for (const auto& [from, to] : sections) {
    frame::SectionSpec s;
    s.id = "S" + std::to_string(++i);
    s.from = from;
    s.to = to;
    s.outer_diameter_m = 0.012;
    s.inner_diameter_m = 0.010;
    s.material = "copper";
    spec.sections.push_back(s);
  }
  return frame::PipeFrame::build(spec);
}

std::vector<Eigen::Matrix3d> trajectory(int n) {
  std::vector<Eigen::Matrix3d> rs;
  for (int k = 0; k < n; ++k) {
    rs.push_back(
        Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  }
  return rs;
}

// Warm: the workspace has this position's pattern and symbolic analysis (the common case in a
// run: consecutive len on one section share it). Model build + K + factor + 3 solves.
void BM_OnePositionWarm(benchmark::State& state) {
  const fea::FeaModel model(pipe1());
  fea::DeformationWorkspace ws;
  ws.solve(model, 4, 0.2);
  for (auto _ : state) {
    const auto& r = ws.solve(model, 4, 0.2);
    benchmark::DoNotOptimize(&r);
  }
  state.counters["dof"] = 6.0 * (static_cast<double>(ws.solve(model, 4, 0.2).node_count()) - 1);
}
BENCHMARK(BM_OnePositionWarm)->Unit(benchmark::kMicrosecond);

// Cold: also builds the sparsity pattern and runs CHOLMOD's symbolic analysis (AMD).
void BM_OnePositionCold(benchmark::State& state) {
  const fea::FeaModel model(pipe1());
  fea::BeamModel beam = fea::build_beam_model(model, 4, 0.2);
  beam.model_uid = 0;  // no pattern reuse
  fea::DeformationWorkspace ws;
  for (auto _ : state) {
    const auto& r = ws.solve(beam);
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_OnePositionCold)->Unit(benchmark::kMicrosecond);

// Every position on the 1 mm grid, each evaluated for a 20-waypoint trajectory (O2), starting
// from an empty workspace (all symbolic analyses included).
void BM_AllPositions1mm(benchmark::State& state) {
  const fea::FeaModel model(pipe1());
  const auto rs = trajectory(20);
  std::vector<double> out(rs.size());
  std::int64_t positions = 0;
  for (auto _ : state) {
    fea::DeformationWorkspace ws;
    double total = 0;
    positions = 0;
    for (int s = 0; s < model.section_count(); ++s) {
      const int steps = static_cast<int>(std::lround(model.section_length_m(s) * 1000.0));
      for (int j = 0; j <= steps; ++j) {
        const auto& r = ws.solve(model, s, j * 0.001);
        total += fea::max_deformations_mm(r, rs, model.settings().gravity_world, out);
        ++positions;
      }
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["positions"] = static_cast<double>(positions);
}
BENCHMARK(BM_AllPositions1mm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// Collision checks in the FIAB cell with the 10 mm safety distance: one configuration (robot,
// gripper and the paper's Pipe1 attached at a grasp), and one waypoint-to-waypoint segment at
// the default 1° resolution — for both ways of testing the margin.
#include <benchmark/benchmark.h>

#include <random>

#include "collision/collision_model.hpp"

namespace {

using namespace pipegrasp;
const std::filesystem::path kJobs = std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs";

frame::PipeFrame pipe1() {
  frame::PipeSpec spec;
  spec.materials = {{"copper", 8960, 110e9, 40e9}};
  const double xyz[][3] = {{0, 0, 0},       {200, 0, 0},      {200, 200, 0},  {200, 200, 150},
                           {400, 200, 150}, {200, -200, 150}, {200, -200, 250}};
  for (int i = 0; i < 7; ++i) {
    spec.nodes.push_back({"N" + std::to_string(i + 1), Eigen::Vector3d(xyz[i][0], xyz[i][1], xyz[i][2]) / 1000});
  }
  const char* ends[][2] = {{"N1", "N2"}, {"N2", "N3"}, {"N3", "N4"}, {"N4", "N5"}, {"N4", "N6"}, {"N6", "N7"}};
  for (int i = 0; i < 6; ++i) {
    spec.sections.push_back({"S" + std::to_string(i + 1), ends[i][0], ends[i][1], 0.012, 0.010, "copper", {}});
  }
  return frame::PipeFrame::build(spec);
}

struct Setup {
  collision::Cell cell;
  kinematics::Robot robot;
  frame::PipeFrame pipe;
  std::vector<kinematics::Joints> free_states;
  std::vector<std::pair<kinematics::Joints, kinematics::Joints>> segments;

  Setup()
      : cell(collision::Cell::load(kJobs / "cells" / "fiab.yaml", kJobs)),
        robot(kinematics::Robot::load(kJobs / "robots" / "abb_irb2400_10.yaml",
                                      {kJobs, cell.robot_mount(), 256})),
        pipe(pipe1()) {
    // Free configurations with the pipe gripped on S4 at 79 mm, sampled around a pose that
    // carries it above the floor, and short motions between them (up to 15° per joint).
    const collision::CollisionModel model(robot, cell, pipe, {});
    collision::CollisionWorkspace workspace(model);
    workspace.attach_pipe(frame::grasp_pose(pipe, {3, 0.079, -2.705, true}).inverse(), 3);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> spread(-0.6, 0.6), step(-0.26, 0.26);
    const kinematics::Joints nominal{1.5707963267948966, 0, 0, 0, -1.5707963267948966, 0};
    while (free_states.size() < 256) {
      kinematics::Joints q = nominal;
      for (double& v : q) v += spread(random);
      if (robot.within_limits(q) && workspace.configuration_free(q, collision::Phase::carrying)) {
        free_states.push_back(q);
      }
    }
    for (const auto& q : free_states) {
      kinematics::Joints next = q;
      for (double& v : next) v += step(random);
      if (robot.within_limits(next) && workspace.configuration_free(next, collision::Phase::carrying)) {
        segments.emplace_back(q, next);
      }
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

collision::CollisionSettings settings_for(int method) {
  collision::CollisionSettings settings;
  settings.margin_method = method == 0 ? collision::MarginMethod::inflated_shapes
                                       : collision::MarginMethod::distance_queries;
  return settings;
}

void BM_ConfigurationCheck(benchmark::State& state) {
  const Setup& s = setup();
  const collision::CollisionModel model(s.robot, s.cell, s.pipe, settings_for(static_cast<int>(state.range(0))));
  collision::CollisionWorkspace workspace(model);
  workspace.attach_pipe(frame::grasp_pose(s.pipe, {3, 0.079, -2.705, true}).inverse(), 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(workspace.configuration_free(s.free_states[i++ % s.free_states.size()],
                                                          collision::Phase::carrying));
  }
  state.SetLabel(state.range(0) == 0 ? "inflated shapes" : "distance queries");
}
BENCHMARK(BM_ConfigurationCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SegmentCheck(benchmark::State& state) {
  const Setup& s = setup();
  const collision::CollisionModel model(s.robot, s.cell, s.pipe, settings_for(static_cast<int>(state.range(0))));
  collision::CollisionWorkspace workspace(model);
  workspace.attach_pipe(frame::grasp_pose(s.pipe, {3, 0.079, -2.705, true}).inverse(), 3);
  std::size_t i = 0;
  long states = 0;
  for (auto _ : state) {
    const auto& [a, b] = s.segments[i++ % s.segments.size()];
    int checked = 0;
    benchmark::DoNotOptimize(workspace.segment_free(a, b, collision::Phase::carrying, nullptr, &checked));
    states += checked;
  }
  state.counters["states"] = benchmark::Counter(static_cast<double>(states), benchmark::Counter::kAvgIterations);
  state.SetLabel(state.range(0) == 0 ? "inflated shapes" : "distance queries");
}
BENCHMARK(BM_SegmentCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

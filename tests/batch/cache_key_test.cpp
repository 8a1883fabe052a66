// The context keys: stable for the same inputs, changed by what the results depend on and by
// nothing else; and the value encodings of both record kinds: exact, compact and strict.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <random>

#include "cache/content_hash.hpp"
#include "cache_keys.hpp"
#include "evaluate/parallel.hpp"
#include "order_context.hpp"

namespace {

using namespace pipegrasp;

const cli::OrderContext& pipe1() {
  static const cli::OrderContext context =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml", {});
  return context;
}

TEST(ContextKey, IsADigestAndStable) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(*c.problem, false);
  EXPECT_TRUE(cache::is_digest(key));
  EXPECT_EQ(key, cli::context_key(*c.problem, false));
}

TEST(ContextKey, EvaluatorVersionAndSingleIkChangeIt) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(*c.problem, false);
  EXPECT_NE(key, cli::context_key(*c.problem, false, evaluate::kEvaluatorVersion + 1));
  EXPECT_NE(key, cli::context_key(*c.problem, true));
}

TEST(ContextKey, NightlyCopyHasTheSameKeyAsTheOriginal) {
  // Same robot, cell, pipe and settings, another file, comments and relative paths.
  const auto& c = pipe1();
  const cli::OrderContext copy =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "nightly" / "pipe1-repeat.yaml", {});
  EXPECT_EQ(cli::context_key(*c.problem, false),
            cli::context_key(*copy.problem, false));
}

// The key holds every field of evaluate::ProblemSettings: each one changed in turn changes it.
// The structured bindings stop compiling when a field is added, so that it joins this list.
TEST(ContextKey, EveryProblemSettingChangesIt) {
  const auto& c = pipe1();
  const std::string key = cli::context_key(*c.problem, false);
  auto key_of = [&](const std::function<void(evaluate::ProblemSettings&)>& edit) {
    evaluate::ProblemSettings settings = c.problem->settings();
    edit(settings);
    return cli::context_key(evaluate::Problem(settings, *c.robot, *c.cell), false);
  };
  auto nudge = [](double& v) { v = std::nextafter(v, 2 * v + 1); };
  int fields = 0;
  auto changes = [&](const char* what, const std::function<void(evaluate::ProblemSettings&)>& edit) {
    ++fields;
    EXPECT_NE(key, key_of(edit)) << what;
  };
  {
    const auto& [pipe, trajectory, grid, weights, collision, fea, approach, carriage] = c.problem->settings();
    const auto& [free, locked_m, step_m, metres_per_radian, max_step_m] = carriage;
    (void)free, (void)locked_m, (void)step_m, (void)metres_per_radian, (void)max_step_m;
    (void)pipe, (void)trajectory, (void)weights;
    const auto& [len_step_mm, phi_step_deg] = grid;
    const auto& [safety_distance_m, max_joint_step_rad] = collision;
    const auto& [max_element_m, shear] = fea;
    const auto& [distance_m, checked] = approach;
    (void)len_step_mm, (void)phi_step_deg, (void)safety_distance_m, (void)max_joint_step_rad, (void)max_element_m, (void)shear,
        (void)distance_m, (void)checked;
  }
  changes("pipe", [](evaluate::ProblemSettings& s) {
    frame::PipeSpec spec;
    for (const auto& m : s.pipe.materials()) spec.materials.push_back(m);
    for (const auto& n : s.pipe.nodes()) spec.nodes.push_back(n);
    for (const auto& x : s.pipe.sections()) {
      spec.sections.push_back({x.id, s.pipe.nodes()[static_cast<std::size_t>(x.from)].id,
                               s.pipe.nodes()[static_cast<std::size_t>(x.to)].id, x.outer_diameter_m,
                               x.inner_diameter_m, s.pipe.materials()[static_cast<std::size_t>(x.material)].name, {}});
    }
    spec.sections.back().outer_diameter_m = std::nextafter(spec.sections.back().outer_diameter_m, 1.0);
    s.pipe = frame::PipeFrame::build(spec);
  });
  changes("trajectory", [&](evaluate::ProblemSettings& s) { nudge(s.trajectory[3].translation().x()); });
  changes("grid.len_step_mm", [&](evaluate::ProblemSettings& s) { s.grid.len_step_mm = 2; });
  changes("grid.phi_step_deg", [&](evaluate::ProblemSettings& s) { s.grid.phi_step_deg = 2; });
  for (std::size_t k = 0; k < evaluate::kObjectiveCount; ++k) {
    changes("weights", [&](evaluate::ProblemSettings& s) { nudge(s.weights[k]); });
  }
  changes("collision.safety_distance_m", [&](evaluate::ProblemSettings& s) { nudge(s.collision.safety_distance_m); });
  changes("collision.max_joint_step_rad", [&](evaluate::ProblemSettings& s) { nudge(s.collision.max_joint_step_rad); });
  changes("fea.max_element_m", [&](evaluate::ProblemSettings& s) { nudge(s.fea.max_element_m); });
  changes("fea.shear", [](evaluate::ProblemSettings& s) { s.fea.shear = !s.fea.shear; });
  changes("approach.distance_m", [&](evaluate::ProblemSettings& s) { nudge(s.approach.distance_m); });
  changes("approach.checked", [](evaluate::ProblemSettings& s) { s.approach.checked = !s.approach.checked; });
  changes("carriage.locked_m", [&](evaluate::ProblemSettings& s) { s.carriage.locked_m = 0.5; });
  changes("carriage.free", [](evaluate::ProblemSettings& s) { s.carriage.free = true; });
  // A free carriage's settings, each against the free carriage's key.
  evaluate::ProblemSettings free_settings = c.problem->settings();
  free_settings.carriage.free = true;
  const std::string free_key = cli::context_key(evaluate::Problem(free_settings, *c.robot, *c.cell), false);
  auto free_changes = [&](const char* what, const std::function<void(evaluate::ProblemSettings&)>& edit) {
    ++fields;
    evaluate::ProblemSettings settings = free_settings;
    edit(settings);
    EXPECT_NE(free_key, cli::context_key(evaluate::Problem(settings, *c.robot, *c.cell), false)) << what;
  };
  free_changes("carriage.step_m", [&](evaluate::ProblemSettings& s) { nudge(s.carriage.step_m); });
  free_changes("carriage.metres_per_radian", [&](evaluate::ProblemSettings& s) { nudge(s.carriage.metres_per_radian); });
  free_changes("carriage.max_step_m", [&](evaluate::ProblemSettings& s) { nudge(s.carriage.max_step_m); });
  EXPECT_EQ(fields, 15 + static_cast<int>(evaluate::kObjectiveCount));
  // The same settings give the same key.
  EXPECT_EQ(key, key_of([](evaluate::ProblemSettings&) {}));
}

TEST(DeformationContextKey, DependsOnlyOnWhatTheFeaReads) {
  const auto& c = pipe1();
  const std::string key = cli::deformation_context_key(*c.problem);
  EXPECT_TRUE(cache::is_digest(key));
  EXPECT_EQ(key, cli::deformation_context_key(*c.problem));
  EXPECT_NE(key, cli::context_key(*c.problem, false));
  EXPECT_NE(key, cli::deformation_context_key(*c.problem, fea::kDeformationVersion + 1));

  // Another robot (and its URDF) on the same order: a new grasp context, the same deformation
  // context.
  const cli::OrderContext kuka = cli::load_order_context(
      std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "nightly" / "pipe1-kuka.yaml", {});
  const evaluate::Problem on_kuka(c.order, *kuka.robot, *kuka.cell);
  EXPECT_NE(cli::context_key(*c.problem, false),
            cli::context_key(on_kuka, false));
  EXPECT_EQ(key, cli::deformation_context_key(on_kuka));

  auto key_of = [&](const std::function<void(parse::Order&)>& edit) {
    parse::Order order = c.order;
    edit(order);
    const evaluate::Problem problem(order, *c.robot, *c.cell);
    return cli::deformation_context_key(problem);
  };
  // Settings the FEA does not read.
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.collision.safety_distance_m += 0.001; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.objective.ahp_weights[0] += 0.01; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.grid.phi_step_deg = 2; }));
  EXPECT_EQ(key, key_of([](parse::Order& o) { o.trajectory[3].translation().z() += 0.001; }));
  // What it does read.
  EXPECT_NE(key, key_of([](parse::Order& o) { o.grid.len_step_mm = 2; }));
  EXPECT_NE(key, key_of([](parse::Order& o) { o.fea.max_element_m = 0.02; }));
  EXPECT_NE(key, key_of([](parse::Order& o) { o.fea.shear = true; }));
  EXPECT_NE(key, key_of([](parse::Order& o) {
    o.trajectory[3].linear() = Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                               o.trajectory[3].linear();
  }));
  EXPECT_NE(key, key_of([](parse::Order& o) { o.trajectory.push_back(o.trajectory.back()); }));
}

TEST(DeformationContextKey, ChangesWithThePipe) {
  const auto& c = pipe1();
  const cli::OrderContext pipe2 =
      cli::load_order_context(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe2.yaml", {});
  EXPECT_NE(cli::deformation_context_key(*c.problem), cli::deformation_context_key(*pipe2.problem));
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(DeformationRecord, RoundTripsBitForBitAndRejectsOtherBytes) {
  fea::PositionDeformation d;
  d.max_deform_mm = {0.0, 0.1 + 0.2, 1e-310, -0.0, std::nextafter(2.0, 3.0)};
  d.o2_mm = d.max_deform_mm[1] + d.max_deform_mm[2] + d.max_deform_mm[4];
  const std::string bytes = cli::encode_deformation(d);
  EXPECT_EQ(bytes.size(), 11u + 8u * 5u);
  const auto back = cli::decode_deformation(bytes, 5);
  ASSERT_TRUE(back);
  EXPECT_EQ(bits(back->o2_mm), bits(d.o2_mm));
  ASSERT_EQ(back->max_deform_mm.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(bits(back->max_deform_mm[i]), bits(d.max_deform_mm[i]));
  EXPECT_FALSE(cli::decode_deformation(bytes, 4));
  for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_FALSE(cli::decode_deformation(bytes.substr(0, n), 5)) << n;
  EXPECT_FALSE(cli::decode_deformation(bytes + '\0', 5));
  EXPECT_FALSE(cli::decode_deformation("\x02" + bytes.substr(1), 5));
}

}  // namespace

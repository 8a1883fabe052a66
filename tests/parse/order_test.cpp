#include "parse/order.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/pose.hpp"

namespace pipegrasp::parse {
namespace {

const std::filesystem::path kJobs = std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs";

TEST(Order, LoadsThePapersPipes) {
  const Order order = load_order(kJobs / "pipe3.yaml");
  EXPECT_EQ(order.id, "pipe3-fiab");
  EXPECT_EQ(order.pipe.sections().size(), 8u);
  EXPECT_EQ(order.robot_file, std::filesystem::canonical(kJobs / "robots" / "abb_irb2400_10.yaml"));
  EXPECT_EQ(order.allowed_root, std::filesystem::canonical(kJobs));
  ASSERT_EQ(order.trajectory.size(), 12u);
  EXPECT_TRUE(order.trajectory[0].translation().isApprox(Eigen::Vector3d(1.200, -0.925, 0.666), 1e-15));
  // Waypoint 10: yaw 90°, pitch 30°.
  const Eigen::Matrix3d expected = rotation_from_rpy(0, deg_to_rad(30), deg_to_rad(90));
  EXPECT_TRUE(order.trajectory[10].linear().isApprox(expected, 1e-15));
  ASSERT_EQ(order.objective.ahp_weights.size(), 3u);
  EXPECT_NEAR(order.objective.ahp_weights[0], 0.5876, 1e-4);
  EXPECT_NEAR(order.objective.ahp_consistency_ratio, 0.0079, 5e-5);
  EXPECT_EQ(order.collision.safety_distance_m, 0.010);
  EXPECT_EQ(order.fea.max_element_m, 0.025);
  EXPECT_FALSE(order.fea.shear);
  EXPECT_EQ(order.optimiser.algorithm, "bees");
  EXPECT_EQ(order.optimiser.bees.nre, 10);
  EXPECT_EQ(order.export_formats, (std::vector<std::string>{"rapid", "csv", "report"}));
  // The section lengths of the paper's Table 3.
  const double lengths_mm[] = {200, 150, 200, 200, 400, 150, 100, 50};
  for (int s = 0; s < 8; ++s) EXPECT_NEAR(order.pipe.section(s).length_m * 1000, lengths_mm[s], 1e-12);
}

// pipe3.yaml sets no optimiser parameters but the algorithm, strategy and seed, so the loader
// fills the rest from the schema's defaults: they must be the settings' own defaults, which
// the benchmark and every caller that builds settings in code rely on.
TEST(Order, SchemaDefaultsAreTheOptimiserSettingsDefaults) {
  const OptimiserSettings loaded = load_order(kJobs / "pipe3.yaml").optimiser;
  const OptimiserSettings defaults;
  EXPECT_EQ(loaded.max_iterations, defaults.max_iterations);
  EXPECT_EQ(loaded.target_cost, defaults.target_cost);
  const BeesSettings& b = loaded.bees;
  EXPECT_EQ(b.ns, defaults.bees.ns);
  EXPECT_EQ(b.ne, defaults.bees.ne);
  EXPECT_EQ(b.nb, defaults.bees.nb);
  EXPECT_EQ(b.nre, defaults.bees.nre);
  EXPECT_EQ(b.nrb, defaults.bees.nrb);
  EXPECT_EQ(b.stlim, defaults.bees.stlim);
  EXPECT_EQ(b.neighbourhood, defaults.bees.neighbourhood);
  EXPECT_EQ(b.shrink, defaults.bees.shrink);
  EXPECT_EQ(loaded.ga.population, defaults.ga.population);
  EXPECT_EQ(loaded.ga.mutation_rate, defaults.ga.mutation_rate);
  EXPECT_EQ(loaded.pso.population, defaults.pso.population);
  EXPECT_EQ(loaded.pso.connectivity, defaults.pso.connectivity);
}

TEST(Order, TableThreeLengthsOfPipesOneAndTwo) {
  const double pipe1_mm[] = {200, 200, 150, 200, 400, 100};
  const Order one = load_order(kJobs / "pipe1.yaml");
  for (int s = 0; s < 6; ++s) EXPECT_NEAR(one.pipe.section(s).length_m * 1000, pipe1_mm[s], 1e-12);
  const double pipe2_mm[] = {200, 200, 300, 200, 200};
  const Order two = load_order(kJobs / "pipe2.yaml");
  for (int s = 0; s < 5; ++s) EXPECT_NEAR(two.pipe.section(s).length_m * 1000, pipe2_mm[s], 1e-12);
}

TEST(Order, RefusesAnInconsistentAhpMatrixAtItsField) {
  std::string text = R"(id: a
robot: robots/abb_irb2400_10.yaml
cell: cells/fiab.yaml
pipe:
  materials: [{name: cu, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}]
  nodes: [{id: A, xyz_mm: [0, 0, 0]}, {id: B, xyz_mm: [100, 0, 0]}]
  sections: [{id: S1, from: A, to: B, od_mm: 12, id_mm: 10, material: cu}]
trajectory:
  - {position_mm: [0, 0, 0], rpy_deg: [0, 0, 0]}
  - {position_mm: [0, 0, 100], rpy_deg: [0, 0, 0]}
objective:
  ahp: [[1, 9, "1/9"], ["1/9", 1, 9], [9, "1/9", 1]]
)";
  const Document doc = Document::parse(text, (kJobs / "inline.yaml").string(), "order");
  try {
    read_order(doc, std::filesystem::canonical(kJobs));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.yaml:12:8: objective.ahp: the comparison matrix is inconsistent"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipegrasp::parse

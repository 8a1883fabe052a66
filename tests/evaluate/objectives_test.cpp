// The objective table is what the files say: the order schema's weights and AHP matrix, and
// result.json's cost and per-waypoint values, name exactly kObjectives' keys. And the terms and
// their weighted sums are the paper's formulas.
#include "evaluate/objectives.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "parse/order.hpp"

namespace pipegrasp::evaluate {
namespace {

YAML::Node schema(const std::string& name) {
  return YAML::LoadFile((std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "schemas" / (name + ".schema.yaml")).string());
}

std::set<std::string> keys_of(const YAML::Node& mapping) {
  std::set<std::string> keys;
  for (const auto& item : mapping) keys.insert(item.first.as<std::string>());
  return keys;
}

std::set<std::string> strings_of(const YAML::Node& sequence) {
  std::set<std::string> values;
  for (const auto& item : sequence) values.insert(item.as<std::string>());
  return values;
}

template <typename Key>
std::set<std::string> table_keys(Key key) {
  std::set<std::string> keys;
  for (const ObjectiveDefinition& o : kObjectives) {
    if (!(o.*key).empty()) keys.insert(std::string(o.*key));
  }
  return keys;
}

TEST(Objectives, TableIsInObjectiveOrder) {
  for (std::size_t k = 0; k < kObjectiveCount; ++k) EXPECT_EQ(static_cast<std::size_t>(kObjectives[k].objective), k);
}

TEST(Objectives, OrderSchemaWeighsExactlyTheTablesObjectives) {
  const YAML::Node objective = schema("order")["properties"]["objective"]["properties"];
  const YAML::Node weights = objective["weights"];
  EXPECT_EQ(keys_of(weights["properties"]), table_keys(&ObjectiveDefinition::weight_key));
  EXPECT_EQ(strings_of(weights["required"]), table_keys(&ObjectiveDefinition::weight_key));
  const YAML::Node ahp = objective["ahp"];
  EXPECT_EQ(ahp["minItems"].as<std::size_t>(), kObjectiveCount);
  EXPECT_EQ(ahp["maxItems"].as<std::size_t>(), kObjectiveCount);
  EXPECT_EQ(ahp["items"]["minItems"].as<std::size_t>(), kObjectiveCount);
  EXPECT_EQ(ahp["items"]["maxItems"].as<std::size_t>(), kObjectiveCount);
}

TEST(Objectives, ResultSchemaHoldsEveryObjectivesValueAndWeight) {
  const YAML::Node root = schema("result");
  const YAML::Node cost = root["$defs"]["cost"];
  std::set<std::string> values = table_keys(&ObjectiveDefinition::value_key);
  values.insert("total");
  values.insert("weights");
  EXPECT_EQ(keys_of(cost["properties"]), values);
  EXPECT_EQ(strings_of(cost["required"]), values);
  EXPECT_EQ(keys_of(cost["properties"]["weights"]["properties"]), table_keys(&ObjectiveDefinition::weight_key));
  const std::set<std::string> waypoint = keys_of(root["properties"]["waypoints"]["items"]["properties"]);
  for (const std::string& key : table_keys(&ObjectiveDefinition::waypoint_key)) EXPECT_TRUE(waypoint.count(key)) << key;
  // A point of the Pareto front: its grasp, its total and every objective's value.
  const YAML::Node point = root["properties"]["pareto"]["properties"]["front"]["items"];
  std::set<std::string> point_keys = table_keys(&ObjectiveDefinition::value_key);
  point_keys.insert("grasp");
  point_keys.insert("total");
  EXPECT_EQ(keys_of(point["properties"]), point_keys);
  EXPECT_EQ(strings_of(point["required"]), point_keys);
}

TEST(Objectives, WeightsFromNamesOrAhpInTableOrder) {
  parse::ObjectiveSettings named;
  named.named_weights = {{"manipulability", 0.3}, {"joint_motion", 0.5}, {"deformation", 0.2}};
  const ObjectiveVector w = weights_of(named);
  EXPECT_EQ(w[Objective::joint_motion], 0.5);
  EXPECT_EQ(w[Objective::deformation], 0.2);
  EXPECT_EQ(w[Objective::manipulability], 0.3);
  parse::ObjectiveSettings unknown = named;
  unknown.named_weights.emplace_back("speed", 1.0);
  EXPECT_THROW((void)weights_of(unknown), std::invalid_argument);
  parse::ObjectiveSettings missing = named;
  missing.named_weights.pop_back();
  EXPECT_THROW((void)weights_of(missing), std::invalid_argument);

  parse::ObjectiveSettings ahp;
  ahp.ahp = Eigen::MatrixXd::Identity(3, 3);
  ahp.ahp_weights = {0.1, 0.7, 0.2};
  EXPECT_EQ(weights_of(ahp), (ObjectiveVector{{0.1, 0.7, 0.2}}));
  ahp.ahp_weights.push_back(0.0);
  EXPECT_THROW((void)weights_of(ahp), std::invalid_argument);
}

TEST(Objectives, TermsAreThePapersFormulas) {
  const kinematics::Joints a{0, 1, 2, 3, 4, 5}, b{1, 1, 0, 3, 4, 2};
  EXPECT_EQ(joint_motion_term({a, b}), 1.0 + 4.0 + 9.0);
  // α = 1/‖J_vᵀ u‖: with J_v = diag(2, 4, 8) in the first three columns, u = ŷ gives 1/4.
  kinematics::Jacobian j = kinematics::Jacobian::Zero();
  j(0, 0) = 2;
  j(1, 1) = 4;
  j(2, 2) = 8;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), none = Eigen::Vector3d::Zero();
  EXPECT_EQ(force_manipulability_term({a, j, y}), 0.25);
  EXPECT_EQ(force_manipulability_term({a, j, none}), 0.0);  // no travel, no direction
  EXPECT_TRUE(std::isinf(force_manipulability_term({a, kinematics::Jacobian::Zero(), y})));
  const std::array<double, 3> max_mm{0.5, 0.25, 0.125};
  const PositionInput position{max_mm, 0.375};
  EXPECT_EQ(position_term(Objective::deformation, position, 0), 0.5);
  EXPECT_EQ(position_total(Objective::deformation, position), 0.375);

  const ObjectiveVector w{{0.5, 0.25, 2.0}};
  EXPECT_EQ(edge_cost(w, {a, b}), 0.5 * 14.0);
  EXPECT_EQ(vertex_cost(w, vertex_terms({a, j, y})), 2.0 * 0.25);
  EXPECT_EQ(position_cost(w, position), 0.25 * 0.375);
}

}  // namespace
}  // namespace pipegrasp::evaluate

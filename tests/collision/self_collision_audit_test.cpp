// The self-collision audit of every shipped robot file: how much of its joint space its own
// collision model leaves free. A model whose primitives overlap at the joints, or a pair that
// should have been disabled, shows as a robot that collides with itself across its range.

#include "collision_fixture.hpp"

#include <iomanip>
#include <iostream>
#include <map>
#include <random>

namespace pipegrasp::collision::test {
namespace {

constexpr int kAuditConfigurations = 10000;
constexpr double kRequiredFreeShare = 0.60;

std::vector<fs::path> shipped_robot_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(source_jobs() / "robots")) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A cell with nothing near the robot: only the robot's own bodies can meet.
Cell empty_cell(const TempDir& dir) {
  return Cell::load(dir.write("empty.yaml", R"(id: empty
robot_mount: {position_mm: [0, 0, 0], rpy_deg: [0, 0, 0]}
fixture: [far_marker]
obstacles:
  - {name: far_marker, sphere: {radius_mm: 10}, pose: {position_mm: [100000, 0, 0], rpy_deg: [0, 0, 0]}}
)"),
                    dir.path());
}

class SelfCollisionAudit : public ::testing::TestWithParam<fs::path> {};

TEST_P(SelfCollisionAudit, MostOfTheJointSpaceIsFreeAndEveryDisabledPairHasAReason) {
  TempDir dir("-" + GetParam().stem().string());
  const Cell cell = empty_cell(dir);
  kinematics::RobotLoadOptions options;
  options.allowed_root = source_jobs();
  const kinematics::Robot robot = kinematics::Robot::load(GetParam(), options);

  EXPECT_TRUE(robot.self_collision_disabled().has_value())
      << GetParam() << " lists no self_collision.disabled pairs: each pair left out must be named with its reason";
  for (const auto& pair : robot.self_collision_disabled().value_or(std::vector<kinematics::Robot::DisabledPair>{})) {
    EXPECT_GE(pair.reason.size(), 10u) << pair.first << " / " << pair.second << ": a reason, not a placeholder";
  }

  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {100, 0, 0}});
  const CollisionModel model(robot, cell, pipe, CollisionSettings{});
  CollisionWorkspace workspace(model);
  workspace.detach_pipe();

  Contact contact;
  EXPECT_TRUE(workspace.configuration_free(robot.zero_configuration(), Phase::carrying, &contact))
      << "the zero configuration collides: " << model.describe(contact);

  std::mt19937_64 rng(20261217);
  std::map<std::string, int> failing_pairs;
  int free_count = 0;
  for (int s = 0; s < kAuditConfigurations; ++s) {
    kinematics::Joints q = robot.zero_configuration();
    for (std::size_t i = 0; i < robot.joint_count(); ++i) {
      const auto& limit = robot.joints()[i].limit;
      q[i] = std::uniform_real_distribution<double>(limit.lower, limit.upper)(rng);
    }
    if (workspace.configuration_free(q, Phase::carrying, &contact)) {
      ++free_count;
    } else {
      const std::string described = model.describe(contact);
      ++failing_pairs[described.substr(0, described.find(" ("))];
    }
  }
  const double free_share = static_cast<double>(free_count) / kAuditConfigurations;
  std::cout << robot.name() << ": " << std::fixed << std::setprecision(1) << 100 * free_share
            << "% of " << kAuditConfigurations << " random in-limit configurations free of self-collision at "
            << 1000 * CollisionSettings{}.safety_distance_m << " mm\n";
  std::vector<std::pair<int, std::string>> ranked;
  for (const auto& [pair, count] : failing_pairs) ranked.emplace_back(count, pair);
  std::sort(ranked.rbegin(), ranked.rend());
  for (std::size_t k = 0; k < std::min<std::size_t>(ranked.size(), 5); ++k) {
    std::cout << "  first failing pair " << ranked[k].second << ": " << ranked[k].first << "\n";
  }
  EXPECT_GE(free_share, kRequiredFreeShare) << robot.name();
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, SelfCollisionAudit, ::testing::ValuesIn(shipped_robot_files()),
                         [](const auto& param_info) {
                           std::string name = param_info.param.stem().string();
                           std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return name;
                         });

// The ABB file's list is the rule robot files had before they listed pairs, and a list is the
// whole rule: a pair it leaves out is checked, adjacent or not.
TEST(SelfCollisionList, IsTheWholeRuleAndTheAbbsEqualsTheEarlierDefault) {
  TempDir dir("-list");
  const Cell cell = empty_cell(dir);
  const fs::path shipped = source_jobs() / "robots" / "abb_irb2400_10.yaml";
  std::ifstream in(shipped);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t list_begin = text.find("self_collision:\n");
  const std::size_t list_end = text.find("ik:\n", list_begin);
  ASSERT_NE(list_begin, std::string::npos);
  fs::copy_file(source_jobs() / "robots" / "urdf" / "abb_irb2400.urdf", dir.path() / "abb_irb2400.urdf");
  auto robot_file = [&](const std::string& name, std::string edited) {
    const std::string reference = "urdf: urdf/abb_irb2400.urdf";
    edited.replace(edited.find(reference), reference.size(), "urdf: abb_irb2400.urdf");
    return dir.write(name, edited);
  };
  std::string without_list = text;
  without_list.erase(list_begin, list_end - list_begin);
  std::string without_elbow = text;
  const std::string elbow_line = without_elbow.substr(without_elbow.find("    - {links: [link_2, link_3]"));
  without_elbow.erase(without_elbow.find("    - {links: [link_2, link_3]"), elbow_line.find('\n') + 1);

  kinematics::RobotLoadOptions options;
  options.allowed_root = dir.path();
  const frame::PipeFrame pipe = pipe_through({{0, 0, 0}, {100, 0, 0}});
  auto checked_pairs = [&](const fs::path& file) {
    const kinematics::Robot robot = kinematics::Robot::load(file, options);
    return CollisionModel(robot, cell, pipe, CollisionSettings{}).checked_pair_count();
  };
  const fs::path listed = robot_file("listed.yaml", text);
  const fs::path unlisted = robot_file("unlisted.yaml", without_list);
  const fs::path elbow_checked = robot_file("elbow.yaml", without_elbow);
  EXPECT_EQ(checked_pairs(listed), checked_pairs(unlisted));
  EXPECT_EQ(checked_pairs(elbow_checked), checked_pairs(listed) + 1);

  // The upper and lower arm meet at the elbow: checked, they collide at q = 0.
  const kinematics::Robot robot = kinematics::Robot::load(elbow_checked, options);
  const CollisionModel model(robot, cell, pipe, CollisionSettings{});
  CollisionWorkspace workspace(model);
  workspace.detach_pipe();
  Contact contact;
  EXPECT_FALSE(workspace.configuration_free(robot.zero_configuration(), Phase::carrying, &contact));
  EXPECT_EQ(model.describe(contact).substr(0, 16), "link_2 vs link_3");
}

}  // namespace
}  // namespace pipegrasp::collision::test

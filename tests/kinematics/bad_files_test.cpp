// Bad robot files are refused with an InputError (exit status 2 at the CLI) whose message says
// what is wrong and where.

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "kinematics/robot.hpp"
#include "test_support.hpp"

namespace pipegrasp::kinematics {
namespace {

struct BadFile {
  const char* file;
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.file; }

class BadRobotFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadRobotFile, IsRefusedWithAClearMessage) {
  const BadFile& bad = GetParam();
  try {
    Robot::load(test::data_path(bad.file));
    FAIL() << bad.file << " was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& part : bad.expected) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message: " << message << "\nlacks: " << part;
    }
    std::cout << "    " << message << '\n';
  }
}

INSTANTIATE_TEST_SUITE_P(
    kinematics, BadRobotFile,
    ::testing::Values(
        BadFile{"missing_urdf.yaml",
                {"missing_urdf.yaml:", "urdf", "not found", "does_not_exist.urdf"}},
        BadFile{"malformed_urdf.yaml", {"urdf", "malformed", "malformed.urdf"}},
        BadFile{"unknown_tip_link.yaml", {"tip_link", "no link 'tool9'", "link_6"}},
        BadFile{"unknown_base_link.yaml", {"base_link", "no link 'base'"}},
        BadFile{"not_serial.yaml", {"tip_link", "not below base link 'link_3'", "serial chain"}},
        BadFile{"prismatic_joint.yaml", {"prismatic.urdf:", "joint_4", "prismatic"}},
        BadFile{"short_chain.yaml", {"tip_link", "4 moving joints", "6-axis"}},
        BadFile{"opw_mismatch.yaml",
                {"ik", "disagrees with the URDF chain", "joint_5", "TCP differs"}},
        BadFile{"sign_mismatch.yaml",
                {"ik.joint_signs[3]", "disagrees", "joint 'joint_4' (4th joint): its direction is reversed: "
                 "joint_signs[3] should be 1"}},
        BadFile{"offset_mismatch.yaml",
                {"ik.joint_offsets_deg[2]", "disagrees", "joint 'joint_3' (3rd joint): its zero differs: "
                 "joint_offsets_deg[2] should be -90, not 0"}},
        BadFile{"negative_range.yaml", {"negative_range.urdf:", "joint_3", "negative range"}},
        BadFile{"urdf_outside_root.yaml", {"urdf", "leaves the allowed directory"}},
        BadFile{"bad_schema.yaml", {"bad_schema.yaml:", "gripper.collision[0]"}},
        BadFile{"unknown_disabled_pair.yaml",
                {"unknown_disabled_pair.yaml:", "self_collision.disabled[1].links[1]", "'link_9'",
                 "neither a link of the chain", "gripper part"}},
        BadFile{"disabled_pair_without_reason.yaml",
                {"disabled_pair_without_reason.yaml:", "self_collision.disabled[0]", "reason"}},
        BadFile{"disabled_pair_with_itself.yaml",
                {"self_collision.disabled[0].links[1]", "two different bodies"}}),
    [](const ::testing::TestParamInfo<BadFile>& param_info) {
      std::string name = param_info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(kinematics, MissingRobotFileIsAnInputError) {
  EXPECT_THROW(Robot::load(test::data_path("no_such_robot.yaml")), InputError);
}

}  // namespace
}  // namespace pipegrasp::kinematics

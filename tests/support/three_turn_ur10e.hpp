#pragma once
// The shipped UR10e with every joint's range widened to ±3π less a little: 3⁶ = 729 turn
// variants a branch, more than kinematics::IkSolutions holds, so that solve_ik truncates its
// lists. Written next to the test binaries' scratch files, loaded like a shipped robot.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "kinematics/robot.hpp"

namespace pipegrasp::test {

inline kinematics::Robot ur10e_with_three_turns(kinematics::RobotLoadOptions options = {}) {
  const std::filesystem::path shipped = std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "robots";
  const std::filesystem::path dir = std::filesystem::path(PIPEGRASP_BINARY_DIR) / "test-scratch" / "three-turn-ur10e";
  std::filesystem::create_directories(dir / "urdf");
  auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::ofstream(dir / "urdf" / "ur10e.urdf")
      << std::regex_replace(read(shipped / "urdf" / "ur10e.urdf"), std::regex(R"(lower="[-0-9.]+" upper="[0-9.]+")"),
                            R"(lower="-9.42" upper="9.42")");
  std::ofstream(dir / "ur10e.yaml") << read(shipped / "ur10e.yaml");
  options.allowed_root = dir;
  return kinematics::Robot::load(dir / "ur10e.yaml", options);
}

}  // namespace pipegrasp::test

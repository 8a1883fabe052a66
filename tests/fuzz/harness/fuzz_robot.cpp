// libFuzzer: the robot loader on arbitrary bytes (the robot file; its URDF is a shipped one,
// or whatever file of the scratch tree the input names). Bad input must end in an InputError.
#include <cstddef>
#include <cstdint>

#include "core/input_error.hpp"
#include "kinematics/robot.hpp"
#include "scratch_tree.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = pipegrasp::fuzz::scratch_jobs() / "robots" / "fuzzed.yaml";
  pipegrasp::fuzz::write_input(file, data, size);
  pipegrasp::kinematics::RobotLoadOptions options;
  options.allowed_root = pipegrasp::fuzz::scratch_jobs();
  try {
    (void)pipegrasp::kinematics::Robot::load(file, options);
  } catch (const pipegrasp::InputError&) {
  }
  return 0;
}

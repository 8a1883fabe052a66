#pragma once
// Running the pipegrasp binary in a scratch directory, for the command-line tests.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pipegrasp::cli_test {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Copies the shipped robots and cells into `jobs` (references resolve inside that tree).
inline void copy_robots_and_cells(const fs::path& jobs) {
  const fs::path source = fs::path(PIPEGRASP_SOURCE_DIR) / "jobs";
  fs::create_directories(jobs);
  for (const char* dir : {"robots", "cells"}) fs::copy(source / dir, jobs / dir, fs::copy_options::recursive);
}

/// The shipped Pipe1 order on a 25 mm × 15° grid with `iterations` BA iterations: fast enough
/// for end-to-end runs.
inline std::string coarse_pipe1_order(int iterations = 4) {
  std::string order = read_file(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml");
  order.replace(order.find("grid: {len_step_mm: 1, phi_step_deg: 1}"), 39, "grid: {len_step_mm: 25, phi_step_deg: 15}");
  order.replace(order.find("optimiser: {algorithm: bees, strategy: str3, seed: 1}"), 53,
                "optimiser: {algorithm: bees, strategy: str3, seed: 1, max_iterations: " +
                    std::to_string(iterations) + "}");
  return order;
}

/// `seconds` times PIPEGRASP_TEST_TIME_SCALE when that is set to a number above 1:
/// scripts/sanitize.sh sets it, since code under sanitizers runs several times slower. The
/// timeouts only keep a hang from stalling the suite; no test measures speed.
inline int scaled_timeout(int seconds) {
  const char* scale = std::getenv("PIPEGRASP_TEST_TIME_SCALE");
  const double factor = scale ? std::atof(scale) : 1.0;
  return factor > 1.0 ? static_cast<int>(seconds * factor) : seconds;
}

/// Runs `pipegrasp ARGS` in `dir` under `timeout`, stdout and stderr to dir/stdout.txt and
/// dir/stderr.txt. Returns the exit status (-1 when killed).
inline int run_pipegrasp(const fs::path& dir, const std::string& args, int timeout_s) {
  const std::string command = "cd '" + dir.string() + "' && timeout " + std::to_string(scaled_timeout(timeout_s)) + " '" +
                              PIPEGRASP_BINARY_DIR + "/pipegrasp' " + args + " >'" +
                              (dir / "stdout.txt").string() + "' 2>'" + (dir / "stderr.txt").string() + "'";
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace pipegrasp::cli_test

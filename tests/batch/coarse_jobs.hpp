#pragma once
// What the batch and cache tests share: a scratch jobs/ tree holding the
// shipped robots and cells and a coarse Pipe1 order (25 mm × 15° grid, 3 BA iterations) whose
// references work from one directory below jobs/.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace pipegrasp::batch_test {

namespace fs = std::filesystem;

using cli_test::read_file;

inline void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

/// Copies the shipped robots and cells into `jobs` and returns the coarse Pipe1 order's text.
inline std::string coarse_jobs(const fs::path& jobs) {
  cli_test::copy_robots_and_cells(jobs);
  std::string order = read_file(fs::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml");
  replace_once(order, "robot: robots/", "robot: ../robots/");
  replace_once(order, "cell: cells/", "cell: ../cells/");
  replace_once(order, "grid: {len_step_mm: 1, phi_step_deg: 1}", "grid: {len_step_mm: 25, phi_step_deg: 15}");
  replace_once(order, "optimiser: {algorithm: bees, strategy: str3, seed: 1}",
               "optimiser: {algorithm: bees, strategy: str3, seed: 1, max_iterations: 3}");
  return order;
}

// Drops the fields that may differ between equivalent runs: timings and how much came from the
// cache or an earlier run.
inline nlohmann::json without_volatile(nlohmann::json doc) {
  if (doc.is_object()) {
    for (const char* key : {"seconds", "cache_hits", "bounded", "skipped"}) doc.erase(key);
    if (doc.contains("counts")) doc["counts"].erase("skipped");
    for (auto& [key, value] : doc.items()) value = without_volatile(value);
  } else if (doc.is_array()) {
    for (auto& value : doc) value = without_volatile(value);
  }
  return doc;
}

}  // namespace pipegrasp::batch_test

#pragma once
// A jobs/ tree of this process for the harnesses whose loader reads a file: the shipped robots
// (with their URDFs) and cells copied under the temporary directory, removed at exit.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace pipegrasp::fuzz {

inline const std::filesystem::path& scratch_jobs() {
  static const std::filesystem::path jobs = [] {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("pipegrasp-fuzz-" + std::to_string(::getpid()));
    const fs::path source = fs::path(PIPEGRASP_SOURCE_DIR) / "jobs";
    fs::remove_all(dir);
    fs::create_directories(dir / "jobs");
    for (const char* sub : {"robots", "cells"}) fs::copy(source / sub, dir / "jobs" / sub, fs::copy_options::recursive);
    static const fs::path remove_at_exit = dir;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(remove_at_exit, ec);
    });
    return fs::canonical(dir / "jobs");
  }();
  return jobs;
}

/// Writes `size` bytes at `data` to `file`, replacing it.
inline void write_input(const std::filesystem::path& file, const unsigned char* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace pipegrasp::fuzz

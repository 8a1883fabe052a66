#pragma once
// Shared by the cache tests and the writer helper: deterministic records (value = f(key), so a
// reader can check any record it finds is intact) and scratch directories.

#include <cstdint>
#include <filesystem>
#include <string>

#include "cache/content_hash.hpp"
#include "cache/memo_store.hpp"

namespace pipegrasp::cache::testing {

/// Context key number `n` of the tests.
inline std::string test_context(int n) {
  return ContentHasher().add_label("test context").add_int(n).hex_digest();
}

/// The value stored under a key: the key spelled out, then hash-derived filler to 150–249
/// bytes, so a record copied to the wrong key or cut short is caught.
inline std::string test_value(RecordKind kind, const std::string& context, std::int64_t index) {
  std::string value =
      std::string(to_string(kind)) + "/" + context + "/" + std::to_string(index) + "|";
  const std::size_t length = 150 + static_cast<std::size_t>(index % 100);
  ContentHasher filler;
  filler.add_string(value);
  while (value.size() < length) {
    const std::string block = filler.hex_digest();
    value += block;
    filler.add_string(block);
  }
  value.resize(length);
  return value;
}

#ifdef PIPEGRASP_BINARY_DIR
/// An empty directory for one test, under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(PIPEGRASP_BINARY_DIR) / "test-scratch" / "cache" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}
#endif

}  // namespace pipegrasp::cache::testing

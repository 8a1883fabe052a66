// libFuzzer: the cell loader on arbitrary bytes; mesh references resolve in the scratch tree.
// Bad input must end in an InputError.
#include <cstddef>
#include <cstdint>

#include "collision/cell.hpp"
#include "core/input_error.hpp"
#include "scratch_tree.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = pipegrasp::fuzz::scratch_jobs() / "cells" / "fuzzed.yaml";
  pipegrasp::fuzz::write_input(file, data, size);
  try {
    (void)pipegrasp::collision::Cell::load(file, pipegrasp::fuzz::scratch_jobs());
  } catch (const pipegrasp::InputError&) {
  }
  return 0;
}

// libFuzzer: the order loader on arbitrary bytes, as `pipegrasp validate` reads an order file.
// Bad input must end in an InputError; anything else (a crash, a hang, another exception, a
// sanitizer report) is a finding. References resolve in the shipped jobs/ tree, read only.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/document.hpp"
#include "core/safe_path.hpp"
#include "parse/order.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path jobs = std::filesystem::canonical(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs");
  // Never read: it only places the document in jobs/ for its references.
  static const std::string name = (jobs / "fuzzed-order.yaml").string();
  try {
    const pipegrasp::Document doc =
        pipegrasp::Document::parse(std::string(reinterpret_cast<const char*>(data), size), name, "order");
    (void)pipegrasp::parse::read_order(doc, jobs);
  } catch (const pipegrasp::InputError&) {
  }
  return 0;
}

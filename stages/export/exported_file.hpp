#pragma once
// One file of an exported program or page.

#include <string>

namespace pipegrasp::exporter {

/// `name` is a bare file name (no directory); the caller writes `contents` (UTF-8 text, '\n'
/// line ends, ending in '\n') atomically where it wants.
struct ExportedFile {
  std::string name;
  std::string contents;
};

}  // namespace pipegrasp::exporter

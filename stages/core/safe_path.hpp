#pragma once
// Files named inside input files (a robot, a cell, a mesh) are resolved relative to the file
// that names them and must stay inside an allowed directory tree: an order can never make
// pipegrasp read `../../etc/passwd`.

#include <filesystem>

#include "core/document.hpp"

namespace pipegrasp {

/// The directory tree that references from `file` may point into: `explicit_root` when it is
/// non-empty, otherwise the nearest ancestor directory of `file` named `jobs`, otherwise the
/// file's own directory. Returned canonical.
std::filesystem::path allowed_root_for(const std::filesystem::path& file,
                                       const std::filesystem::path& explicit_root = {});

/// Resolves the path in string field `reference` relative to the directory of the document
/// that holds it. Throws InputError at the field when the target does not exist, is not a
/// regular file, or lies outside `allowed_root` after symbolic links are followed.
std::filesystem::path resolve_reference(const Field& reference,
                                        const std::filesystem::path& allowed_root);

}  // namespace pipegrasp

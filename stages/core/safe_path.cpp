#include "core/safe_path.hpp"

namespace pipegrasp {
namespace fs = std::filesystem;

fs::path allowed_root_for(const fs::path& file, const fs::path& explicit_root) {
  std::error_code ec;
  if (!explicit_root.empty()) {
    fs::path root = fs::canonical(explicit_root, ec);
    if (ec || !fs::is_directory(root)) {
      throw InputError({explicit_root.string()}, "", "allowed root is not an existing directory");
    }
    return root;
  }
  const fs::path dir = fs::weakly_canonical(fs::absolute(file)).parent_path();
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    if (p.filename() == "jobs") return p;
    if (p == p.root_path()) break;
  }
  return dir;
}

fs::path resolve_reference(const Field& reference, const fs::path& allowed_root) {
  const std::string text = reference.as_string();
  const fs::path base = fs::absolute(fs::path(reference.document().file())).parent_path();
  const fs::path target = fs::path(text).is_absolute() ? fs::path(text) : base / text;
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(target, ec);
  if (ec) reference.fail("cannot resolve path '" + text + "': " + ec.message());
  const fs::path relative = resolved.lexically_relative(allowed_root);
  if (relative.empty() || *relative.begin() == "..") {
    reference.fail("path '" + text + "' leaves the allowed directory " + allowed_root.string() +
                   " (give --root to allow another tree)");
  }
  if (!fs::exists(resolved, ec)) reference.fail("file not found: '" + text + "'");
  if (!fs::is_regular_file(resolved, ec)) reference.fail("not a regular file: '" + text + "'");
  return resolved;
}

}  // namespace pipegrasp

#pragma once
// Input documents: a YAML file read with hard limits, checked against its JSON Schema in
// schemas/ (the single source of truth for every file format), and completed with the
// schema's defaults. Stages read a Document through Field, which carries the field path and
// the file position so that any later semantic error names both.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "core/input_error.hpp"

namespace pipegrasp {

/// Limits applied while reading any input file; inputs beyond them are refused as bad input.
struct ReadLimits {
  std::size_t max_bytes = 16u << 20;      ///< file size
  int max_depth = 64;                     ///< nesting of mappings and sequences
  std::size_t max_nodes = 4'000'000;      ///< YAML nodes visited, aliases expanded
};

/// A parsed, schema-valid YAML document. Immutable once loaded.
class Document {
 public:
  /// Reads `file`, validates it against the embedded schema `schema_name` (e.g. "order") and
  /// fills in defaults. Throws InputError naming the file, field and expectation on any
  /// problem. Problems with the file as a whole are InputError::Scope::file at `FILE:1:1:
  /// (file)`: missing, unreadable, a directory or other non-regular file (never opened in a way
  /// that could block), larger than `limits.max_bytes`, not UTF-8, empty, only comments, not
  /// exactly one YAML document, a document that is not a mapping. YAML syntax errors are
  /// Scope::syntax at their position and the nearest field. Everything else (schema, limits on
  /// values and nesting, a key given twice in one mapping, reported at the second, a control
  /// character other than tab and line feed in any scalar) is Scope::value at the value.
  /// Never hangs: every pass is bounded by `limits` and the file's size.
  static Document load(const std::filesystem::path& file, std::string_view schema_name,
                       const ReadLimits& limits = {});
  /// Same from text in memory; `display_name` stands in for the file name in messages.
  static Document parse(std::string text, std::string display_name, std::string_view schema_name,
                        const ReadLimits& limits = {});
  /// Parses without schema validation or defaults (for tools that check schemas themselves):
  /// every check of load() but the schema's, and the root may be any value but null.
  static Document parse_unchecked(std::string text, std::string display_name,
                                  const ReadLimits& limits = {});

  const std::string& file() const noexcept { return file_; }
  const YAML::Node& root() const noexcept { return root_; }
  /// 1-based position of `node` in the file, or of the nearest located ancestor if the node
  /// was inserted as a default.
  SourceLocation location_of(const YAML::Node& node, const SourceLocation& fallback = {}) const;

 private:
  Document(std::string file, YAML::Node root) : file_(std::move(file)), root_(std::move(root)) {}
  std::string file_;
  YAML::Node root_;
};

/// Kind of a YAML scalar under the YAML 1.2 core schema (the JSON data model).
enum class ScalarKind { null, boolean, integer, number, string };
ScalarKind scalar_kind(const YAML::Node& scalar);

/// A value inside a Document with its field path (`pipe.sections[3].od_mm`).
class Field {
 public:
  Field(const Document& doc, YAML::Node node, std::string path, SourceLocation fallback = {});

  const std::string& path() const noexcept { return path_; }
  const YAML::Node& node() const noexcept { return node_; }
  const Document& document() const noexcept { return *doc_; }
  SourceLocation location() const;
  bool has(std::string_view key) const;

  Field operator[](std::string_view key) const;  ///< child of a mapping (must exist)
  Field operator[](std::size_t index) const;     ///< element of a sequence
  std::size_t size() const;

  double as_double() const;  ///< a finite number
  long long as_int() const;
  bool as_bool() const;
  std::string as_string() const;

  /// Throws InputError at this field.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  const Document* doc_;
  YAML::Node node_;
  std::string path_;
  SourceLocation fallback_;
};

/// Root field of a document.
Field root_field(const Document& doc);

/// Checks `root` against the schema `schema_name`; throws InputError at the first violation.
void check_against_schema(const Field& root, std::string_view schema_name);

/// The document as JSON text under the same scalar resolution the validator uses (for
/// cross-checking the schemas with an independent validator). Throws InputError for values
/// JSON cannot hold (non-finite numbers, non-string keys).
std::string to_json_text(const Field& root);

}  // namespace pipegrasp

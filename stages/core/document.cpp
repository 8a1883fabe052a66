#include "core/document.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <streambuf>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/eventhandler.h>

#include <nlohmann/json.hpp>

#include "schemas/embedded_schemas.hpp"

namespace pipegrasp {
namespace {

// ---------------------------------------------------------------------------------------------
// Scalars under the YAML 1.2 core schema. yaml-cpp leaves plain scalars untyped, so the types
// JSON Schema speaks of are resolved here, once, for the validator and the typed readers alike.

const std::regex& int_pattern() {
  static const std::regex re(R"([-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)");
  return re;
}
const std::regex& float_pattern() {
  static const std::regex re(
      R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))");
  return re;
}

bool is_quoted_or_str(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "!" || tag == "tag:yaml.org,2002:str";
}

std::optional<double> scalar_number(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'o' || text[1] == 'x')) {
    unsigned long long value = 0;
    const int base = text[1] == 'o' ? 8 : 16;
    auto [ptr, ec] = std::from_chars(text.data() + 2, text.data() + text.size(), value, base);
    if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
    return static_cast<double>(value);
  }
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".nan") return std::nan("");
  if (lower == ".inf" || lower == "+.inf") return HUGE_VAL;
  if (lower == "-.inf") return -HUGE_VAL;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

const char* kind_name(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::null: return "null";
    case ScalarKind::boolean: return "a boolean";
    case ScalarKind::integer: return "an integer";
    case ScalarKind::number: return "a number";
    case ScalarKind::string: return "a string";
  }
  return "?";
}

std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: return "nothing (null)";
    case YAML::NodeType::Scalar: break;
  }
  const ScalarKind kind = scalar_kind(node);
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(kind_name(kind)) + " '" + text + "'";
}

// ---------------------------------------------------------------------------------------------
// Reading the bytes: limits, emptiness, binary data, then YAML syntax.

std::size_t first_invalid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    int extra = 0;
    if ((c & 0xE0) == 0xC0 && c >= 0xC2) extra = 1;
    else if ((c & 0xF0) == 0xE0) extra = 2;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4) extra = 3;
    else return i;
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= text.size()) return i;
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return i;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return std::string_view::npos;
}

bool only_comments_and_space(std::string_view text) {
  bool in_comment = false;
  for (char c : text) {
    if (c == '\n') in_comment = false;
    else if (in_comment) continue;
    else if (c == '#') in_comment = true;
    else if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

bool only_space(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

// Where a control character sits in a scalar: C0 other than tab and line feed, DEL, and the C1
// controls U+0080..U+009F. None has a use in a pipegrasp document, and some change what the
// program reads (a NUL ends a file name for the operating system) or what a message shows.
std::size_t first_control_character(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7F) return i;
    if (c == 0xC2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) < 0xA0) return i;
  }
  return std::string_view::npos;
}

std::string code_point_name(std::string_view text, std::size_t at) {
  unsigned value = static_cast<unsigned char>(text[at]);
  if (value == 0xC2) value = static_cast<unsigned char>(text[at + 1]);
  char name[16];
  std::snprintf(name, sizeof name, "U+%04X", value);
  return name;
}

SourceLocation location_at(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return {file, 1, 1};
  return {file, mark.line + 1, mark.column + 1};
}

// A read-only stream over text held elsewhere (the parser reads a document of up to
// ReadLimits::max_bytes; a copy would double that).
class TextBuffer : public std::streambuf {
 public:
  explicit TextBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());  // never written: get area only
    setg(begin, begin, begin + text.size());
  }
};

// ---------------------------------------------------------------------------------------------
// The guard: one pass over yaml-cpp's parser events before any node is built.
//
// yaml-cpp 0.7.0's YAML::LoadAll never returns on a document that starts with a token no node
// can start with (a lone ',', ']' or '}'): every Parser::HandleNextDocument reports another
// empty document without consuming the token, and LoadAll collects them until memory runs out.
// The guard counts the documents itself and stops at the first one that consumed nothing (a
// syntax error at that token). While the events stream it also applies the read limits
// (values and nesting, aliases unexpanded; check_shape bounds the expansion later), refuses a
// key given twice in one mapping at its second occurrence (yaml-cpp would keep both and answer
// lookups with the first, PyYAML with the last) and control characters in scalars, and keeps
// the field path of the event at hand, so that a syntax error names the nearest field.

class Guard final : public YAML::EventHandler {
 public:
  Guard(const std::string& file, const ReadLimits& limits) : file_(file), limits_(limits) {}

  std::size_t documents() const noexcept { return starts_.size(); }
  const YAML::Mark& document_start(std::size_t i) const { return starts_[i]; }
  bool root_is_null() const noexcept { return root_null_; }
  const YAML::Mark& last_mark() const noexcept { return last_; }

  /// Field path of the node the parser is in (the mapping itself while it reads a key).
  std::string path() const {
    std::string text;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Frame& frame = stack_[i];
      if (frame.map) {
        if (frame.expecting_key) {
          if (i + 1 == stack_.size()) break;
          text += text.empty() ? "?" : ".?";  // inside a key that is itself a collection
        } else {
          text += text.empty() ? frame.key : "." + frame.key;
        }
      } else {
        text += "[" + std::to_string(frame.index) + "]";
      }
    }
    return text;
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    starts_.push_back(mark);
    stack_.clear();
    root_null_ = false;
    last_ = mark;
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    begin_node(mark);
    if (stack_.empty()) root_null_ = true;
    if (is_key()) key_of_other_kind();
    end_node();
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    begin_node(mark);
    if (is_key()) {
      const auto scalar = scalar_anchors_.find(anchor);
      if (scalar != scalar_anchors_.end()) key(scalar->second, mark);
      else key_of_other_kind();
    }
    end_node();
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    begin_node(mark);
    if (const std::size_t at = first_control_character(value); at != std::string_view::npos) {
      std::string before = value.substr(0, at);
      if (before.size() > 40) before = "..." + before.substr(before.size() - 37);
      throw InputError(location_at(file_, mark), is_key() ? path_with_key(value) : path(),
                       "expected text without control characters, got " + code_point_name(value, at) +
                           (before.empty() ? std::string(" at the start") : " after '" + before + "'"));
    }
    if (anchor != YAML::NullAnchor) scalar_anchors_[anchor] = value;
    if (is_key()) key(value, mark);
    end_node();
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    begin_node(mark);
    if (is_key()) key_of_other_kind();
    stack_.push_back(Frame{});
  }
  void OnSequenceEnd() override {
    stack_.pop_back();
    end_node();
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    begin_node(mark);
    if (is_key()) key_of_other_kind();
    Frame frame;
    frame.map = true;
    stack_.push_back(std::move(frame));
  }
  void OnMapEnd() override {
    stack_.pop_back();
    end_node();
  }

 private:
  struct Frame {
    bool map = false;
    bool expecting_key = true;  ///< mapping: the next node is a key
    std::string key;            ///< mapping: the key whose value is being read
    std::size_t index = 0;      ///< sequence: the index of the item being read
    std::unordered_map<std::string, YAML::Mark> keys;  ///< mapping: keys so far, first position
  };

  bool is_key() const { return !stack_.empty() && stack_.back().map && stack_.back().expecting_key; }

  std::string path_with_key(const std::string& key) const {
    const std::string parent = path();
    return parent.empty() ? key : parent + "." + key;
  }

  void begin_node(const YAML::Mark& mark) {
    last_ = mark;
    if (++values_ > limits_.max_nodes) {
      throw InputError(location_at(file_, mark), path(),
                       "document too large: more than " + std::to_string(limits_.max_nodes) + " values");
    }
    if (static_cast<int>(stack_.size()) + 1 > limits_.max_depth) {
      throw InputError(location_at(file_, mark), path(),
                       "nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
  }

  void end_node() {
    if (stack_.empty()) return;
    Frame& frame = stack_.back();
    if (frame.map) frame.expecting_key = !frame.expecting_key;
    else ++frame.index;
  }

  void key(const std::string& text, const YAML::Mark& mark) {
    Frame& frame = stack_.back();
    const auto [first, inserted] = frame.keys.emplace(text, mark);
    if (!inserted) {
      throw InputError(location_at(file_, mark), path_with_key(text),
                       "duplicate key '" + text + "': it is already given at line " +
                           std::to_string(first->second.line + 1) + ", column " +
                           std::to_string(first->second.column + 1) +
                           "; a key may appear only once in a mapping");
    }
    frame.key = text;
  }

  // A key that is not text (null, a list, a mapping): check_shape refuses it with its position.
  void key_of_other_kind() { stack_.back().key = "?"; }

  const std::string& file_;
  const ReadLimits& limits_;
  std::vector<Frame> stack_;
  std::vector<YAML::Mark> starts_;
  std::unordered_map<YAML::anchor_t, std::string> scalar_anchors_;
  std::size_t values_ = 0;
  bool root_null_ = false;
  YAML::Mark last_;
};

// Runs the guard over `text`; throws InputError for anything that is not exactly one document
// within the limits, without duplicate keys or control characters.
void guard_document(const std::string& text, const std::string& file, const ReadLimits& limits) {
  TextBuffer buffer(text);
  std::istream stream(&buffer);
  YAML::Parser parser(stream);
  Guard guard(file, limits);
  try {
    while (parser.HandleNextDocument(guard)) {
      const std::size_t n = guard.documents();
      if (n >= 2 && guard.document_start(n - 1).pos == guard.document_start(n - 2).pos) {
        // The last document consumed nothing: the token at its start begins no node.
        const YAML::Mark& at = guard.document_start(n - 1);
        const auto pos = static_cast<std::size_t>(std::max(0, at.pos));
        const std::string token = pos < text.size() ? text.substr(pos, 1) : std::string();
        throw InputError(location_at(file, at), guard.path(),
                         "YAML syntax error: unexpected '" + token + "' where a value was expected",
                         InputError::Scope::syntax);
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(location_at(file, e.mark.is_null() ? guard.last_mark() : e.mark), guard.path(),
                     "YAML syntax error: " + e.msg, InputError::Scope::syntax);
  }
  if (guard.documents() > 1) {
    throw InputError::about_file(file, "expected one YAML document, found " + std::to_string(guard.documents()) +
                                           " (the second starts at line " +
                                           std::to_string(guard.document_start(1).line + 1) + ")");
  }
  if (guard.documents() == 0 || guard.root_is_null()) {
    throw InputError::about_file(file, "empty document: expected a YAML mapping");
  }
}

// Guards the recursive passes below against alias bombs and pathological nesting.
struct WalkBudget {
  const ReadLimits& limits;
  std::size_t nodes = 0;
};

void check_shape(const Document& doc, const YAML::Node& node, int depth, WalkBudget& budget,
                 const std::string& path) {
  if (++budget.nodes > budget.limits.max_nodes) {
    throw InputError(doc.location_of(node), path,
                     "document too large: more than " + std::to_string(budget.limits.max_nodes) +
                         " values (aliases expanded)");
  }
  if (depth > budget.limits.max_depth) {
    throw InputError(doc.location_of(node), path,
                     "nested deeper than " + std::to_string(budget.limits.max_depth) + " levels");
  }
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw InputError(doc.location_of(kv.first), path, "expected a plain text key");
      }
      check_shape(doc, kv.second, depth + 1, budget, path.empty() ? kv.first.Scalar()
                                                                  : path + "." + kv.first.Scalar());
    }
  } else if (node.IsSequence()) {
    std::size_t index = 0;
    for (const auto& item : node) {
      check_shape(doc, item, depth + 1, budget, path + "[" + std::to_string(index++) + "]");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// JSON Schema (the subset of draft 2020-12 that schemas/ uses), compiled from the embedded
// schema texts. Unknown keywords are refused when a schema is compiled, so a schema can never
// say more than the loader enforces.

struct SchemaNode;
using SchemaPtr = std::shared_ptr<SchemaNode>;

struct SchemaNode {
  std::vector<std::string> types;  // empty: any
  std::map<std::string, SchemaPtr> properties;
  std::vector<std::string> property_order;
  std::vector<std::string> required;
  bool additional_allowed = true;
  SchemaPtr additional_schema;
  SchemaPtr items;
  std::optional<std::size_t> min_items, max_items, min_length, max_length, min_properties;
  std::optional<double> minimum, maximum, exclusive_minimum, exclusive_maximum;
  std::optional<std::regex> pattern;
  std::string pattern_text;
  std::vector<YAML::Node> enum_values;
  std::vector<SchemaPtr> one_of, any_of;
  std::string ref;       // resolved lazily: "file#/$defs/name"
  SchemaPtr ref_target;  // filled in by link()
  std::optional<YAML::Node> default_value;
  std::string description;
};

class SchemaLibrary {
 public:
  static SchemaLibrary& instance() {
    static SchemaLibrary library;
    return library;
  }

  SchemaPtr root(std::string_view name) {
    std::lock_guard lock(mutex_);
    return root_locked(std::string(name) + ".schema.yaml");
  }

 private:
  SchemaPtr root_locked(const std::string& file) {
    auto found = roots_.find(file);
    if (found != roots_.end()) return found->second;
    const std::string_view text = schemas::embedded_schema(file);
    if (text.empty()) throw std::logic_error("no embedded schema named " + file);
    YAML::Node yaml = YAML::Load(std::string(text));
    documents_[file] = yaml;
    SchemaPtr node = compile(yaml, file, "#");
    roots_[file] = node;
    link_pending();
    return node;
  }

  SchemaPtr compile(const YAML::Node& yaml, const std::string& file, const std::string& where) {
    auto node = std::make_shared<SchemaNode>();
    if (!yaml.IsMap()) throw std::logic_error(file + where + ": schema must be a mapping");
    for (const auto& kv : yaml) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& value = kv.second;
      const std::string at = where + "/" + key;
      if (key == "$schema" || key == "$id" || key == "title" || key == "$comment" ||
          key == "examples") {
      } else if (key == "description") {
        node->description = value.Scalar();
      } else if (key == "$defs") {
        for (const auto& def : value) compile(def.second, file, at + "/" + def.first.Scalar());
      } else if (key == "type") {
        if (value.IsSequence()) {
          for (const auto& t : value) node->types.push_back(t.Scalar());
        } else {
          node->types.push_back(value.Scalar());
        }
      } else if (key == "properties") {
        for (const auto& prop : value) {
          const std::string name = prop.first.Scalar();
          node->properties[name] = compile(prop.second, file, at + "/" + name);
          node->property_order.push_back(name);
        }
      } else if (key == "required") {
        for (const auto& r : value) node->required.push_back(r.Scalar());
      } else if (key == "additionalProperties") {
        if (value.IsMap()) node->additional_schema = compile(value, file, at);
        else node->additional_allowed = value.as<bool>();
      } else if (key == "items") {
        node->items = compile(value, file, at);
      } else if (key == "minItems") {
        node->min_items = value.as<std::size_t>();
      } else if (key == "maxItems") {
        node->max_items = value.as<std::size_t>();
      } else if (key == "minLength") {
        node->min_length = value.as<std::size_t>();
      } else if (key == "maxLength") {
        node->max_length = value.as<std::size_t>();
      } else if (key == "minProperties") {
        node->min_properties = value.as<std::size_t>();
      } else if (key == "minimum") {
        node->minimum = value.as<double>();
      } else if (key == "maximum") {
        node->maximum = value.as<double>();
      } else if (key == "exclusiveMinimum") {
        node->exclusive_minimum = value.as<double>();
      } else if (key == "exclusiveMaximum") {
        node->exclusive_maximum = value.as<double>();
      } else if (key == "pattern") {
        node->pattern_text = value.Scalar();
        node->pattern.emplace(node->pattern_text, std::regex::ECMAScript);
      } else if (key == "enum") {
        for (const auto& e : value) node->enum_values.push_back(e);
      } else if (key == "const") {
        node->enum_values.push_back(value);
      } else if (key == "oneOf" || key == "anyOf") {
        auto& list = key == "oneOf" ? node->one_of : node->any_of;
        std::size_t i = 0;
        for (const auto& branch : value) {
          list.push_back(compile(branch, file, at + "/" + std::to_string(i++)));
        }
      } else if (key == "$ref") {
        const std::string ref = value.Scalar();
        node->ref = ref.rfind('#', 0) == 0 ? file + ref : ref;
        pending_.push_back(node);
      } else if (key == "default") {
        node->default_value = YAML::Clone(value);
      } else {
        throw std::logic_error(file + at + ": schema keyword not supported by the loader");
      }
    }
    nodes_by_pointer_[file + where] = node;
    return node;
  }

  void link_pending() {
    while (!pending_.empty()) {
      SchemaPtr node = pending_.back();
      pending_.pop_back();
      const auto hash = node->ref.find('#');
      const std::string file = node->ref.substr(0, hash);
      if (!roots_.count(file)) root_locked(file);
      auto target = nodes_by_pointer_.find(node->ref);
      if (target == nodes_by_pointer_.end()) {
        throw std::logic_error("schema reference " + node->ref + " does not resolve");
      }
      node->ref_target = target->second;
    }
  }

  std::mutex mutex_;
  std::map<std::string, SchemaPtr> roots_;
  std::map<std::string, YAML::Node> documents_;
  std::map<std::string, SchemaPtr> nodes_by_pointer_;
  std::vector<SchemaPtr> pending_;
};

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_name(const std::string& unknown, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, unknown.size() / 3) + 1;
  for (const auto& name : names) {
    const std::size_t d = edit_distance(unknown, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

std::size_t utf8_length(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

bool scalar_equals(const YAML::Node& value, const YAML::Node& expected) {
  const ScalarKind a = scalar_kind(value);
  const ScalarKind b = scalar_kind(expected);
  const bool a_num = a == ScalarKind::integer || a == ScalarKind::number;
  const bool b_num = b == ScalarKind::integer || b == ScalarKind::number;
  if (a_num && b_num) return *scalar_number(value) == *scalar_number(expected);
  return a == b && value.Scalar() == expected.Scalar();
}

std::string list_of(const std::vector<YAML::Node>& values) {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) text += i + 1 == values.size() ? " or " : ", ";
    text += values[i].Scalar();
  }
  return text;
}

struct Violation {
  SourceLocation where;
  std::string path;
  std::string message;
  std::size_t depth;  // how far into the document the violation lies
};

class Validator {
 public:
  explicit Validator(const Document& doc) : doc_(doc) {}

  std::optional<Violation> check(const SchemaNode& schema, const Field& field,
                                 std::size_t depth) const {
    if (schema.ref_target) {
      if (auto v = check(*schema.ref_target, field, depth)) return v;
    }
    const YAML::Node& node = field.node();
    if (!schema.types.empty()) {
      if (auto v = check_type(schema, field, depth)) return v;
    }
    if (!schema.enum_values.empty()) {
      const bool ok = node.IsScalar() &&
                      std::any_of(schema.enum_values.begin(), schema.enum_values.end(),
                                  [&](const YAML::Node& e) { return scalar_equals(node, e); });
      if (!ok) return fail(field, depth, "expected " + list_of(schema.enum_values) +
                                             ", got " + describe_node(node));
    }
    if (node.IsScalar()) {
      if (auto v = check_scalar(schema, field, depth)) return v;
    } else if (node.IsSequence()) {
      if (auto v = check_sequence(schema, field, depth)) return v;
    } else if (node.IsMap()) {
      if (auto v = check_mapping(schema, field, depth)) return v;
    }
    if (!schema.one_of.empty()) {
      if (auto v = check_alternatives(schema.one_of, true, field, depth)) return v;
    }
    if (!schema.any_of.empty()) {
      if (auto v = check_alternatives(schema.any_of, false, field, depth)) return v;
    }
    return std::nullopt;
  }

 private:
  Violation fail(const Field& field, std::size_t depth, std::string message) const {
    return Violation{field.location(), field.path(), std::move(message), depth};
  }

  std::optional<Violation> check_type(const SchemaNode& schema, const Field& field,
                                      std::size_t depth) const {
    const YAML::Node& node = field.node();
    bool ok = false;
    for (const auto& type : schema.types) {
      if (type == "object") ok |= node.IsMap();
      else if (type == "array") ok |= node.IsSequence();
      else if (type == "null") ok |= node.IsNull() || (node.IsScalar() && scalar_kind(node) == ScalarKind::null);
      else if (node.IsScalar()) {
        const ScalarKind kind = scalar_kind(node);
        if (type == "string") ok |= kind == ScalarKind::string;
        else if (type == "boolean") ok |= kind == ScalarKind::boolean;
        else if (type == "number" || type == "integer") {
          if (kind == ScalarKind::integer || kind == ScalarKind::number) {
            const double value = *scalar_number(node);
            if (!std::isfinite(value)) {
              return fail(field, depth, "expected a finite number, got '" + node.Scalar() + "'");
            }
            ok |= type == "number" || value == std::floor(value);
          }
        }
      }
    }
    if (ok) return std::nullopt;
    std::string expected;
    for (std::size_t i = 0; i < schema.types.size(); ++i) {
      if (i) expected += " or ";
      const std::string& t = schema.types[i];
      expected += t == "object" ? "a mapping" : t == "array" ? "a list" : t == "integer" ? "an integer"
                : t == "null" ? "null" : "a " + t;
    }
    return fail(field, depth, "expected " + expected + ", got " + describe_node(node));
  }

  std::optional<Violation> check_scalar(const SchemaNode& schema, const Field& field,
                                        std::size_t depth) const {
    const YAML::Node& node = field.node();
    const ScalarKind kind = scalar_kind(node);
    if (kind == ScalarKind::string) {
      const std::size_t length = utf8_length(node.Scalar());
      if (schema.min_length && length < *schema.min_length) {
        return fail(field, depth, schema.min_length == 1u
                                      ? "expected a non-empty string"
                                      : "expected at least " + std::to_string(*schema.min_length) +
                                            " characters");
      }
      if (schema.max_length && length > *schema.max_length) {
        return fail(field, depth, "expected at most " + std::to_string(*schema.max_length) +
                                      " characters, got " + std::to_string(length));
      }
      if (schema.pattern && !std::regex_search(node.Scalar(), *schema.pattern)) {
        return fail(field, depth,
                    (schema.description.empty() ? "expected text matching " + schema.pattern_text
                                                : "expected " + schema.description) +
                        ", got '" + node.Scalar() + "'");
      }
    } else if (kind == ScalarKind::integer || kind == ScalarKind::number) {
      const double value = *scalar_number(node);
      auto number_text = [](double v) {
        std::ostringstream out;
        out << v;
        return out.str();
      };
      if (schema.minimum && !(value >= *schema.minimum)) {
        return fail(field, depth, "expected a value >= " + number_text(*schema.minimum) + ", got " + node.Scalar());
      }
      if (schema.exclusive_minimum && !(value > *schema.exclusive_minimum)) {
        return fail(field, depth, "expected a value > " + number_text(*schema.exclusive_minimum) + ", got " + node.Scalar());
      }
      if (schema.maximum && !(value <= *schema.maximum)) {
        return fail(field, depth, "expected a value <= " + number_text(*schema.maximum) + ", got " + node.Scalar());
      }
      if (schema.exclusive_maximum && !(value < *schema.exclusive_maximum)) {
        return fail(field, depth, "expected a value < " + number_text(*schema.exclusive_maximum) + ", got " + node.Scalar());
      }
    }
    return std::nullopt;
  }

  std::optional<Violation> check_sequence(const SchemaNode& schema, const Field& field,
                                          std::size_t depth) const {
    const std::size_t count = field.node().size();
    if (schema.max_items && count > *schema.max_items) {
      return fail(field, depth, "expected at most " + std::to_string(*schema.max_items) +
                                    " entries, got " + std::to_string(count));
    }
    if (schema.min_items && count < *schema.min_items) {
      return fail(field, depth, "expected at least " + std::to_string(*schema.min_items) +
                                    (schema.min_items == 1u ? " entry" : " entries") + ", got " +
                                    std::to_string(count));
    }
    if (schema.items) {
      for (std::size_t i = 0; i < count; ++i) {
        if (auto v = check(*schema.items, field[i], depth + 1)) return v;
      }
    }
    return std::nullopt;
  }

  std::optional<Violation> check_mapping(const SchemaNode& schema, const Field& field,
                                         std::size_t depth) const {
    const YAML::Node& node = field.node();
    // Unknown keys first: a misspelt key also makes a required one missing, and the
    // misspelling is the message that helps.
    if (!schema.additional_allowed || schema.additional_schema) {
      for (const auto& kv : node) {
        const std::string key = kv.first.Scalar();
        if (schema.properties.count(key)) continue;
        if (schema.additional_schema) {
          if (auto v = check(*schema.additional_schema, field[key], depth + 1)) return v;
          continue;
        }
        std::string message = "unknown field '" + key + "'";
        const std::string hint = closest_name(key, schema.property_order);
        if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
        else if (!schema.property_order.empty()) {
          message += "; expected one of: ";
          for (std::size_t i = 0; i < schema.property_order.size(); ++i) {
            message += (i ? ", " : "") + schema.property_order[i];
          }
        }
        const std::string path = field.path().empty() ? key : field.path() + "." + key;
        return Violation{doc_.location_of(kv.first, field.location()), path, message, depth + 1};
      }
    }
    for (const auto& name : schema.required) {
      if (!node[name]) {
        return fail(field, depth, "missing required field '" + name + "'");
      }
    }
    if (schema.min_properties && node.size() < *schema.min_properties) {
      return fail(field, depth, "expected at least " + std::to_string(*schema.min_properties) + " fields");
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      auto prop = schema.properties.find(key);
      if (prop == schema.properties.end()) continue;
      if (auto v = check(*prop->second, field[key], depth + 1)) return v;
    }
    return std::nullopt;
  }

  std::optional<Violation> check_alternatives(const std::vector<SchemaPtr>& branches,
                                              bool exactly_one, const Field& field,
                                              std::size_t depth) const {
    std::vector<Violation> failures;
    std::size_t passed = 0;
    for (const auto& branch : branches) {
      if (auto v = check(*branch, field, depth)) failures.push_back(*v);
      else ++passed;
    }
    std::string alternatives;
    for (std::size_t i = 0; i < branches.size(); ++i) {
      if (i) alternatives += i + 1 == branches.size() ? " or " : ", ";
      alternatives += branches[i]->description.empty() ? "alternative " + std::to_string(i + 1)
                                                       : branches[i]->description;
    }
    if (exactly_one && passed > 1) {
      return fail(field, depth, "expected exactly one of " + alternatives + ", got several");
    }
    if (passed > 0) return std::nullopt;
    // When one branch got further into the value than any other, its complaint is the one the
    // user meant to satisfy.
    std::size_t deepest = 0;
    for (const auto& f : failures) deepest = std::max(deepest, f.depth);
    const auto count = std::count_if(failures.begin(), failures.end(),
                                     [&](const Violation& f) { return f.depth == deepest; });
    if (deepest > depth && count == 1) {
      return *std::find_if(failures.begin(), failures.end(),
                           [&](const Violation& f) { return f.depth == deepest; });
    }
    return fail(field, depth, "expected " + alternatives);
  }

  const Document& doc_;
};

void apply_defaults(const SchemaNode& schema, YAML::Node node) {
  if (schema.ref_target) apply_defaults(*schema.ref_target, node);
  if (node.IsMap()) {
    for (const auto& name : schema.property_order) {
      const SchemaNode& prop = *schema.properties.at(name);
      const SchemaNode& resolved = prop.ref_target && !prop.default_value ? *prop.ref_target : prop;
      if (!node[name] && resolved.default_value) node[name] = YAML::Clone(*resolved.default_value);
      if (node[name]) apply_defaults(prop, node[name]);
    }
  } else if (node.IsSequence() && schema.items) {
    for (std::size_t i = 0; i < node.size(); ++i) apply_defaults(*schema.items, node[i]);
  }
}

nlohmann::json to_json(const Field& field) {
  const YAML::Node& node = field.node();
  if (node.IsMap()) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& kv : node) object[kv.first.Scalar()] = to_json(field[kv.first.Scalar()]);
    return object;
  }
  if (node.IsSequence()) {
    nlohmann::json array = nlohmann::json::array();
    for (std::size_t i = 0; i < node.size(); ++i) array.push_back(to_json(field[i]));
    return array;
  }
  if (!node.IsScalar()) return nullptr;
  switch (scalar_kind(node)) {
    case ScalarKind::null: return nullptr;
    case ScalarKind::boolean: return field.as_bool();
    case ScalarKind::integer: {
      const double value = *scalar_number(node);
      if (std::fabs(value) < 9e15) return static_cast<long long>(value);
      return value;
    }
    case ScalarKind::number: {
      const double value = *scalar_number(node);
      if (!std::isfinite(value)) field.fail("JSON cannot hold the non-finite number " + node.Scalar());
      return value;
    }
    case ScalarKind::string: return node.Scalar();
  }
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

ScalarKind scalar_kind(const YAML::Node& node) {
  if (!node.IsScalar()) return ScalarKind::null;
  if (is_quoted_or_str(node)) return ScalarKind::string;
  const std::string& text = node.Scalar();
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarKind::null;
  }
  if (text == "true" || text == "True" || text == "TRUE" || text == "false" || text == "False" ||
      text == "FALSE") {
    return ScalarKind::boolean;
  }
  if (std::regex_match(text, int_pattern())) return ScalarKind::integer;
  if (std::regex_match(text, float_pattern())) return ScalarKind::number;
  return ScalarKind::string;
}

Document Document::load(const std::filesystem::path& file, std::string_view schema_name,
                        const ReadLimits& limits) {
  const std::string name = file.string();
  // O_NONBLOCK: a FIFO or device put where a file was expected must not block the open; what
  // was opened is judged by fstat, on the descriptor, so it cannot be swapped after the check.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) throw InputError::about_file(name, "file not found");
    if (error == ELOOP) throw InputError::about_file(name, "cannot open: symbolic link loop");
    throw InputError::about_file(name, std::string("cannot open: ") + std::strerror(error));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    throw InputError::about_file(name, std::string("cannot read: ") + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) throw InputError::about_file(name, "is a directory, expected a YAML file");
  if (!S_ISREG(info.st_mode)) throw InputError::about_file(name, "not a regular file, expected a YAML file");
  const auto too_large = [&](std::uintmax_t size) {
    return InputError::about_file(name, "file too large: " + std::to_string(size) + " bytes, the limit is " +
                                            std::to_string(limits.max_bytes));
  };
  if (static_cast<std::uintmax_t>(info.st_size) > limits.max_bytes) throw too_large(static_cast<std::uintmax_t>(info.st_size));
  // Read at most one byte beyond the limit: a file that grows while it is read is still bounded.
  std::string text;
  text.resize(std::min<std::size_t>(static_cast<std::size_t>(info.st_size), limits.max_bytes) + 1);
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) {
      if (text.size() > limits.max_bytes) throw too_large(text.size());
      text.resize(std::min(limits.max_bytes + 1, text.size() * 2 + 4096));
    }
    const ssize_t got = ::read(fd, text.data() + have, text.size() - have);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError::about_file(name, std::string("cannot read: ") + std::strerror(errno));
    }
    if (got == 0) break;
    have += static_cast<std::size_t>(got);
  }
  text.resize(have);
  if (text.size() > limits.max_bytes) throw too_large(text.size());
  return parse(std::move(text), name, schema_name, limits);
}

Document Document::parse_unchecked(std::string text, std::string display_name,
                                   const ReadLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw InputError::about_file(display_name, "input too large: " + std::to_string(text.size()) +
                                                   " bytes, the limit is " + std::to_string(limits.max_bytes));
  }
  if (const auto bad = first_invalid_utf8(text); bad != std::string_view::npos) {
    throw InputError::about_file(display_name, "not a UTF-8 text file (binary data at byte " +
                                                   std::to_string(bad) + ")");
  }
  if (only_space(text)) throw InputError::about_file(display_name, "empty file: expected a YAML mapping");
  if (only_comments_and_space(text)) {
    throw InputError::about_file(display_name, "only comments: expected a YAML mapping");
  }
  guard_document(text, display_name, limits);
  YAML::Node root;
  try {
    root = YAML::Load(text);  // exactly one document: the guard has counted them
  } catch (const YAML::Exception& e) {
    throw InputError(location_at(display_name, e.mark), "", "YAML syntax error: " + e.msg,
                     InputError::Scope::syntax);
  }
  Document doc(std::move(display_name), std::move(root));
  WalkBudget budget{limits};
  check_shape(doc, doc.root_, 1, budget, "");
  return doc;
}

Document Document::parse(std::string text, std::string display_name, std::string_view schema_name,
                         const ReadLimits& limits) {
  Document doc = parse_unchecked(std::move(text), std::move(display_name), limits);
  if (!doc.root_.IsMap()) {
    throw InputError::about_file(doc.file_, "expected a YAML mapping, got " + describe_node(doc.root_));
  }
  check_against_schema(root_field(doc), schema_name);
  apply_defaults(*SchemaLibrary::instance().root(schema_name), doc.root_);
  return doc;
}

SourceLocation Document::location_of(const YAML::Node& node, const SourceLocation& fallback) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0) {
    if (fallback.line > 0) return fallback;
    return SourceLocation{file_, 0, 0};
  }
  return SourceLocation{file_, mark.line + 1, mark.column + 1};
}

void check_against_schema(const Field& root, std::string_view schema_name) {
  const SchemaPtr schema = SchemaLibrary::instance().root(schema_name);
  Validator validator(root.document());
  if (auto violation = validator.check(*schema, root, 0)) {
    throw InputError(violation->where, violation->path, violation->message);
  }
}

std::string to_json_text(const Field& root) { return to_json(root).dump(); }

// ---------------------------------------------------------------------------------------------

Field::Field(const Document& doc, YAML::Node node, std::string path, SourceLocation fallback)
    : doc_(&doc), node_(std::move(node)), path_(std::move(path)), fallback_(std::move(fallback)) {}

Field root_field(const Document& doc) { return Field(doc, doc.root(), ""); }

SourceLocation Field::location() const { return doc_->location_of(node_, fallback_); }

bool Field::has(std::string_view key) const {
  return node_.IsMap() && static_cast<bool>(node_[std::string(key)]);
}

Field Field::operator[](std::string_view key) const {
  const std::string name(key);
  if (!node_.IsMap() || !node_[name]) fail("missing required field '" + name + "'");
  return Field(*doc_, node_[name], path_.empty() ? name : path_ + "." + name, location());
}

Field Field::operator[](std::size_t index) const {
  if (!node_.IsSequence() || index >= node_.size()) fail("missing entry " + std::to_string(index));
  return Field(*doc_, node_[index], path_ + "[" + std::to_string(index) + "]", location());
}

std::size_t Field::size() const { return node_.IsSequence() || node_.IsMap() ? node_.size() : 0; }

double Field::as_double() const {
  if (node_.IsScalar()) {
    const ScalarKind kind = scalar_kind(node_);
    if (kind == ScalarKind::integer || kind == ScalarKind::number) {
      const double value = *scalar_number(node_);
      if (std::isfinite(value)) return value;
      fail("expected a finite number, got '" + node_.Scalar() + "'");
    }
  }
  fail("expected a number, got " + describe_node(node_));
}

long long Field::as_int() const {
  const double value = as_double();
  if (value != std::floor(value) || std::fabs(value) > 9e15) {
    fail("expected an integer, got " + node_.Scalar());
  }
  return static_cast<long long>(value);
}

bool Field::as_bool() const {
  if (node_.IsScalar() && scalar_kind(node_) == ScalarKind::boolean) {
    const char first = node_.Scalar()[0];
    return first == 't' || first == 'T';
  }
  fail("expected true or false, got " + describe_node(node_));
}

std::string Field::as_string() const {
  if (node_.IsScalar() && scalar_kind(node_) == ScalarKind::string) return node_.Scalar();
  fail("expected a string, got " + describe_node(node_));
}

void Field::fail(const std::string& message) const { throw InputError(location(), path_, message); }

}  // namespace pipegrasp

#include "core/input_error.hpp"

#include <cstdio>

namespace pipegrasp {
namespace {

// Length of the valid UTF-8 sequence starting at text[i], or 0 when there is none.
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  std::size_t extra = 0;
  unsigned char second_min = 0x80, second_max = 0xBF;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    extra = 1;
  } else if (c >= 0xE0 && c <= 0xEF) {
    extra = 2;
    if (c == 0xE0) second_min = 0xA0;  // overlong
    if (c == 0xED) second_max = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    extra = 3;
    if (c == 0xF0) second_min = 0x90;  // overlong
    if (c == 0xF4) second_max = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + extra >= text.size()) return 0;
  for (std::size_t k = 1; k <= extra; ++k) {
    const auto b = static_cast<unsigned char>(text[i + k]);
    const unsigned char lo = k == 1 ? second_min : 0x80, hi = k == 1 ? second_max : 0xBF;
    if (b < lo || b > hi) return 0;
  }
  return extra + 1;
}

std::string format_message(const SourceLocation& where, const std::string& field_path,
                           const std::string& message) {
  std::string text = where.file.empty() ? std::string("<input>") : where.file;
  const bool known = where.line > 0;
  text += ":" + std::to_string(known ? where.line : 1) + ":" +
          std::to_string(known && where.column > 0 ? where.column : 1) + ": ";
  text += field_path.empty() ? std::string(kFileField) : field_path;
  text += ": ";
  text += message;
  return printable(text);
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  char escape[16];
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t length = utf8_sequence(text, i);
    if (length == 0) {
      std::snprintf(escape, sizeof escape, "\\x%02x", c);
      out += escape;
      ++i;
    } else if (c < 0x20 || c == 0x7F) {
      switch (c) {
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        case '\0': out += "\\0"; break;
        default:
          std::snprintf(escape, sizeof escape, "\\x%02x", c);
          out += escape;
      }
      ++i;
    } else if (c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0) {
      // C1 controls U+0080..U+009F (NEL among them, a line break to some terminals).
      std::snprintf(escape, sizeof escape, "\\u{%x}", static_cast<unsigned char>(text[i + 1]));
      out += escape;
      i += 2;
    } else if (c == 0xE2 && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
               (static_cast<unsigned char>(text[i + 2]) == 0xA8 ||
                static_cast<unsigned char>(text[i + 2]) == 0xA9)) {
      // U+2028 LINE SEPARATOR and U+2029 PARAGRAPH SEPARATOR.
      out += static_cast<unsigned char>(text[i + 2]) == 0xA8 ? "\\u{2028}" : "\\u{2029}";
      i += 3;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

InputError::InputError(SourceLocation where, std::string field_path, std::string message,
                       Scope scope)
    : std::runtime_error(format_message(where, field_path, message)),
      where_(std::move(where)),
      field_path_(field_path.empty() ? std::string(kFileField) : std::move(field_path)),
      message_(std::move(message)),
      scope_(scope) {}

InputError InputError::about_file(const std::string& file, std::string message) {
  return InputError({file, 1, 1}, std::string(kFileField), std::move(message), Scope::file);
}

}  // namespace pipegrasp

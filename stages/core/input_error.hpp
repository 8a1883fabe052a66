#pragma once
// Errors that reach the user. Bad input is an InputError (exit status 2): it names the file,
// the position in it, the field path and what was expected. Anything else that escapes a stage
// is an internal error (exit status 1).
//
// Every message has the one form `FILE:LINE:COL: field.path: what was expected`, on one line:
// an unknown position is written 1:1, a problem with the file as a whole (missing, too large,
// not UTF-8, empty, not one YAML mapping, ...) has the field path `(file)`, and control
// characters or bytes that are not UTF-8 anywhere in the message are written as escapes
// (`\n`, `\0`, `\x7f`, `\u{85}`), so that a file name or a value quoted from the input can
// neither cut the message short nor split it.

#include <stdexcept>
#include <string>
#include <string_view>

namespace pipegrasp {

/// Position of a value in an input file. Line and column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// The field path that stands for the file as a whole.
inline constexpr std::string_view kFileField = "(file)";

/// A problem with user input: a file, a field in it, and what was expected there.
/// what() is the full message in the form `FILE:LINE:COL: field.path: message`.
class InputError : public std::runtime_error {
 public:
  /// What the problem is about. A reference that names a file of the wrong kind (an order's
  /// `robot:` naming a URDF) is reported at the referencing field when the referenced file
  /// fails as a document (`file` or `syntax`), and as it is otherwise.
  enum class Scope {
    value,   ///< a value in a well-formed document (schema, semantics)
    syntax,  ///< the text is not well-formed YAML (position and nearest field given)
    file,    ///< the file as a whole: missing, unreadable, too large, not UTF-8, empty, ...
  };

  /// An empty `field_path` is written `(file)`.
  InputError(SourceLocation where, std::string field_path, std::string message,
             Scope scope = Scope::value);

  /// A problem with `file` as a whole: reported at 1:1 with the field path `(file)`.
  static InputError about_file(const std::string& file, std::string message);

  const SourceLocation& where() const noexcept { return where_; }
  const std::string& field_path() const noexcept { return field_path_; }
  const std::string& message() const noexcept { return message_; }
  Scope scope() const noexcept { return scope_; }

 private:
  SourceLocation where_;
  std::string field_path_;
  std::string message_;
  Scope scope_;
};

/// `text` with every control character (C0, DEL, C1) and every byte that is not part of a
/// valid UTF-8 sequence replaced by a visible escape; printable text is unchanged.
std::string printable(std::string_view text);

}  // namespace pipegrasp

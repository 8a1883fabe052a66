#pragma once
// Errors that reach the user. Bad input is an InputError (exit status 2): it names the file,
// the position in it, the field path and what was expected. Anything else that escapes a stage
// is an internal error (exit status 1).

#include <stdexcept>
#include <string>

namespace pipegrasp {

/// Position of a value in an input file. Line and column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// A problem with user input: a file, a field in it, and what was expected there.
/// what() is the full message in the form `FILE:LINE:COL: field.path: message`.
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string field_path, std::string message);

  const SourceLocation& where() const noexcept { return where_; }
  const std::string& field_path() const noexcept { return field_path_; }
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string field_path_;
  std::string message_;
};

}  // namespace pipegrasp

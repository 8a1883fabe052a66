#include "core/input_error.hpp"

namespace pipegrasp {
namespace {

std::string format_message(const SourceLocation& where, const std::string& field_path,
                           const std::string& message) {
  std::string text = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    text += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
  }
  text += ": ";
  if (!field_path.empty()) text += field_path + ": ";
  text += message;
  return text;
}

}  // namespace

InputError::InputError(SourceLocation where, std::string field_path, std::string message)
    : std::runtime_error(format_message(where, field_path, message)),
      where_(std::move(where)),
      field_path_(std::move(field_path)),
      message_(std::move(message)) {}

}  // namespace pipegrasp

#include "idcal/core/error.h"

#include <utility>

namespace idcal {
namespace {

// Builds the what() text from the location parts, leaving out the ones that are unset.
std::string FormatInputError(const std::string& file, int line, const std::string& field,
                             const std::string& message) {
  std::string text = file;
  if (line > 0) text += (file.empty() ? "line " : ":") + std::to_string(line);
  if (!text.empty()) text += ": ";
  if (!field.empty()) text += "field '" + field + "': ";
  return text + message;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(FormatInputError(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(std::move(message)) {}

InputError::InputError(std::string message)
    : std::runtime_error(message), message_(std::move(message)) {}

}  // namespace idcal

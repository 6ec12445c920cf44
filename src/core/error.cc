#include "idcal/core/error.h"

#include <cstring>
#include <utility>

namespace idcal {
namespace {

// Longest part of a message kept whole; a longer one keeps its head and tail.
constexpr std::size_t kMaxPartBytes = 1000;
constexpr std::size_t kHeadBytes = 600, kTailBytes = 200;

// `text` as a terminal can show it: control bytes (a NUL would end the C string) as \xNN, a
// part longer than kMaxPartBytes shortened in the middle, saying by how much.
std::string Printable(const std::string& text) {
  const auto escape = [](const std::string& part) {
    std::string out;
    for (const char c : part) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\n' && c != '\t') {
        static const char* kHex = "0123456789abcdef";
        out += "\\x";
        out += kHex[u >> 4];
        out += kHex[u & 15];
      } else {
        out += c;
      }
    }
    return out;
  };
  if (text.size() <= kMaxPartBytes) return escape(text);
  return escape(text.substr(0, kHeadBytes)) + " [... " +
         std::to_string(text.size() - kHeadBytes - kTailBytes) + " bytes left out ...] " +
         escape(text.substr(text.size() - kTailBytes));
}

// Builds the what() text from the location parts, leaving out the ones that are unset.
std::string FormatInputError(const std::string& file, int line, const std::string& field,
                             const std::string& message) {
  std::string text = Printable(file);
  if (line > 0) text += (file.empty() ? "line " : ":") + std::to_string(line);
  if (!text.empty()) text += ": ";
  if (!field.empty()) text += "field '" + Printable(field) + "': ";
  return text + Printable(message);
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(FormatInputError(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(std::move(message)) {}

InputError::InputError(std::string message)
    : std::runtime_error(Printable(message)), message_(std::move(message)) {}

IoError::IoError(const std::string& path, const std::string& action, int error_number)
    : std::runtime_error("cannot " + action + " '" + Printable(path) + "': " +
                         std::strerror(error_number)) {}

}  // namespace idcal

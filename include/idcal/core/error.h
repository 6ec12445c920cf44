// Exceptions for bad user input (data files, flags, configuration files).
#ifndef IDCAL_CORE_ERROR_H_
#define IDCAL_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace idcal {

// Raised when something the user supplied is wrong. Carries the location of the problem so that the
// command line can report it; what() reads "FILE:LINE: field 'FIELD': MESSAGE", leaving out ":LINE"
// when the line is 0 (whole file or unknown) and the field part when the field is empty.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, std::string message);
  // An error with no location; what() is the message itself.
  explicit InputError(std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string field_;
  std::string message_;
};

// Raised when the system fails to write (or read) what idcal was asked to: a full disk, a
// read-only directory, a quota. Not the user's input: the command line exits with 1 and prints
// what() whole, which names the path and the operating system's reason ("cannot write
// 'out/metrics.json': No space left on device"). Nothing half-written is left behind.
class IoError : public std::runtime_error {
 public:
  // `action` is what failed ("write", "create the directory"), `error_number` an errno value.
  IoError(const std::string& path, const std::string& action, int error_number);
};

}  // namespace idcal

#endif  // IDCAL_CORE_ERROR_H_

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

}  // namespace idcal

#endif  // IDCAL_CORE_ERROR_H_

#pragma once
// The one error type for bad input anywhere in flatflight.
//
// what() reads "FILE:LINE: FIELD: MESSAGE", leaving out the parts that are unknown, so a
// user sees which field of which file was wrong. Numerical failures that are not the
// user's input (a singular flatness point, a diverging simulation) carry their own types.
#include <stdexcept>
#include <string>

namespace flatflight {

class InputError : public std::runtime_error {
 public:
  InputError(std::string field, std::string message, std::string file = {}, int line = 0);

  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string field_, message_, file_;
  int line_;
};

// Throws InputError(field, ...) unless value is finite.
void require_finite(double value, const std::string& field);

}  // namespace flatflight

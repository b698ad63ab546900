#pragma once
// The error type for bad input anywhere in flatflight: InputError, whose what() reads
// "FILE:LINE: FIELD: MESSAGE", leaving out the parts that are unknown, so a user sees which
// field of which file was wrong.
//
// What is not the user's input is reported otherwise: a singular point of the flatness map
// as flatness::SingularityError (or a Singularity return value), a diverging simulation in
// sim::Result (not thrown), a failed write as std::runtime_error naming the path
// (io::write_file_atomically), and a zero or non-finite quaternion given to
// math::rotation_from_quaternion_wxyz as std::invalid_argument.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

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

// The one rule for numbers in messages: printf's "%.{digits}g" (digits clamped to 1..17), so
// a nonzero value never reads as 0 (1e-300 is "1e-300", never "0.000000"); non-finite values
// read "nan", "inf", "-inf". Files use io::format_double (exact) instead.
std::string format_number(double value, int digits = 6);

// The one rule for echoing input in messages: the token in single quotes, cut to its first
// max_bytes bytes (never inside a UTF-8 sequence) followed by "..." and its length when it is
// longer, with control characters shown as '?': 'abc', 'aaaaaaaa...' (1000000 bytes).
std::string quote_token(std::string_view token, std::size_t max_bytes = 40);

}  // namespace flatflight

#include "flatflight/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flatflight {
namespace {
std::string compose(const std::string& field, const std::string& message, const std::string& file,
                    int line) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
  }
  if (!field.empty()) out += field + ": ";
  return out + message;
}
}  // namespace

InputError::InputError(std::string field, std::string message, std::string file, int line)
    : std::runtime_error(compose(field, message, file, line)),
      field_(std::move(field)),
      message_(std::move(message)),
      file_(std::move(file)),
      line_(line) {}

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InputError(field, "must be a finite number");
}

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";  // glibc prints "-nan" for a negative NaN
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(digits, 1, 17), value);
  return buf;
}

std::string quote_token(std::string_view token, std::size_t max_bytes) {
  std::size_t keep = token.size();
  if (keep > max_bytes) {
    keep = max_bytes;
    // Back up to the start of a UTF-8 sequence (continuation bytes are 10xxxxxx).
    while (keep > 0 && (static_cast<unsigned char>(token[keep]) & 0xC0) == 0x80) --keep;
  }
  std::string out = "'";
  for (std::size_t i = 0; i < keep; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += c < 0x20 || c == 0x7F ? '?' : static_cast<char>(c);
  }
  if (keep < token.size()) {
    return out + "...' (" + std::to_string(token.size()) + " bytes)";
  }
  return out + "'";
}

}  // namespace flatflight

#include "flatflight/error.hpp"

#include <cmath>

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

}  // namespace flatflight

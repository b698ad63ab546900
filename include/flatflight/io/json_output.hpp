#pragma once
// JSON outputs built with nlohmann::json (summaries), held to the rule of every writer in io/:
// no nan, inf or null in place of a number. nlohmann::json would write a non-finite double as
// `null` without a word; json_text refuses it, naming the key path. A null put there on
// purpose is refused too: leave the key out instead.
//
// Header-only and written for any nlohmann::json-like type (a template), because
// nlohmann::json is not part of the library's interface: this header does not include it, and
// the caller's own nlohmann::json is used.
#include <cmath>
#include <cstddef>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::io {

// Throws InputError(PATH, "is nan: ...", file) for the first non-finite number or null, PATH
// written as the trajectory format names fields: "gains.position[2]" ("(top level)" for the
// document itself).
template <class Json>
void require_finite_json(const Json& value, const std::string& file = {},
                         const std::string& path = {}) {
  const auto refuse = [&](const std::string& what) {
    throw InputError(path.empty() ? "(top level)" : path,
                     "is " + what + ": no output holds nan, inf or null in place of a number",
                     file);
  };
  if (value.is_null()) {
    refuse("null");
  } else if (value.is_number_float()) {
    const double v = value.template get<double>();
    if (!std::isfinite(v)) refuse(format_number(v));
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      require_finite_json(*it, file, path.empty() ? it.key() : path + "." + it.key());
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      require_finite_json(value[i], file, path + "[" + std::to_string(i) + "]");
    }
  }
}

// The checked document as text (indent spaces, a final newline). Strings that are not UTF-8
// (a file name, say) are written with U+FFFD in place of the bad bytes instead of throwing.
template <class Json>
std::string json_text(const Json& value, const std::string& file = {}, int indent = 2) {
  require_finite_json(value, file);
  return value.dump(indent, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace flatflight::io

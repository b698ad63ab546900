#pragma once
// Shared by the fuzz targets that check a written summary: no output holds null or a
// non-finite number in place of a number (docs/errors.md, rule 1).
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzz_support.hpp"

namespace flatflight::fuzz {

inline void require_finite_json(const nlohmann::json& j, const std::string& file) {
  if (j.is_null()) finding(file + " holds null");
  if (j.is_number_float())
    require(std::isfinite(j.get<double>()), file + " holds a non-finite number");
  if (j.is_structured()) {
    for (const auto& item : j) require_finite_json(item, file);
  }
}

}  // namespace flatflight::fuzz

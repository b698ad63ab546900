#pragma once
// What nlohmann::json does not keep: positions, and keys given twice in one object (its DOM
// keeps one of them silently). A second, light pass over a text that nlohmann::json has
// already parsed (so it is valid JSON) recovers both. Internal to src/io.
#include <optional>
#include <string>
#include <string_view>

namespace flatflight::io::detail {

struct DuplicateKey {
  std::string path;  // "durations", "gains.position": the key's full path
  int line = 0;
};
// The first key that appears twice in the same object, in document order.
std::optional<DuplicateKey> find_duplicate_key(std::string_view json_text);

// The line where the value (or key) at `path` starts, paths written "coefficients[1][3]",
// "a.b"; 0 when there is no such path.
int line_of_json_path(std::string_view json_text, std::string_view path);

}  // namespace flatflight::io::detail

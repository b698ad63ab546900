#pragma once
// Reading a run folder for the report (docs/report.md, "Input contract"): files to value
// types, with errors that name the file, line and key. Internal to src/io.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/io/report.hpp"

namespace flatflight::io::detail {

// A CSV with a header row of column names and numeric rows ('#' comments, blank lines
// skipped). InputError(column, "...", file, line) for a cell that is not a finite number or a
// row of the wrong length; InputError("file") for an empty file or a repeated column name.
ReportTable read_report_csv(const std::filesystem::path& path);

// A JSON file; InputError("file", parser message, path, line) when it does not parse.
nlohmann::json read_report_json(const std::filesystem::path& path);

// Typed look-ups: nullopt when `key` is absent or null; InputError(path.key, ..., file) when
// present with the wrong type or a non-finite number. `path` is the key path so far ("" at
// the top, "vehicles[2]" inside).
struct JsonAt {
  const nlohmann::json& value;
  std::string path;  // for messages
  std::string file;

  bool has(const char* key) const;
  JsonAt at(const char* key) const;    // requires has(key)
  JsonAt at(std::size_t index) const;  // array element
  std::string key_path(const char* key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  std::optional<double> number(const char* key) const;
  std::optional<std::string> string(const char* key) const;
  std::optional<bool> boolean(const char* key) const;
  // [x, y, z]: three finite numbers.
  std::optional<std::vector<double>> vector3(const char* key) const;
  // An array (possibly empty) of objects / of numbers.
  std::vector<JsonAt> objects(const char* key) const;
  std::optional<std::vector<double>> numbers(const char* key) const;
};

}  // namespace flatflight::io::detail

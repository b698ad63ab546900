#pragma once
// Reading a run folder for the report (docs/report.md, "Input contract"): files to value
// types, with errors that name the file, line and key. Internal to src/io.
#include <cmath>
#include <map>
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

inline constexpr double kDeg = 180.0 / M_PI;

// ---- summary tables and world (report_summary.cpp) ----------------------------------------

// A limit line of a plot: {y, label, color, dash}.
nlohmann::json hline(double y, const std::string& label, const std::string& color = "limit",
                     const std::string& dash = "dash");

// The numeric keys of `object` as metrics {vehicle, label, value, unit}, the unit from the
// key's suffix ("max_position_error_m": "max position error", m), `skip` left out.
void add_metrics(const nlohmann::json& object, const nlohmann::json& vehicle,
                 nlohmann::json& metrics, const std::vector<std::string>& skip = {});
// The scalar keys of a summary, as [key, text] rows.
nlohmann::json details_of(const nlohmann::json& summary);

nlohmann::json criterion(const std::string& name, const nlohmann::json& vehicle,
                         const nlohmann::json& value, const nlohmann::json& limit,
                         const std::string& comparison, const std::string& unit,
                         const nlohmann::json& passed);
// The vehicle named by item[key] (a name in `vehicles` or an index), -1 when absent;
// InputError naming the key otherwise.
int vehicle_index(const JsonAt& item, const char* key, const std::vector<std::string>& vehicles);
// s["criteria"]: {name, passed, vehicle?, value?, limit?, comparison?, unit?, series?}; a
// criterion with a series and a limit adds a limit line to series_limits[{vehicle, series}].
nlohmann::json read_criteria(const JsonAt& s, const std::vector<std::string>& vehicles,
                             int vehicle_default,
                             std::map<std::pair<int, std::string>, nlohmann::json>& series_limits);
// The criteria a summary states by its keys (fly, plan): feasibility and divergence.
void standard_criteria(const JsonAt& s, nlohmann::json& criteria);
// A world object: bounds, boxes, polytopes (n . x <= d), windows; defaults filled in.
nlohmann::json read_world_json(const JsonAt& w);

}  // namespace flatflight::io::detail

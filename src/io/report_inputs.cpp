#include "report_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io::detail {

using nlohmann::json;

ReportTable read_report_csv(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string text = read_file(path);
  require_utf8(text, source);
  const std::vector<CsvRow> rows = split_csv(text);
  ReportTable table;
  table.source = source;
  if (rows.empty()) throw InputError("file", "has no header row", source);
  std::set<std::string_view> seen;
  for (const std::string_view name : rows.front().fields) {
    if (name.empty()) throw InputError("header", "empty column name", source, rows.front().line);
    if (!seen.insert(name).second) {
      throw InputError(std::string(name), "column given twice", source, rows.front().line);
    }
    table.names.emplace_back(name);
  }
  const std::size_t n = table.names.size();
  table.columns.assign(n, {});
  for (auto& c : table.columns) c.reserve(rows.size() - 1);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    if (row.fields.size() != n) {
      throw InputError(
          "row",
          "has " + std::to_string(row.fields.size()) + " fields, the header " + std::to_string(n),
          source, row.line);
    }
    for (std::size_t c = 0; c < n; ++c) {
      table.columns[c].push_back(
          parse_finite_or_throw(row.fields[c], table.names[c], source, row.line));
    }
  }
  return table;
}

json read_report_json(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t byte = std::min(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(),
                                                     text.begin() + static_cast<long>(byte), '\n'));
    std::string message = e.what();
    if (const auto colon = message.find("]: "); colon != std::string::npos) {
      message = message.substr(colon + 3);
    }
    throw InputError("file", "not JSON: " + message, path.string(), line);
  }
}

bool JsonAt::has(const char* key) const {
  return value.is_object() && value.contains(key) && !value.at(key).is_null();
}

std::string JsonAt::key_path(const char* key) const {
  return path.empty() ? std::string(key) : path + "." + key;
}

void JsonAt::fail(const std::string& key, const std::string& message) const {
  throw InputError(key.empty() ? (path.empty() ? "summary" : path) : key, message, file);
}

JsonAt JsonAt::at(const char* key) const {
  return {value.at(key), key_path(key), file};
}

JsonAt JsonAt::at(std::size_t index) const {
  return {value.at(index), path + "[" + std::to_string(index) + "]", file};
}

std::optional<double> JsonAt::number(const char* key) const {
  if (!has(key)) return std::nullopt;
  const json& v = value.at(key);
  if (!v.is_number()) fail(key_path(key), "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key_path(key), "expected a finite number");
  return d;
}

std::optional<std::string> JsonAt::string(const char* key) const {
  if (!has(key)) return std::nullopt;
  const json& v = value.at(key);
  if (!v.is_string()) fail(key_path(key), "expected a string");
  return v.get<std::string>();
}

std::optional<bool> JsonAt::boolean(const char* key) const {
  if (!has(key)) return std::nullopt;
  const json& v = value.at(key);
  if (!v.is_boolean()) fail(key_path(key), "expected true or false");
  return v.get<bool>();
}

std::optional<std::vector<double>> JsonAt::numbers(const char* key) const {
  if (!has(key)) return std::nullopt;
  const json& v = value.at(key);
  if (!v.is_array()) fail(key_path(key), "expected an array of numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = key_path(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) fail(where, "expected a number");
    out.push_back(v[i].get<double>());
    if (!std::isfinite(out.back())) fail(where, "expected a finite number");
  }
  return out;
}

std::optional<std::vector<double>> JsonAt::vector3(const char* key) const {
  auto v = numbers(key);
  if (v && v->size() != 3) fail(key_path(key), "expected [x, y, z]");
  return v;
}

std::vector<JsonAt> JsonAt::objects(const char* key) const {
  std::vector<JsonAt> out;
  if (!has(key)) return out;
  const json& v = value.at(key);
  if (!v.is_array()) fail(key_path(key), "expected an array of objects");
  for (std::size_t i = 0; i < v.size(); ++i) {
    JsonAt item = at(key).at(i);
    if (!item.value.is_object()) fail(item.path, "expected an object");
    out.push_back(item);
  }
  return out;
}

}  // namespace flatflight::io::detail

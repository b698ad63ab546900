#include "flatflight/io/trajectory_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "continuity.hpp"
#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "json_scan.hpp"

namespace flatflight::io {
namespace {

using nlohmann::json;

std::string quoted(const std::string& s) {
  return json(s).dump();
}

// "-0" would read back as the integer 0: keep the sign of a negative zero. A non-finite value
// is refused naming its field (JSON has no text for it; nlohmann::json would write null).
std::string json_number(double v, const std::string& field) {
  if (!std::isfinite(v)) {
    throw InputError(field, detail::non_finite_message(v));
  }
  if (v == 0.0 && std::signbit(v)) return "-0.0";
  return format_double(v);
}

// nlohmann::json's messages echo what it read ("last read: '...'", "parsing '...'"), which can
// be a whole file: cut each quoted echo as quote_token does.
std::string cut_echoes(std::string what) {
  for (const char* marker : {"last read: '", "parsing '"}) {
    const std::size_t open = what.find(marker);
    if (open == std::string::npos) continue;
    const std::size_t from = open + std::string_view(marker).size() - 1;
    const std::size_t close = what.rfind('\'');
    if (close == std::string::npos || close <= from) continue;
    what = what.substr(0, from) +
           quote_token(std::string_view(what).substr(from + 1, close - from - 1)) +
           what.substr(close + 1);
  }
  return what;
}

int line_of_byte(std::string_view text, std::size_t byte) {
  int line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
  }
  return line;
}

double number_at(const json& node, const std::string& field, const std::string& source) {
  if (!node.is_number()) throw InputError(field, "expected a number", source);
  const double v = node.get<double>();
  if (!std::isfinite(v)) throw InputError(field, "must be finite", source);
  return v;
}

int integer_at(const json& node, const std::string& field, const std::string& source) {
  if (!node.is_number_integer()) throw InputError(field, "expected an integer", source);
  const auto v = node.get<long long>();
  if (v < 0 || v > 1000000) throw InputError(field, "out of range", source);
  return static_cast<int>(v);
}

const json& member(const json& doc, const char* key, const std::string& source) {
  const auto it = doc.find(key);
  if (it == doc.end()) throw InputError(key, "missing", source);
  return *it;
}

}  // namespace

std::vector<std::string> trajectory_axis_names(int dimension) {
  if (dimension == 3) return {"x", "y", "z"};
  if (dimension == 4) return {"x", "y", "z", "yaw"};
  if (dimension == 1) return {"yaw"};
  std::vector<std::string> names;
  for (int d = 0; d < dimension; ++d) names.push_back("q" + std::to_string(d));
  return names;
}

std::string format_trajectory_json(const trajectory::PiecewisePolynomial& trajectory) {
  if (trajectory.empty()) throw InputError("trajectory", "is empty (no pieces)");
  const int dim = trajectory.dimension();
  const int degree = trajectory.degree();
  const int n = trajectory.piece_count();
  std::string out;
  out += "{\n  \"format\": " + quoted(kTrajectoryJsonFormat) + ",\n";
  out += "  \"version\": " + std::to_string(kTrajectoryJsonVersion) + ",\n";
  out += "  \"dimension\": " + std::to_string(dim) + ",\n";
  out += "  \"degree\": " + std::to_string(degree) + ",\n";
  out += "  \"axes\": [";
  const auto names = trajectory_axis_names(dim);
  for (int d = 0; d < dim; ++d) out += (d ? ", " : "") + quoted(names[d]);
  out += "],\n  \"durations\": [";
  for (int i = 0; i < n; ++i) {
    out += (i ? ", " : "") +
           json_number(trajectory.duration(i), "durations[" + std::to_string(i) + "]");
  }
  out += "],\n  \"coefficients\": [\n";
  const auto c = trajectory.coefficients();
  for (int d = 0; d < dim; ++d) {
    out += "    [\n";
    for (int i = 0; i < n; ++i) {
      out += "      [";
      const std::size_t base = (static_cast<std::size_t>(i) * dim + d) * (degree + 1);
      for (int j = 0; j <= degree; ++j) {
        const double v = c[base + j];
        out += (j ? ", " : "") +
               (std::isfinite(v)
                    ? json_number(v, {})
                    : json_number(v, "coefficients[" + std::to_string(d) + "][" +
                                         std::to_string(i) + "][" + std::to_string(j) + "]"));
      }
      out += i + 1 < n ? "],\n" : "]\n";
    }
    out += d + 1 < dim ? "    ],\n" : "    ]\n";
  }
  out += "  ]\n}\n";
  return out;
}

namespace {

trajectory::PiecewisePolynomial parse_document(std::string_view text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // nlohmann's message carries the byte offset; the user wants a line.
    std::string what = e.what();
    if (const auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    throw InputError("json", cut_echoes(what), source,
                     line_of_byte(text, e.byte > 0 ? e.byte - 1 : 0));
  } catch (const json::exception& e) {
    // A number that overflows a double (out_of_range.406, "number overflow parsing '1e999'"):
    // no offset is given, so find the quoted literal in the text for the line.
    const std::string what = e.what();
    int line = 0;
    const auto q0 = what.find('\'');
    const auto q1 = q0 == std::string::npos ? q0 : what.find('\'', q0 + 1);
    if (q1 != std::string::npos && q1 > q0 + 1) {
      const auto at = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string_view::npos) line = line_of_byte(text, at);
    }
    const auto p = what.find("] ");
    throw InputError("json", cut_echoes(p == std::string::npos ? what : what.substr(p + 2)), source,
                     line);
  }
  if (!doc.is_object()) throw InputError("json", "expected an object at the top level", source);
  // nlohmann::json keeps one of two equal keys without a word.
  if (const auto dup = detail::find_duplicate_key(text)) {
    throw InputError(dup->path, "given twice", source, dup->line);
  }

  static const std::set<std::string> known = {"format", "version",   "dimension",    "degree",
                                              "axes",   "durations", "coefficients", "comment"};
  for (const auto& [key, value] : doc.items()) {
    if (!known.count(key)) throw InputError(key, "unknown key", source);
  }
  const json& format = member(doc, "format", source);
  if (!format.is_string() || format.get<std::string>() != kTrajectoryJsonFormat) {
    throw InputError("format", std::string("expected \"") + kTrajectoryJsonFormat + "\"", source);
  }
  const json& version = member(doc, "version", source);
  if (!version.is_number_integer() || version.get<long long>() != kTrajectoryJsonVersion) {
    throw InputError(
        "version",
        "unsupported (this reader knows version " + std::to_string(kTrajectoryJsonVersion) + ")",
        source);
  }
  if (doc.contains("comment") && !doc["comment"].is_string()) {
    throw InputError("comment", "expected a string", source);
  }
  const int degree = integer_at(member(doc, "degree", source), "degree", source);

  const json& durations_node = member(doc, "durations", source);
  if (!durations_node.is_array() || durations_node.empty()) {
    throw InputError("durations", "expected a non-empty array of numbers", source);
  }
  std::vector<double> durations;
  for (std::size_t i = 0; i < durations_node.size(); ++i) {
    const std::string field = "durations[" + std::to_string(i) + "]";
    const double T = number_at(durations_node[i], field, source);
    if (!(T > 0.0)) throw InputError(field, "must be positive", source);
    durations.push_back(T);
  }
  const std::size_t n = durations.size();

  const json& coeffs = member(doc, "coefficients", source);
  if (!coeffs.is_array() || coeffs.empty()) {
    throw InputError("coefficients", "expected an array with one entry per axis", source);
  }
  const int dim = static_cast<int>(coeffs.size());
  if (doc.contains("dimension")) {
    const int declared = integer_at(doc["dimension"], "dimension", source);
    if (declared != dim) {
      throw InputError("dimension",
                       "says " + std::to_string(declared) + " but \"coefficients\" has " +
                           std::to_string(dim) + " axes",
                       source);
    }
  }
  if (doc.contains("axes")) {
    const json& axes = doc["axes"];
    if (!axes.is_array() || static_cast<int>(axes.size()) != dim) {
      throw InputError("axes", "expected " + std::to_string(dim) + " names", source);
    }
    for (const auto& a : axes) {
      if (!a.is_string()) throw InputError("axes", "expected strings", source);
    }
  }
  std::vector<double> flat(n * static_cast<std::size_t>(dim) * (degree + 1));
  for (int d = 0; d < dim; ++d) {
    const std::string axis_field = "coefficients[" + std::to_string(d) + "]";
    const json& axis = coeffs[d];
    if (!axis.is_array() || axis.size() != n) {
      throw InputError(axis_field, "expected " + std::to_string(n) + " pieces (one per duration)",
                       source);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::string piece_field = axis_field + "[" + std::to_string(i) + "]";
      const json& piece = axis[i];
      if (!piece.is_array() || static_cast<int>(piece.size()) != degree + 1) {
        throw InputError(piece_field,
                         "expected " + std::to_string(degree + 1) + " coefficients (degree + 1)",
                         source);
      }
      for (int j = 0; j <= degree; ++j) {
        flat[(i * dim + d) * (degree + 1) + j] =
            number_at(piece[j], piece_field + "[" + std::to_string(j) + "]", source);
      }
    }
  }
  return trajectory::PiecewisePolynomial(dim, degree, std::move(durations), std::move(flat));
}

}  // namespace

trajectory::PiecewisePolynomial parse_trajectory_json(std::string_view text,
                                                      const std::string& source,
                                                      std::vector<std::string>* warnings) {
  detail::require_utf8(text, source);
  trajectory::PiecewisePolynomial traj;
  try {
    traj = parse_document(text, source);
  } catch (const InputError& e) {
    // The DOM keeps no positions: find the field's line in the text.
    if (e.line() > 0 || e.field().empty()) throw;
    throw InputError(e.field(), e.message(), e.file(), detail::line_of_json_path(text, e.field()));
  }
  const auto names = trajectory_axis_names(traj.dimension());
  const detail::ContinuityCheck check = detail::check_continuity(traj, names);
  if (check.error) {
    const std::string field = "coefficients[" + std::to_string(check.error->axis) + "][" +
                              std::to_string(check.error->piece) + "]";
    throw InputError(field, detail::describe(*check.error, names, check.precision), source,
                     detail::line_of_json_path(text, field));
  }
  if (warnings) warnings->insert(warnings->end(), check.warnings.begin(), check.warnings.end());
  return traj;
}

trajectory::PiecewisePolynomial read_trajectory_json(const std::filesystem::path& path,
                                                     std::vector<std::string>* warnings) {
  return parse_trajectory_json(read_file(path), path.string(), warnings);
}

void write_trajectory_json(const std::filesystem::path& path,
                           const trajectory::PiecewisePolynomial& trajectory) {
  write_file_atomically(
      path, detail::naming_file(path, [&] { return format_trajectory_json(trajectory); }));
}

}  // namespace flatflight::io

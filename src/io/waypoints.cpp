#include "flatflight/io/waypoints.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/trajectory/derivative_order.hpp"

namespace flatflight::io {
namespace {

const char* const kDerivativeNames[] = {"position", "velocity", "acceleration", "jerk"};

int line_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

// The line where a second YAML document starts, 0 when there is none. A line that starts with
// "---" or "..." followed by a space or its end is a document marker wherever it appears (YAML
// 1.2, c-forbidden), so the text alone tells: a second "---" after the first document began,
// or content after a "...".
int second_document_line(std::string_view text) {
  bool started = false;  // the first document has begun ("---" or content)
  bool ended = false;    // ... and a "..." ended it
  int line = 0;
  for (std::size_t start = 0; start < text.size();) {
    ++line;
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view l = text.substr(start, end - start);
    start = end + 1;
    const bool marker = (l.substr(0, 3) == "---" || l.substr(0, 3) == "...") &&
                        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && l[0] == '-') {
      if (started) return line;
      started = true;
      continue;
    }
    if (marker) {
      ended = started;
      continue;
    }
    const std::string_view t = detail::trim(l);
    if (t.empty() || t.front() == '#' || (t.front() == '%' && (!started || ended))) continue;
    if (ended) return line;
    started = true;
  }
  return 0;
}

struct YamlReader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& field, const std::string& message,
                         const YAML::Node& node) const {
    throw InputError(field, message, source, line_of(node));
  }

  double number(const YAML::Node& node, const std::string& field) const {
    double v = 0.0;
    if (!node.IsScalar() || !detail::parse_finite(detail::trim(node.Scalar()), v)) {
      fail(field, "expected a finite number, got " + node_text(node), node);
    }
    return v;
  }

  std::string word(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a word, got " + node_text(node), node);
    return node.Scalar();
  }

  // Map entries checked against the allowed keys (and for duplicates).
  std::vector<std::pair<std::string, YAML::Node>> entries(
      const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(field, "expected a mapping, got " + node_text(map), map);
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) fail(field, "keys must be words", it->first);
      const std::string key = it->first.Scalar();
      const std::string path = field.empty() ? key : field + "." + key;
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path, "unknown key (expected one of: " + list + ")", it->first);
      }
      if (!seen.insert(key).second) fail(path, "given twice", it->first);
      out.emplace_back(key, it->second);
    }
    return out;
  }

  Eigen::Vector3d position(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) {
      fail(field, "expected [x, y, z], got " + node_text(node), node);
    }
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = number(node[d], field + "[" + std::to_string(d) + "]");
    return p;
  }

  FixedDerivative derivative(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) {
      fail(field, "expected [x, y, z] (~ for a free axis), got " + node_text(node), node);
    }
    FixedDerivative f;
    f.line = line_of(node);
    for (int d = 0; d < 3; ++d) {
      if (node[d].IsNull()) continue;
      f.axes[d] = number(node[d], field + "[" + std::to_string(d) + "]");
    }
    return f;
  }
};

Boundary boundary_from(const YamlReader& r, const YAML::Node& node, const std::string& field) {
  const std::string w = r.word(node, field);
  Boundary b;
  b.given = true;
  b.line = line_of(node);
  if (w == "rest") {
    b.kind = BoundaryKind::kRest;
  } else if (w == "free") {
    b.kind = BoundaryKind::kFree;
  } else {
    r.fail(field, "expected rest or free, got '" + w + "'", node);
  }
  return b;
}


}  // namespace

const char* derivative_key(int derivative) {
  return derivative >= 0 && derivative < 4 ? kDerivativeNames[derivative] : "derivative";
}

void validate(const WaypointFile& f) {
  if (f.waypoints.size() < 2) {
    throw InputError("waypoints",
                     "at least 2 waypoints are needed, got " + std::to_string(f.waypoints.size()),
                     f.source, f.waypoints.empty() ? 0 : f.waypoints.front().line);
  }
  const bool timed = f.waypoints.front().time.has_value();
  for (std::size_t i = 0; i < f.waypoints.size(); ++i) {
    const Waypoint& w = f.waypoints[i];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (w.time.has_value() != timed) {
      throw InputError(field + ".time",
                       timed ? "missing: give a time on every waypoint or on none"
                             : "given here but not on waypoint 0: give a time on every "
                               "waypoint or on none",
                       f.source, w.time ? w.time_line : w.line);
    }
    if (i == 0) continue;
    const Waypoint& prev = f.waypoints[i - 1];
    if (timed && !(*w.time > *prev.time)) {
      throw InputError(field + ".time",
                       "times must increase: " + format_double(*w.time) + " follows " +
                           format_double(*prev.time),
                       f.source, w.time_line);
    }
    if (!timed && w.position == prev.position) {
      throw InputError(field,
                       "repeats the previous waypoint: time allocation would give a zero "
                       "duration (give times to hover there)",
                       f.source, w.line);
    }
    if (f.yaw_mode == YawMode::kFaceTravel && w.yaw) {
      throw InputError(field + ".yaw", "contradicts yaw mode face_travel", f.source, w.yaw_line);
    }
  }
  if (f.yaw_mode == YawMode::kFaceTravel && f.waypoints.front().yaw) {
    throw InputError("waypoints[0].yaw", "contradicts yaw mode face_travel", f.source,
                     f.waypoints.front().yaw_line);
  }
}

WaypointFile parse_waypoints_yaml(std::string_view text, const std::string& source) {
  detail::require_utf8(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError("yaml", e.msg, source, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  // YAML::Load reads the first document and drops the rest without a word (and
  // YAML::LoadAll loops forever on some malformed input, e.g. ",a: 1").
  if (const int second = second_document_line(text)) {
    throw InputError("document",
                     "a second YAML document: a waypoint file holds one (remove the '---' "
                     "that starts it, or split the file)",
                     source, second);
  }
  const YamlReader r{source};
  WaypointFile f;
  f.source = source;
  if (root.IsNull()) throw InputError("file", "is empty (no YAML document)", source);
  if (!root.IsMap()) {
    r.fail("document",
           "expected a mapping with a 'waypoints' list at the top level, got " + node_text(root),
           root);
  }
  bool have_waypoints = false;
  bool yaw_mode_given = false;
  for (const auto& [key, node] : r.entries(
           root, "",
           {"format", "version", "order", "boundary", "time_allocation", "yaw", "waypoints"})) {
    if (key == "format") {
      if (r.word(node, key) != "flatflight-waypoints") {
        r.fail(key, "expected flatflight-waypoints", node);
      }
    } else if (key == "version") {
      if (r.number(node, key) != 1.0)
        r.fail(key, "unsupported (this reader knows version 1)", node);
    } else if (key == "order") {
      try {
        f.order = trajectory::order_from_name(r.word(node, key));
      } catch (const InputError& e) {
        r.fail(key, e.message(), node);
      }
      f.order_line = line_of(node);
    } else if (key == "boundary") {
      if (node.IsScalar()) {
        f.start = f.end = boundary_from(r, node, key);
      } else {
        for (const auto& [bkey, bnode] : r.entries(node, key, {"start", "end"})) {
          (bkey == "start" ? f.start : f.end) = boundary_from(r, bnode, key + "." + bkey);
        }
      }
    } else if (key == "time_allocation") {
      for (const auto& [tkey, tnode] : r.entries(node, key, {"max_speed", "max_acceleration"})) {
        const double v = r.number(tnode, key + "." + tkey);
        if (!(v > 0.0)) r.fail(key + "." + tkey, "must be positive", tnode);
        (tkey == "max_speed" ? f.max_speed : f.max_acceleration) = v;
      }
    } else if (key == "yaw") {
      f.yaw_line = line_of(node);
      for (const auto& [ykey, ynode] : r.entries(node, key, {"mode", "order"})) {
        const std::string w = r.word(ynode, key + "." + ykey);
        if (ykey == "mode") {
          yaw_mode_given = true;
          if (w == "waypoints") {
            f.yaw_mode = YawMode::kWaypoints;
          } else if (w == "face_travel") {
            f.yaw_mode = YawMode::kFaceTravel;
          } else if (w == "none") {
            f.yaw_mode = YawMode::kNone;
          } else {
            r.fail(key + ".mode", "expected waypoints, face_travel or none, got '" + w + "'",
                   ynode);
          }
        } else {
          try {
            f.yaw_order = trajectory::order_from_name(w, key + ".order", 2, 3);
          } catch (const InputError& e) {
            r.fail(key + ".order", e.message(), ynode);
          }
        }
      }
    } else if (key == "waypoints") {
      have_waypoints = true;
      if (!node.IsSequence()) r.fail(key, "expected a list, got " + node_text(node), node);
      for (std::size_t i = 0; i < node.size(); ++i) {
        const YAML::Node item = node[i];
        const std::string field = "waypoints[" + std::to_string(i) + "]";
        Waypoint w;
        w.line = line_of(item);
        if (item.IsSequence()) {
          w.position = r.position(item, field);
        } else {
          bool have_position = false;
          for (const auto& [wkey, wnode] : r.entries(
                   item, field, {"position", "time", "velocity", "acceleration", "jerk", "yaw"})) {
            const std::string wfield = field + "." + wkey;
            if (wkey == "position") {
              w.position = r.position(wnode, wfield);
              have_position = true;
            } else if (wkey == "time") {
              w.time = r.number(wnode, wfield);
              w.time_line = line_of(wnode);
            } else if (wkey == "yaw") {
              w.yaw = r.number(wnode, wfield);
              w.yaw_line = line_of(wnode);
            } else {
              const int order = wkey == "velocity" ? 1 : wkey == "acceleration" ? 2 : 3;
              w.derivatives[order - 1] = r.derivative(wnode, wfield);
            }
          }
          if (!have_position) r.fail(field + ".position", "missing", item);
        }
        f.waypoints.push_back(std::move(w));
      }
    }
  }
  if (!have_waypoints) r.fail("waypoints", "missing", root);
  bool any_yaw = false;
  for (const auto& w : f.waypoints) any_yaw = any_yaw || w.yaw.has_value();
  if (!yaw_mode_given && any_yaw) f.yaw_mode = YawMode::kWaypoints;
  if (f.yaw_mode == YawMode::kNone && any_yaw) {
    throw InputError("yaw.mode", "is none but waypoints give a yaw", source, f.yaw_line);
  }
  validate(f);
  return f;
}

WaypointFile parse_waypoints_csv(std::string_view text, const std::string& source) {
  detail::require_utf8(text, source);
  const auto rows = detail::split_csv(text);
  WaypointFile f;
  f.source = source;
  if (rows.empty()) throw InputError("file", "holds no header and no waypoints", source);
  const detail::CsvRow& header = rows.front();
  int col_t = -1, col_yaw = -1;
  int col_xyz[3] = {-1, -1, -1};
  for (std::size_t c = 0; c < header.fields.size(); ++c) {
    const std::string name(header.fields[c]);
    int* slot = name == "t"     ? &col_t
                : name == "x"   ? &col_xyz[0]
                : name == "y"   ? &col_xyz[1]
                : name == "z"   ? &col_xyz[2]
                : name == "yaw" ? &col_yaw
                                : nullptr;
    if (!slot) {
      throw InputError("header",
                       "unknown column '" + name + "' (expected t, x, y, z and optionally yaw)",
                       source, header.line);
    }
    if (*slot >= 0)
      throw InputError("header", "column " + name + " given twice", source, header.line);
    *slot = static_cast<int>(c);
  }
  for (int d = 0; d < 3; ++d) {
    if (col_xyz[d] < 0) {
      throw InputError(
          "header",
          std::string("missing column ") + "xyz"[d] + " (the header is t,x,y,z with optional yaw)",
          source, header.line);
    }
  }
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    if (row.fields.size() != header.fields.size()) {
      throw InputError("row",
                       "expected " + std::to_string(header.fields.size()) + " columns, got " +
                           std::to_string(row.fields.size()),
                       source, row.line);
    }
    Waypoint w;
    w.line = w.time_line = w.yaw_line = row.line;
    for (int d = 0; d < 3; ++d) {
      w.position[d] = detail::parse_finite_or_throw(row.fields[col_xyz[d]],
                                                    std::string(1, "xyz"[d]), source, row.line);
    }
    if (col_t >= 0)
      w.time = detail::parse_finite_or_throw(row.fields[col_t], "t", source, row.line);
    if (col_yaw >= 0) {
      w.yaw = detail::parse_finite_or_throw(row.fields[col_yaw], "yaw", source, row.line);
    }
    f.waypoints.push_back(w);
  }
  if (col_yaw >= 0) f.yaw_mode = YawMode::kWaypoints;
  if (f.waypoints.size() < 2) {
    throw InputError("waypoints",
                     "at least 2 waypoints are needed, got " + std::to_string(f.waypoints.size()),
                     source, f.waypoints.empty() ? header.line : f.waypoints.front().line);
  }
  validate(f);
  return f;
}

WaypointFile read_waypoints(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  if (path.extension() == ".csv" || path.extension() == ".CSV") {
    return parse_waypoints_csv(text, path.string());
  }
  return parse_waypoints_yaml(text, path.string());
}

}  // namespace flatflight::io

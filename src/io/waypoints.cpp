#include "flatflight/io/waypoints.hpp"

#include <cmath>
#include <set>

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "world_yaml.hpp"
#include "yaml_reader.hpp"

namespace flatflight::io {
namespace {

const char* const kDerivativeNames[] = {"position", "velocity", "acceleration", "jerk"};

using detail::line_of;
using detail::node_text;
using detail::YamlReader;

FixedDerivative derivative_from(const YamlReader& r, const YAML::Node& node,
                                const std::string& field) {
  if (!node.IsSequence() || node.size() != 3) {
    r.fail(field, "expected [x, y, z] (~ for a free axis), got " + node_text(node), node);
  }
  FixedDerivative f;
  f.line = line_of(node);
  for (int d = 0; d < 3; ++d) {
    if (node[d].IsNull()) continue;
    f.axes[d] = r.number(node[d], detail::index_field(field, d));
  }
  return f;
}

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

bool WaypointFile::needs_planner() const {
  if (has_world()) return true;
  for (const Waypoint& w : waypoints) {
    if (w.thrust_direction || w.thrust) return true;
  }
  return false;
}

int WaypointFile::line_of(const std::string& field) const {
  // The last key not after the field that starts it is the longest such key.
  for (auto it = key_lines.upper_bound(field); it != key_lines.begin();) {
    --it;
    const std::string& key = it->first;
    if (field.compare(0, key.size(), key) == 0 &&
        (field.size() == key.size() || field[key.size()] == '.' || field[key.size()] == '[')) {
      return it->second;
    }
  }
  return 0;
}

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
  for (std::size_t i = 0; i < f.waypoints.size(); ++i) {
    const Waypoint& w = f.waypoints[i];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (w.thrust && !w.thrust_direction) {
      throw InputError(field + ".thrust", "needs a thrust_direction", f.source,
                       f.line_of(field + ".thrust"));
    }
  }
  if (f.window && (f.window->after_waypoint < 0 ||
                   f.window->after_waypoint + 1 >= static_cast<int>(f.waypoints.size()))) {
    throw InputError("window.after_waypoint",
                     "must name a waypoint that has a next one (0 to " +
                         std::to_string(f.waypoints.size() - 2) + "), got " +
                         std::to_string(f.window->after_waypoint),
                     f.source, f.line_of("window.after_waypoint"));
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
  if (const int second = detail::second_document_line(text)) {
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
  std::optional<YAML::Node> bounds_node, obstacles_node;
  for (const auto& [key, node] :
       r.entries(root, "",
                 {"format", "version", "order", "boundary", "time_allocation", "yaw", "waypoints",
                  "bounds", "obstacles", "window", "clearance"})) {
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
    } else if (key == "bounds") {
      f.bounds = detail::parse_bounds_yaml(node, source, key);
      bounds_node = node;
    } else if (key == "obstacles") {
      f.obstacles = detail::parse_obstacles_yaml(node, source, key);
      f.obstacles_given = true;
      obstacles_node = node;
      for (std::size_t i = 0; i < f.obstacles.size(); ++i) {
        f.key_lines[detail::index_field(key, i)] = line_of(node[i]);
      }
    } else if (key == "window") {
      f.window = detail::parse_window_yaml(node, source, key);
      for (auto it = node.begin(); it != node.end(); ++it) {
        f.key_lines[key + "." + it->first.Scalar()] = line_of(it->second);
      }
    } else if (key == "clearance") {
      f.clearance = r.positive(node, key);
    } else if (key == "waypoints") {
      have_waypoints = true;
      if (!node.IsSequence()) r.fail(key, "expected a list, got " + node_text(node), node);
      for (std::size_t i = 0; i < node.size(); ++i) {
        const YAML::Node item = node[i];
        const std::string field = "waypoints[" + std::to_string(i) + "]";
        Waypoint w;
        w.line = line_of(item);
        f.key_lines[field] = w.line;
        if (item.IsSequence()) {
          w.position = r.vector3(item, field);
        } else {
          bool have_position = false;
          for (const auto& [wkey, wnode] :
               r.entries(item, field,
                         {"position", "time", "velocity", "acceleration", "jerk", "yaw",
                          "thrust_direction", "thrust"})) {
            const std::string wfield = field + "." + wkey;
            if (wkey == "position") {
              w.position = r.vector3(wnode, wfield);
              have_position = true;
            } else if (wkey == "time") {
              w.time = r.number(wnode, wfield);
              w.time_line = line_of(wnode);
            } else if (wkey == "yaw") {
              w.yaw = r.number(wnode, wfield);
              w.yaw_line = line_of(wnode);
            } else if (wkey == "thrust_direction") {
              w.thrust_direction = r.vector3(wnode, wfield);
              if (!(w.thrust_direction->norm() > 0.0)) r.fail(wfield, "must not be zero", wnode);
              f.key_lines[wfield] = line_of(wnode);
            } else if (wkey == "thrust") {
              w.thrust = r.positive(wnode, wfield);
              f.key_lines[wfield] = line_of(wnode);
            } else {
              const int order = wkey == "velocity" ? 1 : wkey == "acceleration" ? 2 : 3;
              w.derivatives[order - 1] = derivative_from(r, wnode, wfield);
            }
          }
          if (!have_position) r.fail(field + ".position", "missing", item);
        }
        f.waypoints.push_back(std::move(w));
      }
    }
  }
  if (!have_waypoints) r.fail("waypoints", "missing", root);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string& key = it->first.Scalar();
    if (key == "bounds" || key == "obstacles" || key == "window" || key == "clearance") {
      f.key_lines[key] = line_of(it->first);  // a block list or mapping is marked at its first item
    }
  }
  if (f.bounds) {
    detail::validate_world_yaml(planning::World{*f.bounds, f.obstacles}, &*bounds_node,
                                obstacles_node ? &*obstacles_node : nullptr, source);
  }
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

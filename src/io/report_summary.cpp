// The report's summary tables and world from a run's files (docs/report.md): metrics with the
// units their keys name, pass criteria, and obstacles and windows, each checked with errors
// that name the key.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>

#include "flatflight/io/atomic_file.hpp"
#include "report_inputs.hpp"

namespace flatflight::io::detail {

using nlohmann::json;

namespace {

double rounded7(double v) {
  if (v == 0.0 || !std::isfinite(v)) return 0.0;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.7g", v);
  return std::strtod(buf, nullptr);
}

struct UnitSuffix {
  const char* suffix;
  const char* unit;
};
constexpr UnitSuffix kUnits[] = {{"_mps2", "m/s^2"}, {"_mps", "m/s"}, {"_radps", "rad/s"},
                                 {"_rad", "rad"},    {"_m", "m"},     {"_s", "s"},
                                 {"_n", "N"},        {"_hz", "Hz"}};

// "max_position_error_m" -> ("max position error", "m").
std::pair<std::string, std::string> label_and_unit(const std::string& key) {
  // Keys of flatflight basin's summary that carry no unit suffix.
  static const std::map<std::string, std::string> kKnown = {
      {"smallest_failed_angle", "rad"}, {"omega_50", "rad/s"}, {"lambda_min_J", "kg m^2"}};
  if (const auto it = kKnown.find(key); it != kKnown.end()) {
    std::string label = key;
    std::replace(label.begin(), label.end(), '_', ' ');
    return {label, it->second};
  }
  std::string base = key, unit;
  for (const auto& u : kUnits) {
    const std::string s = u.suffix;
    if (base.size() > s.size() && base.compare(base.size() - s.size(), s.size(), s) == 0) {
      base = base.substr(0, base.size() - s.size());
      unit = u.unit;
      break;
    }
  }
  std::replace(base.begin(), base.end(), '_', ' ');
  return {base, unit};
}

json metric(const json& vehicle, const std::string& label, double value, const std::string& unit) {
  return {{"vehicle", vehicle}, {"label", label}, {"value", value}, {"unit", unit}};
}

// Numeric keys of an object as metrics (skipping `skip`).
}  // namespace

json hline(double y, const std::string& label, const std::string& color, const std::string& dash) {
  return {{"y", rounded7(y)}, {"label", label}, {"color", color}, {"dash", dash}};
}

void add_metrics(const json& object, const json& vehicle, json& metrics,
                 const std::vector<std::string>& skip) {
  if (!object.is_object()) return;
  for (const auto& [key, v] : object.items()) {
    if (!v.is_number() || v.is_boolean()) continue;
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    const auto [label, unit] = label_and_unit(key);
    metrics.push_back(metric(vehicle, label, v.get<double>(), unit));
  }
}

json details_of(const json& summary) {
  json d = json::array();
  if (!summary.is_object()) return d;
  for (const auto& [key, v] : summary.items()) {
    if (v.is_string()) {
      d.push_back({key, v.get<std::string>()});
    } else if (v.is_boolean()) {
      d.push_back({key, v.get<bool>() ? "true" : "false"});
    } else if (v.is_number_integer()) {
      d.push_back({key, std::to_string(v.get<long long>())});
    } else if (v.is_number()) {
      d.push_back({key, format_double(v.get<double>())});
    }
  }
  return d;
}

json criterion(const std::string& name, const json& vehicle, const json& value, const json& limit,
               const std::string& comparison, const std::string& unit, const json& passed) {
  return {{"name", name},    {"vehicle", vehicle},       {"value", value},
          {"limit", limit},  {"comparison", comparison}, {"unit", unit},
          {"passed", passed}};
}

int vehicle_index(const JsonAt& item, const char* key, const std::vector<std::string>& vehicles) {
  if (!item.has(key)) return -1;
  const json& v = item.value.at(key);
  if (v.is_number_integer()) {
    const long long i = v.get<long long>();
    if (i < 0 || i >= static_cast<long long>(vehicles.size())) {
      item.fail(item.key_path(key), "no vehicle " + std::to_string(i) + " (there are " +
                                        std::to_string(vehicles.size()) + ")");
    }
    return static_cast<int>(i);
  }
  if (v.is_string()) {
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      if (vehicles[i] == v.get<std::string>()) return static_cast<int>(i);
    }
    item.fail(item.key_path(key), "no vehicle named '" + v.get<std::string>() + "'");
  }
  item.fail(item.key_path(key), "expected a vehicle name or index");
}

json read_criteria(const JsonAt& s, const std::vector<std::string>& vehicles, int vehicle_default,
                   std::map<std::pair<int, std::string>, json>& series_limits) {
  json out = json::array();
  for (const JsonAt& c : s.objects("criteria")) {
    const auto name = c.string("name");
    if (!name) c.fail(c.key_path("name"), "missing (every criterion has a name)");
    const auto passed = c.boolean("passed");
    if (!passed) c.fail(c.key_path("passed"), "missing (true or false)");
    int v = vehicle_index(c, "vehicle", vehicles);
    if (v < 0) v = vehicle_default;
    json value = nullptr;
    if (c.has("value")) {
      value = c.value.at("value").is_string() ? json(*c.string("value")) : json(*c.number("value"));
    }
    const auto limit = c.number("limit");
    const std::string unit = c.string("unit").value_or("");
    const std::string comparison = c.string("comparison").value_or(limit ? "<=" : "");
    out.push_back(criterion(*name, v >= 0 ? json(v) : json(nullptr), value,
                            limit ? json(*limit) : json(nullptr), comparison, unit, *passed));
    if (const auto series = c.string("series"); series && limit) {
      // Angles are plotted in degrees; criteria state them in radians.
      const double scale = *series == "attitude_error" || *series == "tilt" ? kDeg : 1.0;
      series_limits[{v, *series}].push_back(hline(*limit * scale, *name + " limit"));
    }
  }
  return out;
}

json read_world_json(const JsonAt& w) {
  if (!w.value.is_object()) w.fail("", "expected an object (bounds, boxes, polytopes, windows)");
  json out = json::object();
  if (w.has("bounds")) {
    const JsonAt b = w.at("bounds");
    const auto lo = b.vector3("min"), hi = b.vector3("max");
    if (!lo || !hi) b.fail(b.path, "needs min and max");
    for (int i = 0; i < 3; ++i) {
      if (!((*lo)[i] < (*hi)[i])) b.fail(b.key_path("max"), "must exceed min on every axis");
    }
    out["bounds"] = {{"min", *lo}, {"max", *hi}};
  }
  json boxes = json::array();
  for (const JsonAt& b : w.objects("boxes")) {
    const auto lo = b.vector3("min"), hi = b.vector3("max");
    if (!lo || !hi) b.fail(b.path, "needs min and max");
    for (int i = 0; i < 3; ++i) {
      if (!((*lo)[i] < (*hi)[i])) b.fail(b.key_path("max"), "must exceed min on every axis");
    }
    boxes.push_back({{"min", *lo}, {"max", *hi}, {"name", b.string("name").value_or("")}});
  }
  json polytopes = json::array();
  for (const JsonAt& p : w.objects("polytopes")) {
    const auto d = p.numbers("offsets");
    if (!p.has("normals") || !p.value.at("normals").is_array() || !d) {
      p.fail(p.path, "needs normals [[nx, ny, nz], ...] and offsets [d, ...] (n . x <= d)");
    }
    const JsonAt normals = p.at("normals");
    if (normals.value.size() != d->size() || d->size() < 4) {
      p.fail(p.key_path("offsets"), "needs one offset per normal and at least 4 half-spaces");
    }
    json n = json::array();
    for (std::size_t i = 0; i < d->size(); ++i) {
      const JsonAt ni = normals.at(i);
      if (!ni.value.is_array() || ni.value.size() != 3) ni.fail(ni.path, "expected [nx, ny, nz]");
      std::vector<double> v;
      for (const auto& x : ni.value) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) ni.fail(ni.path, "expected numbers");
        v.push_back(x.get<double>());
      }
      if (!(std::hypot(v[0], v[1], v[2]) > 0.0)) ni.fail(ni.path, "must not be zero");
      n.push_back(v);
    }
    polytopes.push_back({{"normals", n}, {"offsets", *d}, {"name", p.string("name").value_or("")}});
  }
  json windows = json::array();
  for (const JsonAt& win : w.objects("windows")) {
    const auto c = win.vector3("center"), n = win.vector3("normal"), l = win.vector3("long_axis");
    if (!c || !n || !l) win.fail(win.path, "needs center, normal and long_axis");
    const Eigen::Vector3d nn((*n)[0], (*n)[1], (*n)[2]), ll((*l)[0], (*l)[1], (*l)[2]);
    if (!(nn.norm() > 0.0)) win.fail(win.key_path("normal"), "must not be zero");
    if (!(nn.normalized().cross(ll).norm() > 1e-6 * ll.norm()) || !(ll.norm() > 0.0)) {
      win.fail(win.key_path("long_axis"), "must not be zero or parallel to the normal");
    }
    json out_w = {{"center", *c},
                  {"normal", *n},
                  {"long_axis", *l},
                  {"name", win.string("name").value_or("")}};
    const std::pair<const char*, double> sizes[] = {
        {"long_side", 0.0}, {"short_side", 0.0}, {"thickness", 0.02}, {"frame_width", 0.04}};
    for (const auto& [key, fallback] : sizes) {
      const auto v = win.number(key);
      if (!v && fallback == 0.0) win.fail(win.key_path(key), "missing (m)");
      if (v && !(*v > 0.0)) win.fail(win.key_path(key), "must be positive (m)");
      out_w[key] = v.value_or(fallback);
    }
    if (*win.number("short_side") > *win.number("long_side")) {
      win.fail(win.key_path("short_side"), "must not exceed long_side");
    }
    windows.push_back(out_w);
  }
  out["boxes"] = boxes;
  out["polytopes"] = polytopes;
  out["windows"] = windows;
  return out;
}

// The criteria a summary states by its keys (fly, plan): feasibility and divergence.
void standard_criteria(const JsonAt& s, json& criteria) {
  if (const auto feasible = s.boolean("feasible")) {
    const std::string vehicle = s.string("vehicle").value_or("vehicle");
    criteria.push_back(criterion("within the " + vehicle + "'s limits (flatness map)", nullptr,
                                 s.string("feasibility").value_or(*feasible ? "yes" : "no"),
                                 nullptr, "", "", *feasible));
  }
  if (const auto diverged = s.boolean("diverged")) {
    criteria.push_back(criterion("did not diverge", nullptr,
                                 *diverged ? s.string("message").value_or("diverged") : "no",
                                 nullptr, "", "", !*diverged));
  }
}

}  // namespace flatflight::io::detail

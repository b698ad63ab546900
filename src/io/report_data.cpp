// The report's data: a run folder read per the input contract (docs/report.md) and turned
// into the JSON the front-end and the figures script draw. Derived display quantities
// (norms, tilt and Z-X-Y angles from the log's quaternion, the fraction of samples at a
// limit) are named as such; every other number is the run's own, rounded for display.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/report.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "report_inputs.hpp"

namespace flatflight::io {

int ReportTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

ReportKind parse_report_kind(std::string_view name) {
  if (name == "fly") return ReportKind::kFly;
  if (name == "plan") return ReportKind::kPlan;
  if (name == "basin") return ReportKind::kBasin;
  if (name == "run") return ReportKind::kRun;
  throw InputError("kind", "expected fly, plan, basin or run, got '" + std::string(name) + "'");
}

const char* to_string(ReportKind kind) {
  switch (kind) {
    case ReportKind::kFly:
      return "fly";
    case ReportKind::kPlan:
      return "plan";
    case ReportKind::kBasin:
      return "basin";
    case ReportKind::kRun:
      return "run";
    case ReportKind::kAuto:
      break;
  }
  return "auto";
}

std::vector<std::size_t> min_max_indices(const std::vector<double>& values, std::size_t buckets) {
  const std::size_t n = values.size();
  std::vector<std::size_t> out;
  if (n <= 2 * buckets + 2 || buckets == 0) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  out.reserve(2 * buckets + 2);
  out.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets, end = (b + 1) * n / buckets;
    std::size_t lo = begin, hi = begin;
    for (std::size_t i = begin + 1; i < end; ++i) {
      if (values[i] < values[lo]) lo = i;
      if (values[i] > values[hi]) hi = i;
    }
    const std::size_t first = std::min(lo, hi), second = std::max(lo, hi);
    if (first != out.back()) out.push_back(first);
    if (second != out.back()) out.push_back(second);
  }
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using detail::add_metrics;
using detail::criterion;
using detail::details_of;
using detail::JsonAt;
using detail::read_criteria;
using detail::read_world_json;
using detail::standard_criteria;
using detail::vehicle_index;

constexpr double kUnlimited = 1e299;  // model::Limits uses 1e300 for "no limit"
using detail::hline;
using detail::kDeg;

// Display rounding: `digits` significant digits, so the page stays small.
double rounded(double v, int digits) {
  if (v == 0.0 || !std::isfinite(v)) return 0.0;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

json rounded_array(const std::vector<double>& v, const std::vector<std::size_t>& idx, int digits,
                   double scale = 1.0) {
  json a = json::array();
  for (const std::size_t i : idx) a.push_back(rounded(v[i] * scale, digits));
  return a;
}

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// ---- plot specs --------------------------------------------------------------------------

struct Plots {
  std::size_t buckets;

  json trace(const std::string& name, const std::vector<double>& t, const std::vector<double>& v,
             const std::string& color, double scale = 1.0,
             const std::string& dash = "solid") const {
    const auto idx = min_max_indices(v, buckets);
    return {{"name", name},
            {"mode", "lines"},
            {"x", rounded_array(t, idx, 9)},
            {"y", rounded_array(v, idx, 7, scale)},
            {"color", color},
            {"dash", dash}};
  }
};

json plot(const std::string& id, const std::string& title, const std::string& y_label, json traces,
          json hlines = json::array()) {
  return {{"id", id},
          {"title", title},
          {"type", "time"},
          {"x_label", "time (s)"},
          {"y_label", y_label},
          {"traces", std::move(traces)},
          {"hlines", std::move(hlines)}};
}

const std::vector<double>& column(const ReportTable& t, int c) {
  return t.columns[static_cast<std::size_t>(c)];
}

std::vector<double> norm3(const ReportTable& t, int a, int b, int c) {
  std::vector<double> out(t.rows());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k] = std::sqrt(column(t, a)[k] * column(t, a)[k] + column(t, b)[k] * column(t, b)[k] +
                       column(t, c)[k] * column(t, c)[k]);
  }
  return out;
}

// Columns a, a+1, a+2 when the names are given in that order.
int triple(const ReportTable& t, const char* x, const char* y, const char* z) {
  const int a = t.find(x);
  return a >= 0 && t.find(y) == a + 1 && t.find(z) == a + 2 ? a : -1;
}

// Tilt (angle of b3 from e3) and Z-X-Y angles of the log's quaternions, rad.
struct Attitudes {
  std::vector<double> roll, pitch, yaw, tilt;
};
Attitudes attitudes(const ReportTable& t, int q) {
  Attitudes a;
  const std::size_t n = t.rows();
  a.roll.resize(n), a.pitch.resize(n), a.yaw.resize(n), a.tilt.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector4d wxyz(column(t, q)[k], column(t, q + 1)[k], column(t, q + 2)[k],
                               column(t, q + 3)[k]);
    if (!(wxyz.norm() > 0.0)) {
      throw InputError("qw", "zero quaternion at t = " + g(column(t, 0)[k]) + " s", t.source);
    }
    const Eigen::Matrix3d R = math::rotation_from_quaternion_wxyz(wxyz);
    const math::EulerZXY e = math::euler_zxy_from_rotation(R);
    a.roll[k] = e.roll, a.pitch[k] = e.pitch, a.yaw[k] = e.yaw;
    a.tilt[k] = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  }
  return a;
}

// ---- vehicles ----------------------------------------------------------------------------

struct VehicleInfo {
  std::string name;
  std::optional<model::Vehicle> model;  // from a preset, for geometry and limits
  std::string color;                    // optional override
};

json geometry_json(const VehicleInfo& v, int rotor_count) {
  json rotors = json::array();
  double rotor_radius = 0.0, body_height = 0.0, tip = 0.0;
  if (v.model) {
    const model::VehicleParams& p = v.model->params();
    for (const auto& r : p.rotors) {
      rotors.push_back({r.position_B.x(), r.position_B.y(), r.position_B.z(), r.spin});
    }
    rotor_radius = p.rotor_radius, body_height = p.body_height, tip = p.tip_to_tip;
  }
  if (rotors.empty()) {  // no preset: an X layout with 10 cm arms, drawn as such
    const int n = std::max(rotor_count, 4);
    for (int i = 0; i < n; ++i) {
      const double a = M_PI / 4.0 + 2.0 * M_PI * i / n;
      rotors.push_back({0.1 * std::cos(a), 0.1 * std::sin(a), 0.0, i % 2 == 0 ? 1 : -1});
    }
    rotor_radius = 0.05, body_height = 0.04, tip = 0.3;
  }
  if (!(rotor_radius > 0.0)) rotor_radius = 0.2 * tip;
  if (!(body_height > 0.0)) body_height = 0.15 * tip;
  return {{"rotors", rotors},
          {"rotor_radius", rotor_radius},
          {"body_height", body_height},
          {"tip_to_tip", tip},
          {"preset", v.model ? v.model->name() : std::string()}};
}

std::optional<model::Vehicle> preset_or_note(const std::string& name, double scale,
                                             std::vector<std::string>& notes) {
  if (name.empty()) return std::nullopt;
  try {
    return model::Vehicle(model::scale_geometrically(model::preset_params(name), scale));
  } catch (const InputError&) {
    notes.push_back("vehicle '" + name +
                    "' is not a preset: drawn as a generic X quadrotor, no vehicle limits shown");
    return std::nullopt;
  }
}

// ---- the builder -------------------------------------------------------------------------

class Builder {
 public:
  Builder(const fs::path& dir, const ReportOptions& options) : dir_(dir), options_(options) {
    plots_.buckets = options.plot_buckets;
  }

  json build();

 private:
  fs::path dir_;
  const ReportOptions& options_;
  Plots plots_{};
  json summary_ = json::object();
  std::string summary_file_;
  std::vector<std::string> notes_;
  std::vector<VehicleInfo> vehicles_;
  json out_ = json::object();
  json metrics_ = json::array();
  json criteria_ = json::array();
  json limits_reached_ = json::array();
  json groups_ = json::array();
  std::map<std::pair<int, std::string>, json> series_limits_;

  JsonAt summary() const { return {summary_, "", summary_file_}; }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& v : vehicles_) n.push_back(v.name);
    return n;
  }
  bool exists(const std::string& name) const { return fs::is_regular_file(dir_ / name); }
  ReportKind infer_kind() const;
  void read_summary();
  void read_world();
  void read_events(double t_end);
  void fly_or_run(ReportKind kind);
  json vehicle_from_log(int index, const ReportTable& log, json& overview);
  void plan();
  void basin();
  void knots_from_trajectory(const fs::path& path);
};

ReportKind Builder::infer_kind() const {
  if (options_.kind != ReportKind::kAuto) return options_.kind;
  if (const auto k = summary().string("kind")) {
    try {
      return parse_report_kind(*k);
    } catch (const InputError& e) {
      summary().fail("kind", e.message());
    }
  }
  if (exists("trials.csv")) return ReportKind::kBasin;
  if (summary_.contains("vehicles")) return ReportKind::kRun;
  if (exists("log.csv")) return ReportKind::kFly;
  if (options_.flat_samples) return ReportKind::kPlan;
  throw InputError("dir",
                   "nothing to report: no summary.json with \"kind\" or \"vehicles\", no log.csv, "
                   "no trials.csv (docs/report.md lists what a run folder holds)",
                   dir_.string());
}

void Builder::read_summary() {
  if (options_.summary_json) {
    summary_file_ = "summary";
    try {
      summary_ = json::parse(*options_.summary_json);
    } catch (const json::parse_error& e) {
      throw InputError("summary", std::string("not JSON: ") + e.what());
    }
  } else if (exists("summary.json")) {
    summary_file_ = (dir_ / "summary.json").string();
    summary_ = detail::read_report_json(dir_ / "summary.json");
  } else {
    notes_.push_back("no summary.json: no criteria or metrics to show");
  }
  if (!summary_.is_object()) summary().fail("", "expected a JSON object");
}

void Builder::read_world() {
  if (options_.world) {
    const json w = detail::read_report_json(*options_.world);
    out_["world"] = read_world_json(JsonAt{w, "", options_.world->string()});
  } else if (exists("world.json")) {
    const json w = detail::read_report_json(dir_ / "world.json");
    out_["world"] = read_world_json(JsonAt{w, "", (dir_ / "world.json").string()});
  } else if (summary().has("world")) {
    out_["world"] = read_world_json(summary().at("world"));
  } else {
    out_["world"] = nullptr;
  }
}

void Builder::read_events(double t_end) {
  const JsonAt s = summary();
  json phases = json::array();
  for (const JsonAt& p : s.objects("phases")) {
    const auto name = p.string("name");
    const auto start = p.number("start"), end = p.number("end");
    if (!name) p.fail(p.key_path("name"), "missing");
    if (!start) p.fail(p.key_path("start"), "missing (s)");
    const double e = end.value_or(t_end);
    if (!(e >= *start)) p.fail(p.key_path("end"), "must not be before start");
    phases.push_back({{"vehicle", vehicle_index(p, "vehicle", names())},
                      {"name", *name},
                      {"start", *start},
                      {"end", e}});
  }
  json contacts = json::array();
  for (const JsonAt& c : s.objects("contacts")) {
    const auto time = c.number("time");
    if (!time) c.fail(c.key_path("time"), "missing (s)");
    json who = json::array();
    std::string label;
    if (c.has("vehicles")) {
      const JsonAt v = c.at("vehicles");
      if (!v.value.is_array() || v.value.empty() || v.value.size() > 2) {
        v.fail(v.path, "expected [a] or [a, b] (names or indices; \"ground\")");
      }
      for (std::size_t i = 0; i < v.value.size(); ++i) {
        const json& e = v.value[i];
        int index = -1;
        if (e.is_string() && e.get<std::string>() == "ground") {
          index = -1;
        } else {
          const json wrapper = {{"vehicle", e}};
          index = vehicle_index(JsonAt{wrapper, v.path + "[" + std::to_string(i) + "]", v.file},
                                "vehicle", names());
        }
        who.push_back(index);
        label +=
            (label.empty() ? "" : " / ") +
            (index < 0 ? std::string("ground") : vehicles_[static_cast<std::size_t>(index)].name);
      }
    }
    json item = {{"time", *time}, {"vehicles", who}, {"label", label}};
    for (const char* key : {"point", "normal", "impulse"}) {
      if (const auto v = c.vector3(key)) item[key] = *v;
    }
    if (const auto v = c.number("relative_speed")) item["relative_speed"] = *v;
    contacts.push_back(item);
  }
  out_["phases"] = phases;
  out_["contacts"] = contacts;
}

void Builder::knots_from_trajectory(const fs::path& path) {
  const trajectory::PiecewisePolynomial traj = read_trajectory(path);
  json knots = json::array();
  for (int i = 0; i <= traj.piece_count(); ++i) {
    const double t = traj.start_time(i);
    const Eigen::VectorXd p = traj.evaluate(t);
    knots.push_back({{"t", t}, {"position", {p[0], p[1], p[2]}}});
  }
  out_["waypoints"] = knots;
}

struct VehicleLimits {
  double speed_min = 0.0, speed_max = kUnlimited * 10;                 // rotor speeds, rad/s
  double force_min = 0.0, force_max = kUnlimited * 10;                 // per rotor, N
  double thrust_min = 0.0, thrust_max = kUnlimited * 10, hover = 0.0;  // N
  double body_rate = kUnlimited * 10, tilt = kUnlimited * 10, speed = kUnlimited * 10;
  bool known = false;
};

VehicleLimits limits_of(const std::optional<model::Vehicle>& v) {
  VehicleLimits l;
  if (!v) return l;
  l.known = true;
  l.speed_min = 1e300, l.speed_max = 0.0;
  for (int i = 0; i < v->rotor_count(); ++i) {
    l.speed_min = std::min(l.speed_min, v->rotor(i).min_speed);
    l.speed_max = std::max(l.speed_max, v->rotor(i).max_speed);
  }
  l.force_min = v->force_min().minCoeff(), l.force_max = v->force_max().maxCoeff();
  l.thrust_min = v->force_min().sum(), l.thrust_max = v->force_max().sum();
  l.hover = v->hover_thrust();
  l.body_rate = v->params().limits.max_body_rate;
  l.tilt = v->params().limits.max_tilt;
  l.speed = v->params().limits.max_speed;
  return l;
}

bool limited(double v) {
  return v < kUnlimited;
}

json reached(int vehicle, const std::string& label, double value, double limit,
             const std::string& unit, bool at_or_above, const std::string& note,
             double scale = 1.0) {
  const bool has_limit = limited(std::abs(limit));
  const bool hit = has_limit && (at_or_above ? value >= limit * (1.0 - 1e-9) - 1e-12
                                             : value <= limit * (1.0 + 1e-9) + 1e-12);
  return {{"vehicle", vehicle},
          {"label", label},
          {"value", value * scale},
          {"limit", has_limit ? json(limit * scale) : json(nullptr)},
          {"unit", unit},
          {"reached", hit},
          {"note", note}};
}

std::string percent(std::size_t count, std::size_t total) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g%% of samples at the limit",
                total ? 100.0 * static_cast<double>(count) / static_cast<double>(total) : 0.0);
  return buf;
}

json replay_frames(const ReportTable& log, int t, int p, int q, const std::vector<int>& rotors,
                   std::size_t max_frames) {
  const std::size_t n = log.rows();
  const std::size_t stride =
      std::max<std::size_t>(1, (n + max_frames - 1) / std::max<std::size_t>(max_frames, 1));
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < n; k += stride) idx.push_back(k);
  if (!idx.empty() && idx.back() != n - 1) idx.push_back(n - 1);
  json pos = json::array(), quat = json::array(), speeds = json::array(), times = json::array();
  for (const std::size_t k : idx) {
    times.push_back(rounded(column(log, t)[k], 9));
    for (int i = 0; i < 3; ++i) pos.push_back(rounded(column(log, p + i)[k], 7));
    for (int i = 0; i < 4; ++i) {
      quat.push_back(q >= 0 ? rounded(column(log, q + i)[k], 6) : (i == 0 ? 1.0 : 0.0));
    }
    for (const int r : rotors) speeds.push_back(rounded(column(log, r)[k], 4));
  }
  return {{"t", times},
          {"position", pos},
          {"quaternion", quat},
          {"rotor_speed", speeds},
          {"rotors", rotors.size()}};
}

// The 3D path: the minimum and maximum of each coordinate per bucket (so no turning point
// is cut), as one index set.
json path_json(const ReportTable& log, int t, int p, std::size_t buckets) {
  std::vector<std::size_t> idx;
  for (int i = 0; i < 3; ++i) {
    const auto a = min_max_indices(column(log, p + i), buckets);
    idx.insert(idx.end(), a.begin(), a.end());
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return {{"t", rounded_array(column(log, t), idx, 9)},
          {"x", rounded_array(column(log, p), idx, 7)},
          {"y", rounded_array(column(log, p + 1), idx, 7)},
          {"z", rounded_array(column(log, p + 2), idx, 7)}};
}

// A trace of the overview plots: another plot's trace, by reference (the page resolves it),
// so that its samples are not written twice.
json overview_ref(const char* plot_kind, const std::string& plot_id, int trace,
                  const std::string& name, int vehicle) {
  return {{"plot", plot_kind},
          {"trace",
           {{"ref", {{"plot", plot_id}, {"trace", trace}}},
            {"name", name},
            {"color", "v" + std::to_string(vehicle)},
            {"dash", "solid"}}}};
}

int quaternion_columns(const ReportTable& log) {
  const int q = log.find("qw");
  return q >= 0 && log.find("qx") == q + 1 && log.find("qy") == q + 2 && log.find("qz") == q + 3
             ? q
             : -1;
}

json Builder::vehicle_from_log(int index, const ReportTable& log, json& overview) {
  const VehicleInfo& info = vehicles_[static_cast<std::size_t>(index)];
  const int t = log.find("t");
  if (t != 0) throw InputError("t", "the first column must be t (s)", log.source, 1);
  const int p = triple(log, "x", "y", "z");
  if (p < 0)
    throw InputError("x", "columns x, y, z (m) are required, in that order", log.source, 1);
  const std::vector<double>& time = column(log, t);
  for (std::size_t k = 1; k < time.size(); ++k) {
    if (!(time[k] >= time[k - 1])) {
      throw InputError("t", "decreases at data row " + std::to_string(k + 1), log.source);
    }
  }
  const int q = quaternion_columns(log);
  std::vector<int> rotors, commands;
  for (int i = 1; i <= 8; ++i) {
    const int a = log.find("w" + std::to_string(i));
    if (a < 0) break;
    rotors.push_back(a);
    commands.push_back(log.find("w" + std::to_string(i) + "_cmd"));
  }
  const std::string vtag = "v" + std::to_string(index);
  json v = {{"name", info.name},
            {"color", info.color},
            {"geometry", geometry_json(info, static_cast<int>(rotors.size()))},
            {"replay", replay_frames(log, t, p, q, rotors, options_.max_frames)},
            {"path", path_json(log, t, p, options_.plot_buckets)},
            {"log", fs::path(log.source).filename().string()},
            {"samples", log.rows()}};
  if (const int r = triple(log, "x_ref", "y_ref", "z_ref"); r >= 0) {
    v["reference"] = path_json(log, t, r, options_.plot_buckets);
  }
  if (log.rows() == 0) return v;

  const VehicleLimits lim = limits_of(info.model);
  const auto limits_for = [&](const std::string& series) {
    const auto it = series_limits_.find({index, series});
    const auto all = series_limits_.find({-1, series});
    json h = json::array();
    if (it != series_limits_.end()) h.insert(h.end(), it->second.begin(), it->second.end());
    if (all != series_limits_.end()) h.insert(h.end(), all->second.begin(), all->second.end());
    return h;
  };
  json plots = json::array();
  std::vector<std::string> plotted = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
  {
    json tr = json::array();
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
      tr.push_back(plots_.trace(axes[i], time, column(log, p + i), "c" + std::to_string(i)));
    if (const int r = triple(log, "x_ref", "y_ref", "z_ref"); r >= 0) {
      for (int i = 0; i < 3; ++i) {
        tr.push_back(plots_.trace(std::string(axes[i]) + " reference", time, column(log, r + i),
                                  "c" + std::to_string(i), 1.0, "dash"));
      }
      plotted.insert(plotted.end(), {"x_ref", "y_ref", "z_ref"});
    }
    plots.push_back(plot(vtag + "-position", "Position (flown, and reference dashed)",
                         "position (m)", tr, limits_for("position")));
  }
  if (const int e = log.find("position_error"); e >= 0) {
    json tr = json::array(
        {plots_.trace("|p - p_ref|", time, column(log, e), "v" + std::to_string(index))});
    overview.push_back(
        overview_ref("position_error", vtag + "-position-error", 0, info.name, index));
    plots.push_back(plot(vtag + "-position-error", "Position error", "position error (m)", tr,
                         limits_for("position_error")));
    plotted.push_back("position_error");
  }
  std::optional<Attitudes> att;
  if (q >= 0) {
    att = attitudes(log, q);
    json tr = json::array({plots_.trace("roll", time, att->roll, "c0", kDeg),
                           plots_.trace("pitch", time, att->pitch, "c1", kDeg),
                           plots_.trace("yaw", time, att->yaw, "c2", kDeg),
                           plots_.trace("tilt", time, att->tilt, "c3", kDeg, "dot")});
    json h = limits_for("tilt");
    if (limited(lim.tilt)) h.push_back(hline(lim.tilt * kDeg, "max tilt"));
    plots.push_back(plot(vtag + "-attitude",
                         "Attitude: Z-X-Y angles and tilt, from the log's quaternion",
                         "angle (deg)", tr, h));
    overview.push_back(overview_ref("tilt", vtag + "-attitude", 3, info.name, index));
  }
  if (const int e = log.find("attitude_error"); e >= 0) {
    json tr = json::array(
        {plots_.trace("attitude error", time, column(log, e), "v" + std::to_string(index), kDeg)});
    plots.push_back(plot(vtag + "-attitude-error", "Attitude error (angle of R_des^T R)",
                         "attitude error (deg)", tr, limits_for("attitude_error")));
    plotted.push_back("attitude_error");
  }
  std::vector<double> rate_norm;
  if (const int w = triple(log, "wx", "wy", "wz"); w >= 0) {
    rate_norm = norm3(log, w, w + 1, w + 2);
    json tr = json::array({plots_.trace("p (wx)", time, column(log, w), "c0"),
                           plots_.trace("q (wy)", time, column(log, w + 1), "c1"),
                           plots_.trace("r (wz)", time, column(log, w + 2), "c2"),
                           plots_.trace("|w|", time, rate_norm, "c3", 1.0, "dot")});
    json h = limits_for("body_rate");
    if (limited(lim.body_rate)) h.push_back(hline(lim.body_rate, "max |w|"));
    plots.push_back(
        plot(vtag + "-body-rates", "Body rates (body frame)", "body rate (rad/s)", tr, h));
    plotted.insert(plotted.end(), {"wx", "wy", "wz"});
  }
  if (const int u = log.find("thrust"); u >= 0) {
    json tr =
        json::array({plots_.trace("thrust u1", time, column(log, u), "v" + std::to_string(index))});
    json h = limits_for("thrust");
    if (lim.known) {
      h.push_back(hline(lim.thrust_max, "max thrust"));
      if (lim.thrust_min > 0.0) h.push_back(hline(lim.thrust_min, "min thrust"));
      h.push_back(hline(lim.hover, "hover (m g)", "guide", "dot"));
    }
    plots.push_back(plot(vtag + "-thrust", "Collective thrust (from the rotors' actual speeds)",
                         "thrust (N)", tr, h));
    plotted.push_back("thrust");
  }
  if (!rotors.empty()) {
    json tr = json::array();
    for (std::size_t i = 0; i < rotors.size(); ++i) {
      const std::string c = "c" + std::to_string(i);
      tr.push_back(plots_.trace("w" + std::to_string(i + 1), time, column(log, rotors[i]), c));
      plotted.push_back(log.names[static_cast<std::size_t>(rotors[i])]);
    }
    for (std::size_t i = 0; i < rotors.size(); ++i) {
      if (commands[i] < 0) continue;
      tr.push_back(plots_.trace("w" + std::to_string(i + 1) + " commanded", time,
                                column(log, commands[i]), "c" + std::to_string(i), 1.0, "dash"));
      plotted.push_back(log.names[static_cast<std::size_t>(commands[i])]);
    }
    json h = limits_for("rotor_speed");
    if (lim.known) {
      h.push_back(hline(lim.speed_max, "max rotor speed"));
      if (lim.speed_min > 0.0) h.push_back(hline(lim.speed_min, "min rotor speed"));
    }
    plots.push_back(plot(vtag + "-rotors", "Rotor speeds: actual (solid) and commanded (dashed)",
                         "rotor speed (rad/s)", tr, h));
  }
  {
    json tr = json::array();
    int c = 0;
    for (std::size_t k = 0; k < log.names.size(); ++k) {
      const std::string& n = log.names[k];
      if (n.size() > 7 && n.compare(n.size() - 7, 7, "_margin") == 0) {
        tr.push_back(plots_.trace(n, time, log.columns[k], "c" + std::to_string(c++)));
        plotted.push_back(n);
      }
    }
    if (!tr.empty()) {
      plots.push_back(
          plot(vtag + "-margins", "Basin-guarantee margins (positive: inside the guaranteed basin)",
               "margin", tr, json::array({hline(0.0, "guarantee boundary", "limit", "solid")})));
    }
  }
  std::vector<double> speed;
  if (const int vx = triple(log, "vx", "vy", "vz"); vx >= 0) {
    speed = norm3(log, vx, vx + 1, vx + 2);
    json tr = json::array({plots_.trace("|v|", time, speed, "v" + std::to_string(index))});
    json h = limits_for("speed");
    if (limited(lim.speed)) h.push_back(hline(lim.speed, "max speed"));
    plots.push_back(plot(vtag + "-speed", "Speed", "speed (m/s)", tr, h));
    overview.push_back(overview_ref("speed", vtag + "-speed", 0, info.name, index));
    plotted.insert(plotted.end(), {"vx", "vy", "vz"});
  }
  for (const char* skip : {"mx", "my", "mz", "yaw_ref"}) plotted.push_back(skip);
  std::string unplotted;
  for (const auto& n : log.names) {
    if (std::find(plotted.begin(), plotted.end(), n) == plotted.end())
      unplotted += (unplotted.empty() ? "" : ", ") + n;
  }
  if (!unplotted.empty())
    notes_.push_back(fs::path(log.source).filename().string() +
                     ": columns not plotted: " + unplotted);
  groups_.push_back({{"id", vtag}, {"title", info.name}, {"vehicle", index}, {"plots", plots}});

  // Limits reached, over the whole log.
  const std::size_t n = log.rows();
  const auto max_of = [](const std::vector<double>& a) {
    return *std::max_element(a.begin(), a.end());
  };
  if (!rotors.empty()) {
    double top = 0.0, top_cmd = 0.0, bottom_cmd = 1e300;
    std::size_t at_max = 0, cmd_max = 0, cmd_min = 0;
    for (std::size_t k = 0; k < n; ++k) {
      bool a = false, cm = false, cn = false;
      for (std::size_t i = 0; i < rotors.size(); ++i) {
        const double w = column(log, rotors[i])[k];
        top = std::max(top, w);
        a = a || (lim.known && w >= lim.speed_max * (1.0 - 1e-9));
        if (commands[i] >= 0) {
          const double c = column(log, commands[i])[k];
          top_cmd = std::max(top_cmd, c), bottom_cmd = std::min(bottom_cmd, c);
          cm = cm || (lim.known && c >= lim.speed_max * (1.0 - 1e-9));
          cn = cn || (lim.known && c <= lim.speed_min * (1.0 + 1e-9) + 1e-12);
        }
      }
      at_max += a, cmd_max += cm, cmd_min += cn;
    }
    limits_reached_.push_back(reached(index, "rotor speed, actual (max)", top,
                                      lim.known ? lim.speed_max : 1e300, "rad/s", true,
                                      percent(at_max, n)));
    if (commands[0] >= 0) {
      limits_reached_.push_back(reached(index, "rotor speed, commanded (max)", top_cmd,
                                        lim.known ? lim.speed_max : 1e300, "rad/s", true,
                                        percent(cmd_max, n)));
      limits_reached_.push_back(reached(index, "rotor speed, commanded (min)", bottom_cmd,
                                        lim.known ? lim.speed_min : -1e300, "rad/s", false,
                                        percent(cmd_min, n)));
    }
  }
  if (const int u = log.find("thrust"); u >= 0) {
    limits_reached_.push_back(reached(index, "thrust (max)", max_of(column(log, u)),
                                      lim.known ? lim.thrust_max : 1e300, "N", true, ""));
  }
  if (!rate_norm.empty()) {
    limits_reached_.push_back(
        reached(index, "body rate |w| (max)", max_of(rate_norm), lim.body_rate, "rad/s", true, ""));
  }
  if (att) {
    limits_reached_.push_back(reached(index, "tilt, from the quaternion (max)", max_of(att->tilt),
                                      lim.tilt, "deg", true, "", kDeg));
  }
  if (!speed.empty()) {
    limits_reached_.push_back(
        reached(index, "speed |v| (max)", max_of(speed), lim.speed, "m/s", true, ""));
  }
  return v;
}

void Builder::fly_or_run(ReportKind kind) {
  const JsonAt s = summary();
  std::vector<std::string> log_files;
  if (kind == ReportKind::kRun && s.has("vehicles")) {
    for (const JsonAt& v : s.objects("vehicles")) {
      VehicleInfo info;
      info.name = v.string("name").value_or("vehicle " + std::to_string(vehicles_.size() + 1));
      info.color = v.string("color").value_or("");
      const std::string preset = v.string("preset").value_or(v.string("vehicle").value_or(""));
      info.model = preset_or_note(preset, v.number("scale").value_or(1.0), notes_);
      const auto log = v.string("log");
      if (!log)
        v.fail(v.key_path("log"), "missing (the vehicle's CSV log, relative to the run folder)");
      log_files.push_back(*log);
      vehicles_.push_back(info);
    }
  } else {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (e.is_regular_file() && n.rfind("log", 0) == 0 && e.path().extension() == ".csv")
        found.push_back(n);
    }
    std::sort(found.begin(), found.end());
    if (found.empty())
      throw InputError("dir", "no log.csv (nor log*.csv) to report", dir_.string());
    if (kind == ReportKind::kFly && std::find(found.begin(), found.end(), "log.csv") != found.end())
      found = {"log.csv"};
    for (const auto& f : found) {
      VehicleInfo info;
      info.name =
          found.size() == 1 ? s.string("vehicle").value_or("vehicle") : fs::path(f).stem().string();
      info.model =
          preset_or_note(s.string("vehicle").value_or(""), s.number("scale").value_or(1.0), notes_);
      log_files.push_back(f);
      vehicles_.push_back(info);
    }
  }
  criteria_ = read_criteria(s, names(), -1, series_limits_);
  standard_criteria(s, criteria_);
  add_metrics(summary_, nullptr, metrics_, {"version", "seed"});
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    if (s.has("vehicles")) {
      const JsonAt v = s.at("vehicles").at(i);
      if (v.has("metrics")) add_metrics(v.value.at("metrics"), static_cast<int>(i), metrics_);
      const json c = read_criteria(v, names(), static_cast<int>(i), series_limits_);
      criteria_.insert(criteria_.end(), c.begin(), c.end());
    }
  }
  json vehicles = json::array(), overview = json::array();
  double t0 = 1e300, t1 = -1e300;
  for (std::size_t i = 0; i < log_files.size(); ++i) {
    const fs::path path = dir_ / log_files[i];
    if (!fs::is_regular_file(path)) {
      throw InputError(s.has("vehicles") ? "vehicles[" + std::to_string(i) + "].log" : "log",
                       "no such file: " + path.string(), summary_file_);
    }
    const ReportTable log = detail::read_report_csv(path);
    vehicles.push_back(vehicle_from_log(static_cast<int>(i), log, overview));
    if (log.rows() > 0) {
      t0 = std::min(t0, log.columns[0].front());
      t1 = std::max(t1, log.columns[0].back());
    }
  }
  if (vehicles_.size() > 1) {
    struct Overview {
      const char* key;
      const char* title;
      const char* y;
    };
    const Overview kinds[] = {
        {"position_error", "Position error, every vehicle", "position error (m)"},
        {"tilt", "Tilt, every vehicle (from the quaternion)", "tilt (deg)"},
        {"speed", "Speed, every vehicle", "speed (m/s)"}};
    json plots = json::array();
    for (const auto& k : kinds) {
      json tr = json::array(), h = json::array();
      for (const auto& o : overview)
        if (o["plot"] == k.key) tr.push_back(o["trace"]);
      // The vehicles' criteria on this series, each limit once.
      for (const auto& [key, lines] : series_limits_) {
        if (key.second != k.key) continue;
        for (const auto& l : lines) {
          if (std::none_of(h.begin(), h.end(), [&](const json& e) { return e["y"] == l["y"]; }))
            h.push_back(l);
        }
      }
      if (!tr.empty()) plots.push_back(plot(std::string("all-") + k.key, k.title, k.y, tr, h));
    }
    if (!plots.empty())
      groups_.insert(
          groups_.begin(),
          json{{"id", "all"}, {"title", "All vehicles"}, {"vehicle", nullptr}, {"plots", plots}});
  }
  out_["vehicles"] = vehicles;
  out_["time_range"] = {t0 < 1e300 ? t0 : 0.0, t1 > -1e300 ? t1 : 0.0};
  read_events(t1 > -1e300 ? t1 : 0.0);
  const std::string traj = s.string("trajectory").value_or("trajectory.json");
  if (exists(traj)) knots_from_trajectory(dir_ / traj);
}

json xy_plot(const std::string& id, const std::string& title, const std::string& x_label,
             const std::string& y_label, json traces) {
  json p = plot(id, title, y_label, std::move(traces));
  p["type"] = "xy";
  p["x_label"] = x_label;
  return p;
}

int required_column(const ReportTable& t, const char* name) {
  const int c = t.find(name);
  if (c < 0) throw InputError(name, "required column missing", t.source, 1);
  return c;
}

void Builder::plan() {
  if (!options_.flat_samples) {
    throw InputError("dir",
                     "a plan report needs the trajectory sampled through the flatness map "
                     "(flatflight plan and flatflight report provide it)",
                     dir_.string());
  }
  const ReportTable& f = *options_.flat_samples;
  const JsonAt s = summary();
  VehicleInfo info;
  info.name = s.string("vehicle").value_or("crazyflie");
  info.model = preset_or_note(info.name, s.number("scale").value_or(1.0), notes_);
  vehicles_.push_back(info);
  criteria_ = read_criteria(s, names(), 0, series_limits_);
  standard_criteria(s, criteria_);
  add_metrics(summary_, nullptr, metrics_, {"version"});

  const int t = required_column(f, "t");
  const int p = triple(f, "x", "y", "z");
  if (t != 0 || p < 0) throw InputError("x", "samples need t, x, y, z first", f.source);
  const int q = quaternion_columns(f);
  json v = {{"name", info.name},
            {"color", ""},
            {"geometry", geometry_json(info, 4)},
            {"replay", replay_frames(f, t, p, q, {}, options_.max_frames)},
            {"path", path_json(f, t, p, options_.plot_buckets)},
            {"samples", f.rows()}};
  out_["vehicles"] = json::array({v});
  const std::vector<double>& time = column(f, t);
  out_["time_range"] = {time.empty() ? 0.0 : time.front(), time.empty() ? 0.0 : time.back()};
  const VehicleLimits lim = limits_of(info.model);

  json plots = json::array();
  struct Derivative {
    const char* x;
    const char* y;
    const char* z;
    const char* id;
    const char* title;
    const char* unit;
  };
  const Derivative ds[] = {
      {"vx", "vy", "vz", "speed", "Speed |v|", "speed (m/s)"},
      {"ax", "ay", "az", "acceleration", "Acceleration |a|", "acceleration (m/s^2)"},
      {"jx", "jy", "jz", "jerk", "Jerk |j|", "jerk (m/s^3)"},
      {"sx", "sy", "sz", "snap", "Snap |s|", "snap (m/s^4)"}};
  std::vector<double> speed;
  for (const auto& d : ds) {
    const int c = triple(f, d.x, d.y, d.z);
    if (c < 0) continue;
    const std::vector<double> n = norm3(f, c, c + 1, c + 2);
    json tr = json::array({plots_.trace(std::string("|") + d.id + "|", time, n, "v0"),
                           plots_.trace(d.x, time, column(f, c), "c0", 1.0, "dot"),
                           plots_.trace(d.y, time, column(f, c + 1), "c1", 1.0, "dot"),
                           plots_.trace(d.z, time, column(f, c + 2), "c2", 1.0, "dot")});
    json h = json::array();
    if (std::string(d.id) == "speed") {
      speed = n;
      if (limited(lim.speed)) h.push_back(hline(lim.speed, "max speed"));
    }
    plots.push_back(plot(std::string("plan-") + d.id, d.title, d.unit, tr, h));
  }
  std::vector<int> forces;
  for (int i = 1; i <= 8; ++i) {
    const int c = f.find("f" + std::to_string(i));
    if (c < 0) break;
    forces.push_back(c);
  }
  if (const int u = f.find("thrust"); u >= 0) {
    json h = json::array();
    if (lim.known) {
      h.push_back(hline(lim.thrust_max, "max thrust"));
      if (lim.thrust_min > 0.0) h.push_back(hline(lim.thrust_min, "min thrust"));
      h.push_back(hline(lim.hover, "hover (m g)", "guide", "dot"));
    }
    plots.push_back(plot("plan-thrust", "Thrust u1 from the flatness map", "thrust (N)",
                         json::array({plots_.trace("u1", time, column(f, u), "v0")}), h));
    limits_reached_.push_back(reached(0, "thrust (max)",
                                      *std::max_element(column(f, u).begin(), column(f, u).end()),
                                      lim.known ? lim.thrust_max : 1e300, "N", true, ""));
  }
  if (!forces.empty()) {
    json tr = json::array();
    double top = -1e300, bottom = 1e300;
    for (std::size_t i = 0; i < forces.size(); ++i) {
      tr.push_back(plots_.trace("f" + std::to_string(i + 1), time, column(f, forces[i]),
                                "c" + std::to_string(i)));
      const auto [lo, hi] =
          std::minmax_element(column(f, forces[i]).begin(), column(f, forces[i]).end());
      top = std::max(top, *hi), bottom = std::min(bottom, *lo);
    }
    json h = json::array();
    if (lim.known) {
      h.push_back(hline(lim.force_max, "max rotor force"));
      h.push_back(hline(lim.force_min, "min rotor force"));
    }
    plots.push_back(plot("plan-rotor-forces",
                         "Rotor forces from the flatness map (exact inverse allocation)",
                         "rotor force (N)", tr, h));
    limits_reached_.push_back(
        reached(0, "rotor force (max)", top, lim.known ? lim.force_max : 1e300, "N", true, ""));
    limits_reached_.push_back(reached(0, "rotor force (min)", bottom,
                                      lim.known ? lim.force_min : -1e300, "N", false, ""));
  }
  if (const int w = triple(f, "wx", "wy", "wz"); w >= 0) {
    const std::vector<double> n = norm3(f, w, w + 1, w + 2);
    json tr = json::array({plots_.trace("p (wx)", time, column(f, w), "c0"),
                           plots_.trace("q (wy)", time, column(f, w + 1), "c1"),
                           plots_.trace("r (wz)", time, column(f, w + 2), "c2"),
                           plots_.trace("|w|", time, n, "c3", 1.0, "dot")});
    json h = json::array();
    if (limited(lim.body_rate)) h.push_back(hline(lim.body_rate, "max |w|"));
    plots.push_back(
        plot("plan-body-rates", "Body rates from the flatness map", "body rate (rad/s)", tr, h));
    limits_reached_.push_back(reached(0, "body rate |w| (max)",
                                      *std::max_element(n.begin(), n.end()), lim.body_rate, "rad/s",
                                      true, ""));
  }
  if (q >= 0) {
    const Attitudes a = attitudes(f, q);
    json tr = json::array({plots_.trace("roll", time, a.roll, "c0", kDeg),
                           plots_.trace("pitch", time, a.pitch, "c1", kDeg),
                           plots_.trace("yaw", time, a.yaw, "c2", kDeg),
                           plots_.trace("tilt", time, a.tilt, "c3", kDeg, "dot")});
    json h = json::array();
    if (limited(lim.tilt)) h.push_back(hline(lim.tilt * kDeg, "max tilt"));
    plots.push_back(plot("plan-attitude", "Attitude from the flatness map: Z-X-Y angles and tilt",
                         "angle (deg)", tr, h));
    limits_reached_.push_back(reached(0, "tilt (max)",
                                      *std::max_element(a.tilt.begin(), a.tilt.end()), lim.tilt,
                                      "deg", true, "", kDeg));
  }
  if (!speed.empty()) {
    limits_reached_.push_back(reached(0, "speed |v| (max)",
                                      *std::max_element(speed.begin(), speed.end()), lim.speed,
                                      "m/s", true, ""));
  }
  groups_.push_back(
      {{"id", "plan"}, {"title", "Along the trajectory"}, {"vehicle", nullptr}, {"plots", plots}});
  read_events(time.empty() ? 0.0 : time.back());
  if (const auto traj = s.string("trajectory"); traj && !traj->empty() && exists(*traj)) {
    knots_from_trajectory(dir_ / *traj);
  }
}

json bins_trace(const JsonAt& s, const char* key, double scale, const std::string& color) {
  json x = json::array(), y = json::array(), width = json::array(), text = json::array();
  for (const JsonAt& b : s.objects(key)) {
    const auto lo = b.number("lower"), hi = b.number("upper"), n = b.number("trials"),
               c = b.number("converged");
    if (!lo || !hi || !n || !c) b.fail(b.path, "needs lower, upper, trials and converged");
    x.push_back(rounded(0.5 * (*lo + *hi) * scale, 7));
    width.push_back(rounded((*hi - *lo) * scale, 7));
    y.push_back(*n > 0 ? *c / *n : 0.0);
    text.push_back(g(*c) + " of " + g(*n) + " converged");
  }
  return {{"name", "converged fraction"},
          {"mode", "bar"},
          {"x", x},
          {"y", y},
          {"width", width},
          {"text", text},
          {"color", color}};
}

void Builder::basin() {
  const ReportTable trials = detail::read_report_csv(dir_ / "trials.csv");
  const int angle = required_column(trials, "angle"), omega = required_column(trials, "omega_norm"),
            converged = required_column(trials, "converged");
  const int guaranteed = trials.find("guaranteed");
  const JsonAt s = summary();
  add_metrics(
      summary_, nullptr, metrics_,
      {"seed", "scale", "tip_to_tip", "inequality_lambda_min", "inequality_k_R", "lambda_min_J"});
  criteria_ = read_criteria(s, names(), -1, series_limits_);
  out_["vehicles"] = json::array();
  out_["time_range"] = {0.0, 0.0};

  json plots = json::array();
  if (s.has("fraction_by_angle")) {
    json p = xy_plot("basin-by-angle", "Converged fraction against the initial attitude error",
                     "initial attitude error (deg)", "converged fraction",
                     json::array({bins_trace(s, "fraction_by_angle", kDeg, "c2")}));
    p["y_range"] = {0.0, 1.05};
    plots.push_back(p);
  }
  if (s.has("fraction_by_omega")) {
    json p = xy_plot("basin-by-omega", "Converged fraction against the initial angular speed",
                     "initial angular speed |w(0)| (rad/s)", "converged fraction",
                     json::array({bins_trace(s, "fraction_by_omega", 1.0, "c0")}));
    p["y_range"] = {0.0, 1.05};
    plots.push_back(p);
  }
  // The scatter: at most max_scatter trials per outcome, evenly strided, and every
  // counter-example (guaranteed, yet not converged).
  const std::size_t n = trials.rows();
  std::vector<std::size_t> conv, fail, guar, counter;
  for (std::size_t k = 0; k < n; ++k) {
    const bool c = column(trials, converged)[k] != 0.0;
    const bool gr = guaranteed >= 0 && column(trials, guaranteed)[k] != 0.0;
    (c ? conv : fail).push_back(k);
    if (gr) (c ? guar : counter).push_back(k);
  }
  const auto thin = [&](const std::vector<std::size_t>& idx) {
    if (idx.size() <= options_.max_scatter) return idx;
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < options_.max_scatter; ++i)
      out.push_back(idx[i * idx.size() / options_.max_scatter]);
    return out;
  };
  const auto markers = [&](const std::string& name, const std::vector<std::size_t>& idx,
                           const std::string& color, const std::string& symbol, int size) {
    const auto shown = thin(idx);
    std::string label =
        name + " (" + std::to_string(idx.size()) +
        (shown.size() < idx.size() ? ", " + std::to_string(shown.size()) + " shown" : "") + ")";
    return json{{"name", label},
                {"mode", "markers"},
                {"x", rounded_array(column(trials, angle), shown, 6, kDeg)},
                {"y", rounded_array(column(trials, omega), shown, 6)},
                {"color", color},
                {"symbol", symbol},
                {"size", size}};
  };
  json scatter = json::array(
      {markers("converged", conv, "good", "circle", 5), markers("failed", fail, "bad", "x", 6)});
  if (guaranteed >= 0) {
    scatter.push_back(markers("guaranteed", guar, "c2", "circle-open", 8));
    scatter.push_back(markers("guaranteed but failed", counter, "ink", "diamond", 9));
  }
  json boundary = json::array();
  if (s.has("guarantee_boundary")) {
    const JsonAt b = s.at("guarantee_boundary");
    const auto a = b.numbers("angle");
    if (!a) b.fail(b.key_path("angle"), "missing (rad)");
    const std::pair<const char*, const char*> curves[] = {
        {"tracking_omega", "tracking guarantee: Psi < 1, |e_w|^2 <= (2/lambda) k_R (1 - Psi)"},
        {"attitude_omega",
         "attitude-only guarantee: Psi < 2, |e_w|^2 <= (2/lambda) k_R (2 - Psi)"}};
    bool first = true;
    for (const auto& [key, name] : curves) {
      const auto w = b.numbers(key);
      if (!w) continue;
      if (w->size() != a->size()) b.fail(b.key_path(key), "needs one value per angle");
      json x = json::array(), y = json::array();
      for (std::size_t i = 0; i < a->size(); ++i)
        x.push_back(rounded((*a)[i] * kDeg, 7)), y.push_back(rounded((*w)[i], 7));
      boundary.push_back({{"name", name},
                          {"mode", "lines"},
                          {"x", x},
                          {"y", y},
                          {"color", "ink"},
                          {"dash", first ? "solid" : "dash"},
                          {"width", 2}});
      first = false;
    }
  } else {
    notes_.push_back("summary.json has no guarantee_boundary: the basin's boundary is not drawn");
  }
  json sc = scatter;
  sc.insert(sc.end(), boundary.begin(), boundary.end());
  json sp = xy_plot("basin-trials", "Trials: initial attitude error and angular speed",
                    "initial attitude error (deg)", "initial angular speed |w(0)| (rad/s)", sc);
  double wmax = 0.0;
  for (const double w : column(trials, omega)) wmax = std::max(wmax, w);
  if (s.has("options"))
    wmax = std::max(wmax, s.at("options").number("max_body_rate").value_or(0.0));
  sp["x_range"] = {0.0, 180.0};
  sp["y_range"] = {0.0, rounded(wmax * 1.02, 4)};
  plots.push_back(sp);
  // The map: the converged fraction on a grid of (angle, |w|) cells.
  {
    const int na = 18, nw = 12;
    std::vector<double> cells(na * nw, 0.0), counts(na * nw, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const int i = std::clamp(static_cast<int>(column(trials, angle)[k] / M_PI * na), 0, na - 1);
      const int j = std::clamp(
          static_cast<int>(wmax > 0 ? column(trials, omega)[k] / wmax * nw : 0.0), 0, nw - 1);
      counts[static_cast<std::size_t>(j * na + i)] += 1.0;
      cells[static_cast<std::size_t>(j * na + i)] += column(trials, converged)[k] != 0.0;
    }
    json x = json::array(), y = json::array(), z = json::array(), text = json::array();
    for (int i = 0; i < na; ++i) x.push_back((i + 0.5) * 180.0 / na);
    for (int j = 0; j < nw; ++j) {
      y.push_back(rounded((j + 0.5) * wmax / nw, 6));
      json row = json::array(), trow = json::array();
      for (int i = 0; i < na; ++i) {
        const double c = counts[static_cast<std::size_t>(j * na + i)];
        row.push_back(c > 0 ? json(rounded(cells[static_cast<std::size_t>(j * na + i)] / c, 4))
                            : json(nullptr));
        trow.push_back(g(cells[static_cast<std::size_t>(j * na + i)]) + " of " + g(c) +
                       " converged");
      }
      z.push_back(row), text.push_back(trow);
    }
    json heat = {{"name", "converged fraction"},
                 {"mode", "heatmap"},
                 {"x", x},
                 {"y", y},
                 {"z", z},
                 {"text", text}};
    json tr = json::array({heat});
    tr.insert(tr.end(), boundary.begin(), boundary.end());
    json mp = xy_plot("basin-map", "The basin as a map: converged fraction per cell",
                      "initial attitude error (deg)", "initial angular speed |w(0)| (rad/s)", tr);
    mp["x_range"] = {0.0, 180.0};
    mp["y_range"] = {0.0, rounded(wmax, 4)};
    plots.push_back(mp);
  }
  groups_.push_back(
      {{"id", "basin"}, {"title", "Basin of attraction"}, {"vehicle", nullptr}, {"plots", plots}});
  out_["phases"] = json::array();
  out_["contacts"] = json::array();
}

json Builder::build() {
  read_summary();
  const ReportKind kind = infer_kind();
  read_world();
  switch (kind) {
    case ReportKind::kFly:
    case ReportKind::kRun:
      fly_or_run(kind);
      break;
    case ReportKind::kPlan:
      plan();
      break;
    case ReportKind::kBasin:
      basin();
      break;
    case ReportKind::kAuto:
      break;
  }
  const JsonAt s = summary();
  std::string title = s.string("title").value_or("");
  std::string subtitle;
  const std::string vehicle = s.string("vehicle").value_or("");
  const std::string source = s.string("source").value_or(s.string("scenario").value_or(""));
  const std::string src_name = source.empty() ? "" : fs::path(source).filename().string();
  switch (kind) {
    case ReportKind::kFly:
      if (title.empty()) title = "Flight" + (src_name.empty() ? "" : ": " + src_name);
      subtitle =
          vehicle + (s.has("controller") ? ", " + *s.string("controller") + " controller" : "") +
          (s.boolean("feed_forward").value_or(false) ? " + flatness feed-forward" : "") +
          (s.boolean("motor_lag_compensation").value_or(false) ? " + motor-lag compensation" : "");
      break;
    case ReportKind::kPlan:
      if (title.empty()) title = "Plan" + (src_name.empty() ? "" : ": " + src_name);
      subtitle =
          "the trajectory through the flatness map, against the " + vehicles_[0].name + "'s limits";
      break;
    case ReportKind::kBasin:
      if (title.empty()) title = "Basin of attraction" + (vehicle.empty() ? "" : ": " + vehicle);
      subtitle = (s.has("controller") ? *s.string("controller") + " controller, " : "") +
                 (s.has("trials") ? g(*s.number("trials")) + " trials" : "") +
                 (s.has("seed") ? ", seed " + g(*s.number("seed")) : "");
      break;
    default:
      if (title.empty())
        title = src_name.empty() ? "Run: " + fs::absolute(dir_).filename().string()
                                 : "Run: " + src_name;
      subtitle =
          std::to_string(vehicles_.size()) + (vehicles_.size() == 1 ? " vehicle" : " vehicles");
      break;
  }
  json passed = nullptr;
  if (const auto p = s.boolean("passed")) {
    passed = *p;
  } else if (!criteria_.empty()) {
    bool all = true;
    for (const auto& c : criteria_) all = all && c["passed"].get<bool>();
    passed = all;
  }
  out_["format"] = "flatflight-report-data";
  out_["version"] = 1;
  out_["kind"] = to_string(kind);
  out_["title"] = title;
  out_["subtitle"] = subtitle;
  out_["passed"] = passed;
  out_["criteria"] = criteria_;
  out_["metrics"] = metrics_;
  out_["limits_reached"] = limits_reached_;
  out_["details"] = details_of(summary_);
  out_["groups"] = groups_;
  out_["notes"] = notes_;
  if (!out_.contains("waypoints")) out_["waypoints"] = json::array();
  return out_;
}

}  // namespace

std::string report_data_json(const std::filesystem::path& dir, const ReportOptions& options) {
  if (!fs::is_directory(dir)) throw InputError("dir", "not a folder: " + dir.string());
  Builder builder(dir, options);
  return builder.build().dump();
}

}  // namespace flatflight::io

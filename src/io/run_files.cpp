#include "flatflight/io/run_files.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "flatflight/error.hpp"
#include "flatflight/io/json_output.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/io/world_json.hpp"

namespace flatflight::io {
namespace {

using nlohmann::json;

const char* series_of(sim::Metric m) {
  switch (m) {
    case sim::Metric::kRmsPositionError:
    case sim::Metric::kMaxPositionError:
    case sim::Metric::kFinalPositionError:
      return "position_error";
    case sim::Metric::kMaxTilt:
      return "tilt";
    case sim::Metric::kMaxBodyRate:
      return "body_rate";
    case sim::Metric::kMaxSpeed:
      return "speed";
    default:
      return "";
  }
}

json metrics_json(const sim::VehicleMetrics& m) {
  json j = {
      {"rms_position_error_m", m.rms_position_error},
      {"tracking_start_s", m.tracking_start},
      {"tracking_end_s", m.tracking_end},
      {"max_position_error_m", m.max_position_error},
      {"max_position_error_time_s", m.max_position_error_time},
      {"final_position_error_m", m.final_position_error},
      {"max_tilt_rad", m.max_tilt},
      {"max_body_rate_radps", m.max_body_rate},
      {"max_speed_mps", m.max_speed},
      {"saturation_time_s", m.saturation_time},
      {"min_tracking_margin", m.min_tracking_margin},
      {"basin_guaranteed_fraction", m.basin_guaranteed_fraction},
      {"min_altitude_m", m.min_altitude},
  };
  if (m.recovered) j["recovery_time_s"] = m.recovery_time;
  if (m.min_window_clearance) {
    j["min_window_clearance_m"] = *m.min_window_clearance;
    j["min_window_clearance_time_s"] = m.min_window_clearance_time;
  }
  if (m.min_obstacle_clearance) {
    j["min_obstacle_clearance_m"] = *m.min_obstacle_clearance;
    j["min_obstacle_clearance_time_s"] = m.min_obstacle_clearance_time;
  }
  return j;
}

json plan_json(const planning::Plan& p) {
  json j = {{"duration_s", p.trajectory.total_duration()},
            {"pieces", p.trajectory.piece_count()},
            {"feasible", p.feasible},
            {"clearance_required_m", p.clearance_required},
            {"clearance_lower_m", p.clearance.lower},
            {"clearance_upper_m", p.clearance.upper}};
  if (p.window) {
    j["window_time_s"] = p.window_time;
    j["window_speed_mps"] = p.window->speed;
    j["window_roll_rad"] = p.window->roll;
    j["window_tilt_rad"] = p.window->tilt;
    j["window_thrust_n"] = p.window->thrust;
    j["window_predicted_clearance_m"] = p.window->predicted_clearance;
    j["window_clearance_lower_m"] = p.window_clearance.lower;
  }
  return j;
}

}  // namespace

std::string run_log_name(const std::string& vehicle) {
  std::string s = vehicle;
  for (char& c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return "log-" + s + ".csv";
}

std::string run_summary_json(const sim::Scenario& sc, const sim::ScenarioResult& r) {
  json criteria = json::array();
  for (const sim::CriterionOutcome& c : r.criteria) {
    const sim::Criterion& k = c.criterion;
    json j = {{"name", c.name},
              {"vehicle", sc.vehicles[static_cast<std::size_t>(k.vehicle)].name},
              {"metric", sim::to_string(k.metric)},
              {"passed", c.passed}};
    j["value"] = c.defined ? json(c.value) : json("not measured");
    const std::string unit = k.ratio_to >= 0 ? "" : sim::metric_unit(k.metric);
    if (!unit.empty()) j["unit"] = unit;
    if (k.max) j["max"] = *k.max;
    if (k.min) j["min"] = *k.min;
    j["limit"] = k.max ? *k.max : *k.min;
    j["comparison"] = k.max ? "<=" : ">=";
    if (k.ratio_to >= 0) {
      j["ratio_to"] = sc.vehicles[static_cast<std::size_t>(k.ratio_to)].name;
    } else if (*series_of(k.metric) != '\0') {
      j["series"] = series_of(k.metric);
    }
    if (!c.passed) j["reason"] = c.reason;
    criteria.push_back(j);
  }
  json vehicles = json::array(), phases = json::array();
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const sim::VehicleOutcome& v = r.vehicles[i];
    const sim::VehicleSpec& spec = sc.vehicles[i];
    json ph = json::array();
    for (const sim::PhaseRecord& p : v.phases) {
      json item = {{"name", p.name}, {"start", p.start}, {"end", p.end}};
      if (!p.reason.empty()) item["ended_by"] = p.reason;
      ph.push_back(item);
      json shared = item;
      shared["vehicle"] = v.name;
      phases.push_back(shared);
    }
    json j = {{"name", v.name},
              {"preset", spec.preset},
              {"log", run_log_name(v.name)},
              {"controller", spec.phases.empty() ? sim::to_string(spec.controller.type) : "phases"},
              {"recovered", v.metrics.recovered},
              {"metrics", metrics_json(v.metrics)},
              {"phases", ph}};
    if (v.plan) j["plan"] = plan_json(*v.plan);
    vehicles.push_back(j);
  }
  json contacts = json::array();
  for (const sim::Contact& c : r.simulation.contacts) {
    const auto name = [&](int i) {
      return i == sim::kGround ? std::string("ground")
                               : sc.vehicles[static_cast<std::size_t>(i)].name;
    };
    const auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
    contacts.push_back({{"time", c.time},
                        {"end_time", c.end_time},
                        {"label", name(c.a) + "-" + name(c.b)},
                        {"vehicles", json::array({name(c.a), name(c.b)})},
                        {"point", vec(c.point_W)},
                        {"normal", vec(c.normal_W)},
                        {"impulse", vec(c.impulse_W)},
                        {"relative_speed", c.relative_speed},
                        {"steps", c.steps},
                        {"points", c.points}});
  }
  json s = {{"format", "flatflight-run-summary"},
            {"version", 1},
            {"kind", "run"},
            {"scenario", sc.name},
            {"title", sc.name},
            {"description", sc.description},
            {"source", sc.source},
            {"inputs", sc.inputs},
            {"passed", r.passed},
            {"duration_s", sc.settings.duration},
            {"physics_dt_s", sc.settings.physics_dt},
            {"log_rate_hz", sc.settings.log_rate},
            {"seed", sc.settings.seed},
            {"diverged", r.simulation.diverged},
            {"criteria", criteria},
            {"vehicles", vehicles},
            {"phases", phases},
            {"contacts", contacts}};
  if (r.simulation.diverged) s["message"] = r.simulation.message;
  if (!r.failure.empty()) s["failure"] = r.failure;
  // The air flown in, with each vehicle's drag against it (none: calm, no drag).
  const sim::Wind wind = sim::scenario_wind(sc);
  bool drag = false;
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const sim::AirDrag& d = sim::air_drag(wind, i);
    drag = drag || d.linear != 0.0 || d.quadratic != 0.0;
  }
  if (!wind.calm() || drag) {
    const auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
    json gusts = json::array();
    for (const sim::Gust& g : wind.gusts) {
      gusts.push_back({{"start_s", g.start},
                       {"duration_s", g.duration},
                       {"peak_mps", vec(g.peak_W)},
                       {"hold", g.hold}});
    }
    json drags = json::object();
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
      const sim::AirDrag& d = sim::air_drag(wind, i);
      drags[sc.vehicles[i].name] = {{"linear", d.linear}, {"quadratic", d.quadratic}};
    }
    s["wind"] = {{"velocity_mps", vec(wind.velocity_W)}, {"gusts", gusts}, {"drag", drags}};
  }
  return json_text(s, "summary.json");
}

std::string run_world_json(const sim::Scenario& sc) {
  std::vector<NamedWindow> windows;
  for (const sim::ScenarioWindow& w : sc.world.windows) windows.push_back({w.name, w.window});
  return world_json(sc.world.obstacles ? &*sc.world.obstacles : nullptr, windows);
}

std::vector<std::string> run_file_names(const sim::Scenario& sc) {
  std::vector<std::string> names;
  for (const sim::VehicleSpec& v : sc.vehicles) names.push_back(run_log_name(v.name));
  names.insert(names.end(), {"world.json", "summary.json"});
  return names;
}

std::vector<std::filesystem::path> run_inputs(const sim::Scenario& sc) {
  std::vector<std::filesystem::path> inputs;
  if (!sc.source.empty()) inputs.emplace_back(sc.source);
  inputs.insert(inputs.end(), sc.inputs.begin(), sc.inputs.end());
  return inputs;
}

void add_run(OutputSet& outputs, const sim::Scenario& sc, const sim::ScenarioResult& r) {
  for (std::size_t i = 0; i < r.simulation.logs.size(); ++i) {
    outputs.add_formatted(run_log_name(sc.vehicles[i].name),
                          [&] { return log_to_csv(r.simulation.logs[i]); });
  }
  outputs.add_formatted("world.json", [&] { return run_world_json(sc); });
  outputs.add_formatted("summary.json", [&] { return run_summary_json(sc, r); });
}

void write_run(const std::filesystem::path& dir, const sim::Scenario& sc,
               const sim::ScenarioResult& r) {
  OutputSet outputs(dir, run_file_names(sc), {.inputs = run_inputs(sc), .field = "dir"});
  add_run(outputs, sc, r);
  outputs.commit();
}

}  // namespace flatflight::io

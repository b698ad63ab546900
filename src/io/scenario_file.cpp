#include "flatflight/io/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "world_yaml.hpp"
#include "yaml_reader.hpp"

namespace flatflight::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

int line_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

// What a node holds, for "expected ..., got ..." messages (echoed text cut by quote_token).
std::string describe(const YAML::Node& node) {
  return detail::node_text(node);
}

// A YAML mapping whose keys were checked against the allowed ones; values are read by key
// and every error names the source, the line and the key's path.
class Map {
 public:
  Map(const YAML::Node& node, std::string field, const std::string& source,
      std::set<std::string> allowed)
      : node_(node), field_(std::move(field)), source_(source) {
    if (!node.IsMap()) fail(field_, "expected a mapping, got " + describe(node), node);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path(key), "unknown key (expected one of: " + list + ")", it->first);
      }
      if (!values_.emplace(key, it->second).second) fail(path(key), "given twice", it->first);
    }
  }

  [[noreturn]] void fail(const std::string& field, const std::string& message,
                         const YAML::Node& at) const {
    throw InputError(field, message, source_, line_of(at));
  }
  [[noreturn]] void fail_key(const std::string& key, const std::string& message) const {
    throw InputError(path(key), message, source_, line_of(at(key)));
  }
  std::string path(const std::string& key) const {
    return field_.empty() ? key : field_ + "." + key;
  }
  const std::string& field() const { return field_; }
  const std::string& source() const { return source_; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  YAML::Node at(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? node_ : it->second;
  }
  YAML::Node required(const std::string& key) const {
    if (!has(key)) fail(path(key), "missing", node_);
    return at(key);
  }
  Map map(const std::string& key, std::set<std::string> allowed) const {
    return Map(required(key), path(key), source_, std::move(allowed));
  }

  double number_at(const YAML::Node& n, const std::string& field) const {
    double v = 0.0;
    if (!n.IsScalar() || !detail::parse_finite(detail::trim(n.Scalar()), v)) {
      fail(field, "expected a finite number, got " + describe(n), n);
    }
    return v;
  }
  double number(const std::string& key) const { return number_at(required(key), path(key)); }
  double number_or(const std::string& key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  double positive(const std::string& key, double fallback) const {
    const double v = number_or(key, fallback);
    if (!(v > 0.0)) fail_key(key, "must be positive, got " + format_double(v));
    return v;
  }
  double non_negative(const std::string& key, double fallback) const {
    const double v = number_or(key, fallback);
    if (!(v >= 0.0)) fail_key(key, "must not be negative, got " + format_double(v));
    return v;
  }
  std::string word(const std::string& key) const {
    const YAML::Node n = required(key);
    if (!n.IsScalar()) fail(path(key), "expected a word, got " + describe(n), n);
    return n.Scalar();
  }
  std::string word_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? word(key) : fallback;
  }
  bool boolean_or(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const std::string w = word(key);
    if (w == "true") return true;
    if (w == "false") return false;
    fail_key(key, "expected true or false, got " + quote_token(w));
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vector_at(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != N) {
      fail(field, "expected a list of " + std::to_string(N) + " numbers, got " + describe(n), n);
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number_at(n[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  Eigen::Vector3d vec3(const std::string& key) const {
    return vector_at<3>(required(key), path(key));
  }
  Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback) const {
    return has(key) ? vec3(key) : fallback;
  }
  // One of `choices`, by word.
  template <class T>
  T choice(const std::string& key, const std::vector<std::pair<const char*, T>>& choices,
           T fallback) const {
    if (!has(key)) return fallback;
    const std::string w = word(key);
    std::string list;
    for (const auto& [name, value] : choices) {
      if (w == name) return value;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail_key(key, "expected one of " + list + ", got " + quote_token(w));
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string field_;
  const std::string& source_;
  std::map<std::string, YAML::Node> values_;
};

std::vector<YAML::Node> list_at(const Map& m, const std::string& key) {
  const YAML::Node n = m.required(key);
  if (!n.IsSequence()) m.fail(m.path(key), "expected a list, got " + describe(n), n);
  std::vector<YAML::Node> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i]);
  return out;
}

std::string item(const Map& m, const std::string& key, std::size_t i) {
  return m.path(key) + "[" + std::to_string(i) + "]";
}

// An attitude: {roll_deg, pitch_deg, yaw_deg} (Z-X-Y angles, docs/math.md) or
// {quaternion: [w, x, y, z]}.
Eigen::Matrix3d attitude_from(const Map& m) {
  if (m.has("quaternion")) {
    if (m.has("roll_deg") || m.has("pitch_deg") || m.has("yaw_deg"))
      m.fail_key("quaternion", "give either the quaternion or the angles");
    const Eigen::Vector4d q = m.vector_at<4>(m.at("quaternion"), m.path("quaternion"));
    if (!(q.norm() > 1e-12)) m.fail_key("quaternion", "must not be zero");
    return math::rotation_from_quaternion_wxyz(q);
  }
  math::EulerZXY e;
  e.roll = m.number_or("roll_deg", 0.0) * kDeg;
  e.pitch = m.number_or("pitch_deg", 0.0) * kDeg;
  e.yaw = m.number_or("yaw_deg", 0.0) * kDeg;
  return math::rotation_from_euler_zxy(e);
}

struct Context {
  const std::string& source;
  std::filesystem::path base;
  const std::vector<sim::ScenarioWindow>* windows;
  std::vector<std::string> vehicle_names;
  double control_rate = sim::kDefaultControlRate;
  std::vector<std::string>* inputs = nullptr;  // the files read, for Scenario::inputs
};

int window_index(const Map& m, const std::string& key, const Context& c) {
  const std::string name = m.word(key);
  for (std::size_t i = 0; i < c.windows->size(); ++i) {
    if ((*c.windows)[i].name == name) return static_cast<int>(i);
  }
  m.fail_key(key, "no window named '" + name + "' in world.windows");
}

sim::ControllerSpec controller_from(const Map& m) {
  sim::ControllerSpec c;
  using T = sim::ScenarioControllerType;
  c.type = m.choice<T>(
      "type", {{"geometric", T::kGeometric}, {"hover", T::kHover}, {"attitude", T::kAttitude}},
      T::kGeometric);
  using F = control::AttitudeErrorForm;
  c.options.error_form =
      m.choice<F>("attitude_error", {{"vee", F::kVee}, {"rodrigues", F::kRodrigues}}, F::kVee);
  c.options.feed_forward = m.boolean_or("feed_forward", c.options.feed_forward);
  c.options.attitude_priority = m.boolean_or("attitude_priority", c.options.attitude_priority);
  c.hover_gains.attitude_priority =
      m.boolean_or("attitude_priority", c.hover_gains.attitude_priority);
  c.motor_lag_compensation = m.boolean_or("motor_lag_compensation", false);
  if (m.has("gains")) {
    const Map g = m.map("gains", {"position", "velocity", "attitude", "rate"});
    auto gain = [&](const char* key, Eigen::Vector3d& geometric, Eigen::Vector3d& hover) {
      if (!g.has(key)) return;
      const Eigen::Vector3d v = g.vec3(key);
      if (!(v.array() > 0.0).all()) g.fail_key(key, "every gain must be positive");
      geometric = v;
      hover = v;
    };
    gain("position", c.gains.position, c.hover_gains.position);
    gain("velocity", c.gains.velocity, c.hover_gains.velocity);
    gain("attitude", c.gains.attitude, c.hover_gains.angle);
    gain("rate", c.gains.rate, c.hover_gains.rate);
  }
  return c;
}

flatness::SinusoidalReference analytic_from(const Map& m, double* duration) {
  const std::string kind = m.word("kind");
  *duration = m.non_negative("duration", 0.0);
  if (kind == "circle") {
    const double r = m.positive("radius", 1.0);
    const double period = m.positive("period", 4.0);
    const Eigen::Vector3d c = m.vec3_or("centre", Eigen::Vector3d(0, 0, 1));
    const double w = 2.0 * std::numbers::pi / period;
    flatness::SinusoidalReference a;
    a.name = "circle";
    a.period = period;
    for (int k = 0; k < 3; ++k) a.offset[k] = c[k];
    a.terms[0] = {{r, w, std::numbers::pi / 2}};  // x = c + r cos(w t)
    a.terms[1] = {{r, w, 0.0}};                   // y = c + r sin(w t)
    if (m.word_or("yaw", "fixed") == "heading") {
      a.offset[3] = std::numbers::pi / 2;
      a.yaw_rate = w;
    }
    return a;
  }
  flatness::SinusoidalReference a;
  try {
    a = flatness::builtin_reference(kind);
  } catch (const InputError& e) {
    m.fail_key("kind", "expected circle, " + e.message().substr(e.message().find("figure8")));
  }
  const double f = m.positive("time_scale", 1.0);  // frequencies x f
  a.period /= f;
  for (auto& axis : a.terms) {
    for (auto& t : axis) t.frequency *= f;
  }
  a.yaw_rate *= f;
  if (m.has("centre")) {
    const Eigen::Vector3d c = m.vec3("centre");
    const Eigen::Vector3d base(a.offset[0], a.offset[1], a.offset[2]);
    for (int k = 0; k < 3; ++k) a.offset[k] = c[k];
    (void)base;
  }
  return a;
}

sim::ReferenceSpec target_from(const YAML::Node& node, const std::string& field, const Context& c) {
  sim::ReferenceSpec r;
  using K = sim::ReferenceSpec::Kind;
  if (node.IsScalar()) {
    const std::string w = node.Scalar();
    if (w == "plan")
      r.kind = K::kPlan;
    else if (w == "window_passage")
      r.kind = K::kWindowPassage;
    else
      throw InputError(field, "expected plan, window_passage or a mapping, got " + quote_token(w),
                       c.source, line_of(node));
    return r;
  }
  const Map m(node, field, c.source, {"hover", "trajectory", "analytic", "attitude"});
  if (m.has("hover") + m.has("trajectory") + m.has("analytic") + m.has("attitude") != 1) {
    m.fail(field, "give one of hover, trajectory, analytic, attitude", node);
  }
  if (m.has("hover")) {
    const Map h = m.map("hover", {"position", "yaw_deg"});
    r.kind = K::kHover;
    r.position = h.vec3("position");
    r.yaw = h.number_or("yaw_deg", 0.0) * kDeg;
  } else if (m.has("trajectory")) {
    r.kind = K::kTrajectory;
    const std::string file = m.word("trajectory");
    const std::filesystem::path p = c.base / file;
    if (c.inputs && std::find(c.inputs->begin(), c.inputs->end(), p.string()) == c.inputs->end())
      c.inputs->push_back(p.string());
    try {
      r.trajectory = read_trajectory(p);
    } catch (const InputError& e) {
      if (!e.file().empty()) throw;
      m.fail_key("trajectory", e.what());
    }
  } else if (m.has("analytic")) {
    r.kind = K::kAnalytic;
    const Map a =
        m.map("analytic", {"kind", "radius", "period", "centre", "duration", "time_scale", "yaw"});
    r.analytic = analytic_from(a, &r.analytic_duration);
  } else {
    r.kind = K::kAttitude;
    const Map a = m.map("attitude", {"roll_deg", "pitch_deg", "yaw_deg", "quaternion", "thrust"});
    r.attitude = attitude_from(a);
    if (a.has("thrust")) r.thrust = a.non_negative("thrust", 0.0);
  }
  return r;
}

sim::UntilSpec until_from(const Map& m, const Context& c) {
  sim::UntilSpec u;
  using C = control::SwitchCondition;
  const int kinds = m.has("time") + m.has("position_reached") + m.has("attitude_reached") +
                    m.has("window_crossed") + m.has("speed_below") + m.has("speed_above");
  if (kinds > 1) m.fail(m.field(), "give one condition (and an optional timeout)", m.node());
  if (m.has("time")) u.condition = C::after(m.non_negative("time", 0.0));
  if (m.has("position_reached")) {
    const Map p = m.map("position_reached", {"position", "tolerance"});
    u.condition = C::position_reached(p.vec3("position"), p.positive("tolerance", 0.05));
  }
  if (m.has("attitude_reached")) {
    const Map a = m.map("attitude_reached",
                        {"roll_deg", "pitch_deg", "yaw_deg", "quaternion", "tolerance_deg"});
    u.condition = C::attitude_reached(attitude_from(a), a.positive("tolerance_deg", 5.0) * kDeg);
  }
  if (m.has("window_crossed")) {
    const Map w = m.map("window_crossed", {"window", "offset"});
    u.window = window_index(w, "window", c);
    u.window_offset = w.number_or("offset", 0.0);
  }
  if (m.has("speed_below")) u.condition = C::speed_below(m.non_negative("speed_below", 0.0));
  if (m.has("speed_above")) u.condition = C::speed_above(m.non_negative("speed_above", 0.0));
  if (m.has("timeout")) u.condition.timeout = m.positive("timeout", 1.0);
  return u;
}

sim::PlanSpec plan_from(const Map& m, const Context& c) {
  sim::PlanSpec p;
  const auto items = list_at(m, "waypoints");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string f = item(m, "waypoints", i);
    planning::PlanningWaypoint w;
    if (items[i].IsSequence()) {
      w.position = m.vector_at<3>(items[i], f);
    } else {
      const Map wm(items[i], f, c.source, {"position", "velocity", "thrust_direction", "thrust"});
      w.position = wm.vec3("position");
      if (wm.has("velocity")) w.velocity = wm.vec3("velocity");
      if (wm.has("thrust_direction")) w.thrust_direction = wm.vec3("thrust_direction");
      if (wm.has("thrust")) w.thrust = wm.positive("thrust", 1.0);
    }
    p.waypoints.push_back(w);
  }
  if (p.waypoints.size() < 2) m.fail_key("waypoints", "needs at least 2 waypoints");
  if (m.has("window")) p.window = window_index(m, "window", c);
  if (m.has("clearance")) p.clearance = m.positive("clearance", 0.1);
  p.options.trajectory.max_speed = m.positive("max_speed", p.options.trajectory.max_speed);
  p.options.trajectory.max_acceleration =
      m.positive("max_acceleration", p.options.trajectory.max_acceleration);
  p.options.window.speed = m.non_negative("window_speed", 0.0);
  p.options.window.gap = m.positive("window_gap", p.options.window.gap);
  return p;
}

sim::AirDrag drag_from(const Map& m) {
  sim::AirDrag d;
  d.linear = m.non_negative("linear", 0.0);
  d.quadratic = m.non_negative("quadratic", 0.0);
  return d;
}

// The node a model validation field ("rotors[2].max_speed", "limits.max_tilt") names under
// `params`, or the deepest one given on the way (the value came from the preset).
YAML::Node node_for(const YAML::Node& params, const std::string& field) {
  YAML::Node at = params;
  std::size_t i = 0;
  while (i < field.size()) {
    if (field[i] == '.') ++i;
    const YAML::Node cur = at;  // const: looking a key up must not add it
    YAML::Node next;
    if (field[i] == '[') {
      const std::size_t close = field.find(']', i);
      if (close == std::string::npos || !cur.IsSequence()) break;
      const std::size_t k = std::stoul(field.substr(i + 1, close - i - 1));
      if (k >= cur.size()) break;
      next = cur[k];
      i = close + 1;
    } else {
      const std::size_t end = std::min(field.find('.', i), field.find('[', i));
      const std::string key = field.substr(i, end == std::string::npos ? end : end - i);
      if (!cur.IsMap() || !cur[key]) break;
      next = cur[key];
      i = end == std::string::npos ? field.size() : end;
    }
    at = next;
  }
  return at;
}

// vehicles[i].params: every field of model::VehicleParams. Given a preset (`from`), each key
// replaces the preset's value (and each rotor's keys its rotor's); without one, mass, inertia
// and the rotors (position, spin, thrust_coefficient, moment_coefficient, max_speed) are
// required. Ranges are the model's (model::validate), reported at the key's line.
model::VehicleParams params_from(const Map& m, const model::VehicleParams* from) {
  model::VehicleParams p = from ? *from : model::VehicleParams{};
  const bool full = from == nullptr;
  if (full || m.has("mass")) p.mass = m.number("mass");
  if (full || m.has("inertia")) {
    const YAML::Node n = m.required("inertia");
    const std::string f = m.path("inertia");
    if (n.IsSequence() && n.size() == 3 && n[0].IsSequence()) {
      for (int r = 0; r < 3; ++r) {
        p.inertia.row(r) = m.vector_at<3>(n[r], f + "[" + std::to_string(r) + "]").transpose();
      }
    } else if (n.IsSequence() && n.size() == 3) {
      p.inertia = m.vector_at<3>(n, f).asDiagonal();
    } else {
      m.fail(f, "expected [Jxx, Jyy, Jzz] or three rows of three numbers, got " + describe(n), n);
    }
  }
  p.gravity = m.number_or("gravity", p.gravity);
  p.linear_drag = m.vec3_or("linear_drag", p.linear_drag);
  p.quadratic_drag = m.vec3_or("quadratic_drag", p.quadratic_drag);
  for (auto [key, value] :
       {std::pair{"radius", &p.radius}, std::pair{"tip_to_tip", &p.tip_to_tip},
        std::pair{"body_height", &p.body_height}, std::pair{"rotor_radius", &p.rotor_radius}}) {
    *value = m.number_or(key, *value);
  }
  if (m.has("limits")) {
    const Map l = m.map("limits", {"max_speed", "max_body_rate", "max_tilt"});
    p.limits.max_speed = l.number_or("max_speed", p.limits.max_speed);
    p.limits.max_body_rate = l.number_or("max_body_rate", p.limits.max_body_rate);
    p.limits.max_tilt = l.number_or("max_tilt", p.limits.max_tilt);
  }
  if (full || m.has("rotors")) {
    const auto items = list_at(m, "rotors");
    std::vector<model::Rotor> rotors;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const bool known = from && i < from->rotors.size();
      model::Rotor r = known ? from->rotors[i] : model::Rotor{};
      const Map rm(items[i], item(m, "rotors", i), m.source(),
                   {"position", "spin", "thrust_coefficient", "moment_coefficient", "min_speed",
                    "max_speed", "motor_time_constant"});
      if (!known || rm.has("position")) r.position_B = rm.vec3("position");
      if (!known || rm.has("spin")) {
        const double spin = rm.number("spin");
        if (spin != 1.0 && spin != -1.0) rm.fail_key("spin", "must be 1 or -1");
        r.spin = static_cast<int>(spin);
      }
      if (!known || rm.has("thrust_coefficient"))
        r.thrust_coefficient = rm.number("thrust_coefficient");
      if (!known || rm.has("moment_coefficient"))
        r.moment_coefficient = rm.number("moment_coefficient");
      if (!known || rm.has("max_speed")) r.max_speed = rm.number("max_speed");
      r.min_speed = rm.number_or("min_speed", r.min_speed);
      r.motor_time_constant = rm.number_or("motor_time_constant", r.motor_time_constant);
      rotors.push_back(r);
    }
    p.rotors = rotors;
  }
  try {
    model::validate(p);
  } catch (const InputError& e) {
    const YAML::Node at = node_for(m.node(), e.field());
    m.fail(m.path(e.field()), e.message(), at);
  }
  return p;
}

sim::VehicleSpec vehicle_from(const Map& m, const Context& c) {
  sim::VehicleSpec v;
  v.control_rate = c.control_rate;
  v.name = m.word("name");
  using VM = sim::VehicleModel;
  v.model = m.choice<VM>("model", {{"3d", VM::k3d}, {"planar", VM::kPlanar}}, VM::k3d);
  if (!m.has("preset") && !m.has("params")) m.fail(m.field(), "give a preset or params", m.node());
  if (m.has("params") && m.has("overrides"))
    m.fail_key("overrides", "give either overrides or params (params holds every field)");
  if (m.has("preset")) {
    v.preset = m.word("preset");
    try {
      v.params = model::preset_params(v.preset);
    } catch (const InputError& e) {
      m.fail_key("preset", e.message());
    }
  } else if (m.has("scale")) {
    m.fail_key("scale", "scales a preset; give the scaled params instead");
  }
  if (m.has("scale")) v.params = model::scale_geometrically(v.params, m.positive("scale", 1.0));
  if (m.has("params")) {
    v.params = params_from(
        m.map("params", {"mass", "inertia", "gravity", "rotors", "linear_drag", "quadratic_drag",
                         "radius", "tip_to_tip", "body_height", "rotor_radius", "limits"}),
        m.has("preset") ? &v.params : nullptr);
  }
  if (m.has("drag")) v.drag = drag_from(m.map("drag", {"linear", "quadratic"}));
  if (m.has("overrides")) {
    const Map o = m.map("overrides", {"mass", "motor_time_constant", "rotor_max_speed",
                                      "body_height", "inertia_diagonal"});
    if (o.has("mass")) v.params.mass = o.positive("mass", 1.0);
    if (o.has("motor_time_constant")) {
      const double tau = o.non_negative("motor_time_constant", 0.0);
      for (auto& r : v.params.rotors) r.motor_time_constant = tau;
    }
    if (o.has("rotor_max_speed")) {
      const double w = o.positive("rotor_max_speed", 1.0);
      for (auto& r : v.params.rotors) r.max_speed = w;
    }
    if (o.has("body_height")) v.params.body_height = o.positive("body_height", 0.01);
    if (o.has("inertia_diagonal")) {
      const Eigen::Vector3d d = o.vec3("inertia_diagonal");
      if (!(d.array() > 0.0).all()) o.fail_key("inertia_diagonal", "must be positive");
      v.params.inertia = d.asDiagonal();
    }
  }
  v.params.name = v.name;
  try {
    const model::Vehicle checked(v.params);
    v.start = model::hover_state(checked);
  } catch (const InputError& e) {
    m.fail_key(m.has("overrides") ? "overrides" : m.has("params") ? "params" : "preset", e.what());
  }
  if (m.has("start")) {
    const Map s = m.map("start", {"position", "velocity", "attitude", "omega", "on_reference"});
    v.start.position = s.vec3_or("position", v.start.position);
    v.start.velocity = s.vec3_or("velocity", v.start.velocity);
    v.start.omega_B = s.vec3_or("omega", v.start.omega_B);
    if (s.has("attitude"))
      v.start.R_WB =
          attitude_from(s.map("attitude", {"roll_deg", "pitch_deg", "yaw_deg", "quaternion"}));
    v.start_on_reference = s.boolean_or("on_reference", false);
  }
  if (m.has("plan")) {
    v.plan = plan_from(m.map("plan", {"waypoints", "window", "clearance", "max_speed",
                                      "max_acceleration", "window_speed", "window_gap"}),
                       c);
  }
  if (m.has("phases") == (m.has("reference") || m.has("controller"))) {
    m.fail(m.field(), "give either reference and controller, or phases", m.node());
  }
  const std::set<std::string> controller_keys = {
      "type",         "attitude_error",         "gains",
      "feed_forward", "motor_lag_compensation", "attitude_priority",
      "rate"};
  if (m.has("controller")) {
    const Map cm = m.map("controller", controller_keys);
    v.controller = controller_from(cm);
    v.control_rate = cm.positive("rate", v.control_rate);
  }
  if (m.has("reference")) v.reference = target_from(m.at("reference"), m.path("reference"), c);
  if (m.has("phases")) {
    const auto items = list_at(m, "phases");
    if (items.empty()) m.fail_key("phases", "needs at least one phase");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string f = item(m, "phases", i);
      const Map pm(items[i], f, c.source, {"name", "controller", "target", "until"});
      sim::PhaseSpec p;
      p.name = pm.word_or("name", "phase " + std::to_string(i + 1));
      if (pm.has("controller")) {
        std::set<std::string> keys = controller_keys;
        keys.erase("rate");
        p.controller = controller_from(pm.map("controller", keys));
      }
      p.target = target_from(pm.required("target"), pm.path("target"), c);
      if (pm.has("until")) {
        p.until =
            until_from(pm.map("until", {"time", "position_reached", "attitude_reached",
                                        "window_crossed", "speed_below", "speed_above", "timeout"}),
                       c);
      }
      v.phases.push_back(p);
    }
  }
  if (m.has("recovery")) {
    const Map r = m.map("recovery", {"position", "speed", "tilt_deg"});
    v.recovery_position = r.positive("position", v.recovery_position);
    v.recovery_speed = r.positive("speed", v.recovery_speed);
    v.recovery_tilt = r.positive("tilt_deg", v.recovery_tilt / kDeg) * kDeg;
  }
  return v;
}

// The line of the node a validation error names ("vehicles[1].start.position"): the deepest
// node of the path that the file has.
int line_of_field(const YAML::Node& root, const std::string& field) {
  // reset(), not operator=: a yaml-cpp Node assigned to rewrites the tree it refers into.
  YAML::Node node;
  node.reset(root);
  int line = line_of(root);
  std::size_t i = 0;
  while (i < field.size()) {
    const std::size_t end = field.find_first_of(".[", i);
    const std::string key = field.substr(i, end == std::string::npos ? end : end - i);
    if (!key.empty()) {
      if (!node.IsMap()) break;
      const YAML::Node child = std::as_const(node)[key];
      if (!child) break;
      node.reset(child);
      line = line_of(node);
    }
    if (end == std::string::npos) break;
    i = end + 1;
    if (field[end] == '[') {
      const std::size_t close = field.find(']', i);
      const std::string digits = field.substr(i, close == std::string::npos ? 0 : close - i);
      if (digits.empty() || digits.size() > 9 || !node.IsSequence() ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        break;
      const std::size_t index = std::stoul(digits);
      if (index >= node.size()) break;
      node.reset(std::as_const(node)[index]);
      line = line_of(node);
      i = close + 1;
      if (i < field.size() && field[i] == '.') ++i;
    }
  }
  return line;
}

int vehicle_index(const Map& m, const std::string& key, const Context& c) {
  const std::string name = m.word(key);
  for (std::size_t i = 0; i < c.vehicle_names.size(); ++i) {
    if (c.vehicle_names[i] == name) return static_cast<int>(i);
  }
  m.fail_key(key, "no vehicle named " + quote_token(name));
}

}  // namespace

sim::Scenario parse_scenario_yaml(std::string_view text, const std::string& source,
                                  const std::filesystem::path& base) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError("yaml", e.msg, source, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  if (!root.IsMap())
    throw InputError("format", "expected a mapping with format: flatflight-scenario", source, 1);
  const Map m(root, "", source,
              {"format", "version", "name", "description", "settings", "world", "disturbances",
               "contact", "vehicles", "criteria"});
  if (m.word("format") != "flatflight-scenario")
    m.fail_key("format", "expected flatflight-scenario, got " + quote_token(m.word("format")));
  if (m.word("version") != "1")
    m.fail_key("version", "expected 1, got " + quote_token(m.word("version")));

  sim::Scenario sc;
  sc.source = source;
  sc.name = m.word_or("name", std::filesystem::path(source).stem().string());
  sc.description = m.word_or("description", "");
  double control_rate = sim::kDefaultControlRate;
  if (m.has("settings")) {
    const Map s = m.map("settings", {"duration", "physics_dt", "control_rate", "log_rate", "seed"});
    sc.settings.duration = s.positive("duration", sc.settings.duration);
    sc.settings.physics_dt = s.positive("physics_dt", sc.settings.physics_dt);
    sc.settings.log_rate = s.positive("log_rate", sc.settings.log_rate);
    control_rate = s.positive("control_rate", control_rate);
    const double seed = s.non_negative("seed", 0.0);
    if (seed != std::floor(seed) || seed > 9.0e15) s.fail_key("seed", "expected a whole number");
    sc.settings.seed = static_cast<std::uint64_t>(seed);
  }
  if (m.has("world")) {
    const Map w = m.map("world", {"ground", "bounds", "obstacles", "windows"});
    if (w.has("ground")) {
      const YAML::Node gn = w.at("ground");
      if (gn.IsScalar()) {
        sc.world.ground = w.boolean_or("ground", true);
      } else {
        const Map gm = w.map("ground", {"enabled", "height", "restitution", "friction"});
        sc.world.ground = gm.boolean_or("enabled", true);
        sc.world.ground_height = gm.number_or("height", 0.0);
        sc.world.ground_restitution = gm.non_negative("restitution", sc.world.ground_restitution);
        if (sc.world.ground_restitution > 1.0) gm.fail_key("restitution", "must be at most 1");
        sc.world.ground_friction = gm.non_negative("friction", sc.world.ground_friction);
      }
    }
    if (w.has("bounds") || w.has("obstacles")) {
      detail::WorldYamlOptions o;
      o.field = "world";
      o.other_keys = {"ground", "windows"};
      sc.world.obstacles = detail::parse_world_yaml(w.node(), source, o);
    }
    if (w.has("windows")) {
      // A mapping from each window's name to its keys (io/world_yaml: docs/formats.md).
      const YAML::Node node = w.at("windows");
      if (!node.IsMap())
        w.fail_key("windows", "expected a mapping from each window's name to its keys");
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string name = it->first.Scalar();
        sc.world.windows.push_back(
            {name, detail::parse_window_yaml(it->second, source, w.path("windows") + "." + name)});
      }
    }
  }
  if (m.has("contact")) {
    const Map c = m.map("contact", {"restitution", "friction"});
    sc.restitution = c.non_negative("restitution", sc.restitution);
    if (sc.restitution > 1.0) c.fail_key("restitution", "must be at most 1");
    sc.friction = c.non_negative("friction", sc.friction);
  }

  Context ctx{source, base, &sc.world.windows, {}, control_rate, &sc.inputs};
  const auto items = list_at(m, "vehicles");
  if (items.empty()) m.fail_key("vehicles", "needs at least one vehicle");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string f = item(m, "vehicles", i);
    const Map vm(items[i], f, source,
                 {"name", "model", "preset", "scale", "overrides", "params", "drag", "start",
                  "plan", "controller", "reference", "phases", "recovery"});
    sim::VehicleSpec parsed = vehicle_from(vm, ctx);
    for (const auto& n : ctx.vehicle_names) {
      if (n == parsed.name) vm.fail_key("name", quote_token(n) + " given twice");
    }
    ctx.vehicle_names.push_back(parsed.name);
    sc.vehicles.push_back(std::move(parsed));
  }

  if (m.has("disturbances")) {
    const Map d = m.map("disturbances", {"impulses", "wind"});
    if (d.has("wind")) {
      const Map w = d.map("wind", {"velocity", "gusts", "drag"});
      sc.wind.velocity_W = w.vec3_or("velocity", sc.wind.velocity_W);
      if (w.has("drag")) sc.wind.drag = drag_from(w.map("drag", {"linear", "quadratic"}));
      const auto gusts = w.has("gusts") ? list_at(w, "gusts") : std::vector<YAML::Node>{};
      // Each gust is evaluated at every physics step of every vehicle: bounded with the work.
      if (gusts.size() > 100) w.fail_key("gusts", "at most 100 gusts");
      for (std::size_t i = 0; i < gusts.size(); ++i) {
        const Map gm(gusts[i], item(w, "gusts", i), source, {"start", "duration", "peak", "hold"});
        sim::Gust gust;
        gust.start = gm.non_negative("start", 0.0);
        gust.duration = gm.number("duration");
        if (!(gust.duration > 0.0))
          gm.fail_key("duration", "must be positive, got " + format_double(gust.duration));
        gust.peak_W = gm.vec3("peak");
        gust.hold = gm.boolean_or("hold", false);
        sc.wind.gusts.push_back(gust);
      }
    }
    const auto imps = d.has("impulses") ? list_at(d, "impulses") : std::vector<YAML::Node>{};
    for (std::size_t i = 0; i < imps.size(); ++i) {
      const Map im(imps[i], item(d, "impulses", i), source,
                   {"time", "vehicle", "linear", "angular"});
      sim::Impulse imp;
      imp.time = im.non_negative("time", 0.0);
      imp.agent = vehicle_index(im, "vehicle", ctx);
      imp.linear_W = im.vec3_or("linear", imp.linear_W);
      imp.angular_B = im.vec3_or("angular", imp.angular_B);
      sc.impulses.push_back(imp);
    }
  }

  if (m.has("criteria")) {
    const auto crit = list_at(m, "criteria");
    for (std::size_t i = 0; i < crit.size(); ++i) {
      const Map cm(crit[i], item(m, "criteria", i), source,
                   {"name", "vehicle", "metric", "max", "min", "max_deg", "min_deg", "ratio_to"});
      sim::Criterion c;
      c.name = cm.word_or("name", "");
      c.vehicle = vehicle_index(cm, "vehicle", ctx);
      c.metric = [&] {
        try {
          return sim::metric_from_name(cm.word("metric"), cm.path("metric"));
        } catch (const InputError& e) {
          cm.fail_key("metric", e.message());
        }
      }();
      const bool angle = c.metric == sim::Metric::kMaxTilt;
      for (const char* key : {"max_deg", "min_deg"}) {
        if (cm.has(key) && !angle) cm.fail_key(key, "only for angles (max_tilt); use max or min");
      }
      if (cm.has("max")) c.max = cm.number("max");
      if (cm.has("min")) c.min = cm.number("min");
      if (cm.has("max_deg")) c.max = cm.number("max_deg") * kDeg;
      if (cm.has("min_deg")) c.min = cm.number("min_deg") * kDeg;
      if (!c.max && !c.min) cm.fail(cm.field(), "needs max or min", crit[i]);
      if (cm.has("ratio_to")) c.ratio_to = vehicle_index(cm, "ratio_to", ctx);
      sc.criteria.push_back(c);
    }
  }
  try {
    sim::validate(sc);
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message(), source, line_of_field(root, e.field()));
  }
  return sc;
}

sim::Scenario read_scenario(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  return parse_scenario_yaml(text, path.string(), path.parent_path());
}

}  // namespace flatflight::io

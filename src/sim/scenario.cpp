#include "flatflight/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "flatflight/control/attitude.hpp"
#include "flatflight/control/basin.hpp"
#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/planning/geometry.hpp"
#include "planar_flight.hpp"

namespace flatflight::sim {
namespace {

struct MetricInfo {
  Metric metric;
  const char* name;
  const char* unit;
};
constexpr MetricInfo kMetrics[] = {
    {Metric::kRmsPositionError, "rms_position_error", "m"},
    {Metric::kMaxPositionError, "max_position_error", "m"},
    {Metric::kFinalPositionError, "final_position_error", "m"},
    {Metric::kMaxTilt, "max_tilt", "rad"},
    {Metric::kMaxBodyRate, "max_body_rate", "rad/s"},
    {Metric::kMaxSpeed, "max_speed", "m/s"},
    {Metric::kSaturationTime, "saturation_time", "s"},
    {Metric::kRecovered, "recovered", "s"},
    {Metric::kMinWindowClearance, "min_window_clearance", "m"},
    {Metric::kMinObstacleClearance, "min_obstacle_clearance", "m"},
    {Metric::kMinTrackingMargin, "min_tracking_margin", "(rad/s)^2"},
    {Metric::kBasinGuaranteedFraction, "basin_guaranteed_fraction", ""},
};

std::string g(double v) {
  std::ostringstream ss;
  ss.precision(4);
  ss << v;
  return ss.str();
}

double tilt_of(const Matrix3d& R) {
  return std::acos(std::clamp(R(2, 2), -1.0, 1.0));
}

// The diagnostic columns every vehicle's log carries (docs/scenarios.md).
const std::vector<std::string>& diagnostic_names() {
  static const std::vector<std::string> names = {
      "phase",          "x_ref",          "y_ref",           "z_ref",
      "vx_ref",         "vy_ref",         "vz_ref",          "yaw_ref",
      "position_error", "attitude_error", "tracking_margin", "attitude_margin"};
  return names;
}
enum Column {
  kPhase,
  kXRef,
  kVxRef = 4,
  kYawRef = 7,
  kPositionError,
  kAttitudeError,
  kTrackingMargin,
  kAttitudeMargin,
  kColumns
};

// Everything one vehicle's phases need at run time.
struct VehicleRun {
  VehicleRun(model::Vehicle v, const VehicleSpec* s) : vehicle(std::move(v)), spec(s) {}
  model::Vehicle vehicle;
  const VehicleSpec* spec = nullptr;
  std::optional<planning::Plan> plan;
  std::shared_ptr<control::Sequencer> sequencer;
  // Per phase: the reference at run time t, whether it tracks a position, and the geometric
  // law whose R_des and basin inequality the log states.
  std::vector<std::function<control::Reference(double t)>> references;
  std::vector<bool> tracks_position;
  std::vector<control::GeometricController> laws;
  std::vector<control::GeometricGains> law_gains;
  // Monitors, every physics step.
  double min_window = std::numeric_limits<double>::infinity(), min_window_time = 0.0;
  double min_obstacle = std::numeric_limits<double>::infinity(), min_obstacle_time = 0.0;
  double min_altitude = std::numeric_limits<double>::infinity();
};

control::Reference hold_reference(const flatness::FlatOutput& f) {
  return control::Reference::hover(f.position, f.yaw);
}

control::Reference flat_reference(const flatness::FlatOutput& flat, const model::Vehicle& vehicle) {
  flatness::FlatState s;
  if (flatness::flat_state(flat, vehicle, s) == flatness::Singularity::kNone) {
    return control::reference_from_flat_state(s);
  }
  return control::Reference::from_flat(flat);
}

control::Reference trajectory_reference(const trajectory::PiecewisePolynomial& traj, double t,
                                        const model::Vehicle& vehicle) {
  const double end = traj.total_duration();
  if (t >= end) return hold_reference(flatness::sample_flat_output(traj, end));
  return control::reference_at(traj, std::max(t, 0.0), vehicle);
}

control::AnyController make_law(const model::Vehicle& v, const ControllerSpec& c) {
  using T = ScenarioControllerType;
  switch (c.type) {
    case T::kGeometric: {
      control::GeometricController law(v, c.gains, c.options);
      if (c.motor_lag_compensation) return control::MotorLagCompensated(v, law);
      return law;
    }
    case T::kHover: {
      control::HoverController law(v, c.hover_gains);
      if (c.motor_lag_compensation) return control::MotorLagCompensated(v, law);
      return law;
    }
    case T::kAttitude:
      return control::AttitudeController(v, c.gains, c.options);
  }
  return control::GeometricController(v, c.gains, c.options);
}

std::string vehicle_field(std::size_t i) {
  return "vehicles[" + std::to_string(i) + "]";
}

// The reference function of a target, at run time t; phase_start gives the phase's start.
std::function<control::Reference(double)> make_reference(const ReferenceSpec& r,
                                                         const VehicleRun& run,
                                                         const std::string& field,
                                                         std::function<double()> phase_start) {
  using K = ReferenceSpec::Kind;
  const model::Vehicle& vehicle = run.vehicle;
  switch (r.kind) {
    case K::kHover: {
      const control::Reference ref = control::Reference::hover(r.position, r.yaw);
      return [ref](double) { return ref; };
    }
    case K::kTrajectory: {
      const trajectory::PiecewisePolynomial traj = r.trajectory;
      return [traj, vehicle, phase_start](double t) {
        return trajectory_reference(traj, t - phase_start(), vehicle);
      };
    }
    case K::kAnalytic: {
      const flatness::SinusoidalReference a = r.analytic;
      const double end = r.analytic_duration;
      return [a, end, vehicle, phase_start](double t) {
        const double tp = t - phase_start();
        if (end > 0.0 && tp >= end) return hold_reference(a.at(end));
        return flat_reference(a.at(tp), vehicle);
      };
    }
    case K::kPlan: {
      if (!run.plan) throw InputError(field, "target plan: the vehicle has no plan");
      const trajectory::PiecewisePolynomial traj = run.plan->trajectory;
      return [traj, vehicle](double t) { return trajectory_reference(traj, t, vehicle); };
    }
    case K::kAttitude:
    case K::kWindowPassage: {
      control::Reference ref;
      ref.has_attitude = true;
      std::optional<trajectory::PiecewisePolynomial> traj;
      if (r.kind == K::kAttitude) {
        ref.attitude = r.attitude;
        ref.thrust = r.thrust.value_or(vehicle.hover_thrust());
      } else {
        if (!run.plan || !run.plan->window) {
          throw InputError(field, "target window_passage: the vehicle's plan passes no window");
        }
        ref.attitude = run.plan->window->attitude;
        ref.thrust = run.plan->window->thrust;
        traj = run.plan->trajectory;
      }
      ref.flat.yaw = math::euler_zxy_from_rotation(ref.attitude).yaw;
      return [ref, traj](double t) {
        control::Reference out = ref;
        // The passage's own parabola, for the log; the attitude controller ignores it.
        if (traj) {
          const flatness::FlatOutput f =
              flatness::sample_flat_output(*traj, std::clamp(t, 0.0, traj->total_duration()));
          out.flat.position = f.position;
          out.flat.velocity = f.velocity;
        }
        return out;
      };
    }
  }
  return [](double) { return control::Reference{}; };
}

control::SwitchCondition make_condition(const UntilSpec& u, const ScenarioWorld& world,
                                        const std::string& field) {
  if (u.window < 0) return u.condition;
  if (u.window >= static_cast<int>(world.windows.size())) {
    throw InputError(field + ".window", "no such window");
  }
  const planning::Window& w = world.windows[static_cast<std::size_t>(u.window)].window;
  const Vector3d n = w.normal.normalized();
  control::SwitchCondition c =
      control::SwitchCondition::plane_crossed(w.centre + u.window_offset * n, n);
  c.timeout = u.condition.timeout;
  return c;
}

// Box of the airframe against the windows' bars, sphere against the obstacles.
struct Geometry {
  std::vector<planning::WindowFrame> frames;
  std::vector<Vector3d> frame_centres;
  std::vector<double> frame_reach;
  std::optional<planning::ObstacleSet> obstacles;
};

void monitor(VehicleRun& run, const Geometry& geo, const planning::VehicleShape& shape, double t,
             const model::State& s) {
  const double radius = run.vehicle.params().radius;
  run.min_altitude = std::min(run.min_altitude, s.position.z() - radius);
  for (std::size_t w = 0; w < geo.frames.size(); ++w) {
    const double centre_distance = (s.position - geo.frame_centres[w]).norm();
    if (centre_distance > geo.frame_reach[w] + run.min_window) continue;
    const planning::OrientedBox box{s.position, s.R_WB, shape.box_half_extents};
    const auto bv = box.vertices();
    for (const planning::OrientedBox& bar : geo.frames[w].bars) {
      const auto av = bar.vertices();
      const double d = planning::hull_distance(bv, av).distance;
      if (d < run.min_window) {
        run.min_window = d;
        run.min_window_time = t;
      }
    }
  }
  if (geo.obstacles) {
    for (int k = 0; k < geo.obstacles->size(); ++k) {
      const double d = geo.obstacles->distance(s.position, k) - radius;
      if (d < run.min_obstacle) {
        run.min_obstacle = d;
        run.min_obstacle_time = t;
      }
    }
  }
}

double metric_value(const VehicleMetrics& m, Metric metric, bool* defined) {
  *defined = true;
  switch (metric) {
    case Metric::kRmsPositionError:
      return m.rms_position_error;
    case Metric::kMaxPositionError:
      return m.max_position_error;
    case Metric::kFinalPositionError:
      return m.final_position_error;
    case Metric::kMaxTilt:
      return m.max_tilt;
    case Metric::kMaxBodyRate:
      return m.max_body_rate;
    case Metric::kMaxSpeed:
      return m.max_speed;
    case Metric::kSaturationTime:
      return m.saturation_time;
    case Metric::kRecovered:
      *defined = m.recovered;
      return m.recovered ? m.recovery_time : 0.0;
    case Metric::kMinWindowClearance:
      *defined = m.min_window_clearance.has_value();
      return m.min_window_clearance.value_or(0.0);
    case Metric::kMinObstacleClearance:
      *defined = m.min_obstacle_clearance.has_value();
      return m.min_obstacle_clearance.value_or(0.0);
    case Metric::kMinTrackingMargin:
      return m.min_tracking_margin;
    case Metric::kBasinGuaranteedFraction:
      return m.basin_guaranteed_fraction;
  }
  return 0.0;
}

VehicleMetrics measure(const Log& log, const VehicleRun& run, double log_period) {
  VehicleMetrics m;
  const std::size_t n = log.samples.size();
  const std::size_t cols = log.diagnostic_names.size();
  if (n == 0) return m;
  auto diag = [&](std::size_t i, int c) {
    return log.diagnostics[i * cols + static_cast<std::size_t>(c)];
  };
  double sum = 0.0;
  long count = 0;
  long guaranteed = 0;
  bool first_tracked = true;
  m.min_tracking_margin = std::numeric_limits<double>::infinity();
  const model::Vehicle& v = run.vehicle;
  for (std::size_t i = 0; i < n; ++i) {
    const LogSample& s = log.samples[i];
    const double e = diag(i, kPositionError);
    const int phase = static_cast<int>(diag(i, kPhase));
    if (run.tracks_position[static_cast<std::size_t>(phase)]) {
      if (first_tracked) m.tracking_start = s.t;
      first_tracked = false;
      m.tracking_end = s.t;
      sum += e * e;
      ++count;
      if (e > m.max_position_error) {
        m.max_position_error = e;
        m.max_position_error_time = s.t;
      }
    }
    m.max_tilt = std::max(m.max_tilt, tilt_of(s.state.R_WB));
    m.max_body_rate = std::max(m.max_body_rate, s.state.omega_B.norm());
    m.max_speed = std::max(m.max_speed, s.state.velocity.norm());
    bool saturated = false;
    // A planar vehicle logs its two rotors, whose speed range is its preset's (all alike).
    for (int r = 0; r < static_cast<int>(s.rotor_setpoints.size()); ++r) {
      const double w = s.rotor_setpoints[r];
      const double span = v.rotor(r).max_speed - v.rotor(r).min_speed;
      if (w >= v.rotor(r).max_speed - 1e-9 * span ||
          (v.rotor(r).min_speed > 0.0 && w <= v.rotor(r).min_speed + 1e-9 * span))
        saturated = true;
    }
    if (saturated) m.saturation_time += log_period;
    const double margin = diag(i, kTrackingMargin);
    m.min_tracking_margin = std::min(m.min_tracking_margin, margin);
    if (margin >= 0.0) ++guaranteed;
  }
  m.rms_position_error = count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
  m.final_position_error = diag(n - 1, kPositionError);
  m.basin_guaranteed_fraction = static_cast<double>(guaranteed) / static_cast<double>(n);
  // Recovered: from some sample to the end, near the final reference, slow and level.
  const VehicleSpec& spec = *run.spec;
  std::size_t first_ok = n;
  for (std::size_t i = n; i-- > 0;) {
    const LogSample& s = log.samples[i];
    const bool ok = diag(i, kPositionError) <= spec.recovery_position &&
                    s.state.velocity.norm() <= spec.recovery_speed &&
                    tilt_of(s.state.R_WB) <= spec.recovery_tilt;
    if (!ok) break;
    first_ok = i;
  }
  m.recovered = first_ok < n;
  m.recovery_time = m.recovered ? log.samples[first_ok].t : 0.0;
  if (std::isfinite(run.min_window)) {
    m.min_window_clearance = run.min_window;
    m.min_window_clearance_time = run.min_window_time;
  }
  if (std::isfinite(run.min_obstacle)) {
    m.min_obstacle_clearance = run.min_obstacle;
    m.min_obstacle_clearance_time = run.min_obstacle_time;
  }
  m.min_altitude = run.min_altitude;
  if (!std::isfinite(m.min_tracking_margin)) m.min_tracking_margin = 0.0;
  return m;
}

}  // namespace

const char* to_string(ScenarioControllerType type) {
  switch (type) {
    case ScenarioControllerType::kGeometric:
      return "geometric";
    case ScenarioControllerType::kHover:
      return "hover";
    case ScenarioControllerType::kAttitude:
      return "attitude";
  }
  return "geometric";
}

const char* to_string(Metric metric) {
  for (const auto& m : kMetrics) {
    if (m.metric == metric) return m.name;
  }
  return "";
}

const char* metric_unit(Metric metric) {
  for (const auto& m : kMetrics) {
    if (m.metric == metric) return m.unit;
  }
  return "";
}

std::vector<std::string> metric_names() {
  std::vector<std::string> out;
  for (const auto& m : kMetrics) out.emplace_back(m.name);
  return out;
}

Metric metric_from_name(const std::string& name, const std::string& field) {
  for (const auto& m : kMetrics) {
    if (name == m.name) return m.metric;
  }
  std::string known;
  for (const auto& m : kMetrics) known += (known.empty() ? "" : ", ") + std::string(m.name);
  throw InputError(field, "unknown metric '" + name + "' (known: " + known + ")");
}

void validate(const Scenario& sc) {
  const ScenarioSettings& s = sc.settings;
  if (!(s.duration > 0.0) || !std::isfinite(s.duration))
    throw InputError("settings.duration", "must be positive", sc.source);
  if (!(s.physics_dt > 0.0) || !(s.physics_dt <= s.duration))
    throw InputError("settings.physics_dt", "must be positive and at most the duration", sc.source);
  if (!(s.log_rate > 0.0) || !std::isfinite(s.log_rate))
    throw InputError("settings.log_rate", "must be positive", sc.source);
  if (sc.vehicles.empty()) throw InputError("vehicles", "at least one vehicle", sc.source);
  // Bound the work before starting: steps x vehicles.
  const double steps = s.duration / s.physics_dt * static_cast<double>(sc.vehicles.size());
  if (steps > 2e8)
    throw InputError("settings.physics_dt",
                     g(steps) + " vehicle steps is more than the 2e8 a run may take", sc.source);
  const double rows = s.duration * s.log_rate * static_cast<double>(sc.vehicles.size());
  if (rows > 2e7)
    throw InputError("settings.log_rate", g(rows) + " log rows is more than 2e7", sc.source);
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const VehicleSpec& v = sc.vehicles[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (sc.vehicles[j].name == v.name)
        throw InputError(vehicle_field(i) + ".name", "'" + v.name + "' given twice", sc.source);
    }
    if (!(v.control_rate > 0.0))
      throw InputError(vehicle_field(i) + ".controller.rate", "must be positive", sc.source);
    if (v.plan && v.plan->window >= static_cast<int>(sc.world.windows.size()))
      throw InputError(vehicle_field(i) + ".plan.window", "no such window", sc.source);
  }
  for (std::size_t k = 0; k < sc.criteria.size(); ++k) {
    const Criterion& c = sc.criteria[k];
    const std::string f = "criteria[" + std::to_string(k) + "]";
    const int n = static_cast<int>(sc.vehicles.size());
    if (c.vehicle < 0 || c.vehicle >= n)
      throw InputError(f + ".vehicle", "no such vehicle", sc.source);
    if (c.ratio_to >= n) throw InputError(f + ".ratio_to", "no such vehicle", sc.source);
    if (!c.max && !c.min) throw InputError(f, "needs max or min", sc.source);
  }
  for (const Impulse& imp : sc.impulses) {
    if (imp.agent < 0 || imp.agent >= static_cast<int>(sc.vehicles.size()))
      throw InputError("disturbances.impulses.vehicle", "no such vehicle", sc.source);
  }
  detail::validate_planar(sc);
  try {
    validate(scenario_wind(sc), sc.vehicles.size());
  } catch (const InputError& e) {
    // The file's names: disturbances.wind.gusts[i].duration, vehicles[i].drag.linear.
    std::string field = e.field();
    const std::string per_vehicle = "wind.vehicle_drag[";
    const std::size_t close = field.find(']');
    if (field.rfind(per_vehicle, 0) == 0 && close != std::string::npos) {
      field = "vehicles[" + field.substr(per_vehicle.size(), close - per_vehicle.size()) +
              "].drag" + field.substr(close + 1);
    } else {
      field = "disturbances." + field;
    }
    throw InputError(field, e.message(), sc.source);
  }
}

Wind scenario_wind(const Scenario& sc) {
  Wind wind = sc.wind;
  bool own = false;
  for (const VehicleSpec& v : sc.vehicles) own = own || v.drag.has_value();
  if (own) {
    wind.vehicle_drag.clear();
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
      const AirDrag& fallback = sc.wind.vehicle_drag.size() == sc.vehicles.size()
                                    ? sc.wind.vehicle_drag[i]
                                    : sc.wind.drag;
      wind.vehicle_drag.push_back(sc.vehicles[i].drag.value_or(fallback));
    }
  }
  return wind;
}

ScenarioResult run_scenario(const Scenario& sc, const ScenarioRunOptions& options) {
  validate(sc);
  // The world's geometry for the monitors.
  Geometry geo;
  for (const ScenarioWindow& w : sc.world.windows) {
    geo.frames.push_back(planning::window_frame(w.window));
    geo.frame_centres.push_back(w.window.centre);
    geo.frame_reach.push_back(0.5 * std::hypot(w.window.long_side, w.window.short_side) +
                              w.window.frame_width * 1.5 + w.window.thickness);
  }

  std::vector<std::unique_ptr<VehicleRun>> runs;
  std::vector<planning::VehicleShape> shapes;
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const VehicleSpec& spec = sc.vehicles[i];
    const std::string field = vehicle_field(i);
    auto run = std::make_unique<VehicleRun>(model::Vehicle(spec.params), &spec);
    if (spec.plan) {
      planning::PlanningProblem problem;
      problem.world = sc.world.obstacles.value_or(planning::World{});
      if (!sc.world.obstacles) {
        // Bounds around the waypoints and the window, for a plan in open space.
        planning::AlignedBox b{Vector3d::Constant(1e300), Vector3d::Constant(-1e300)};
        for (const auto& w : spec.plan->waypoints) {
          b.min = b.min.cwiseMin(w.position);
          b.max = b.max.cwiseMax(w.position);
        }
        b.min -= Vector3d::Constant(2.0);
        b.max += Vector3d::Constant(2.0);
        problem.world.bounds = b;
      }
      problem.waypoints = spec.plan->waypoints;
      if (spec.plan->window >= 0)
        problem.window = sc.world.windows[static_cast<std::size_t>(spec.plan->window)].window;
      problem.clearance = spec.plan->clearance;
      try {
        run->plan = planning::plan(problem, run->vehicle, spec.plan->options);
      } catch (const InputError& e) {
        throw InputError(field + ".plan." + e.field(), e.message(), sc.source);
      }
    }
    shapes.push_back(sc.world.windows.empty() ? planning::VehicleShape{}
                                              : planning::vehicle_shape(run->vehicle));
    runs.push_back(std::move(run));
  }
  if (sc.world.obstacles) {
    const double r = std::max(1e-6, runs.front()->vehicle.params().radius);
    geo.obstacles.emplace(*sc.world.obstacles, r, r);
  }

  std::vector<Agent> agents;
  const double duration = sc.settings.duration;
  auto progress_next = std::make_shared<double>(0.0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    VehicleRun& run = *runs[i];
    const VehicleSpec& spec = *run.spec;
    const std::string field = vehicle_field(i);
    std::vector<PhaseSpec> phases = spec.phases;
    if (phases.empty()) phases.push_back(PhaseSpec{"track", spec.controller, spec.reference, {}});
    // The phases' reference functions read the phase's start from the sequencer (a plain
    // pointer: the sequencer owns the functions, so no ownership cycle).
    auto holder = std::make_shared<const control::Sequencer*>(nullptr);
    std::vector<control::Phase> seq_phases;
    for (std::size_t p = 0; p < phases.size(); ++p) {
      const PhaseSpec& ph = phases[p];
      const std::string pf =
          spec.phases.empty() ? field : field + ".phases[" + std::to_string(p) + "]";
      auto start = [holder]() { return *holder ? (*holder)->phase_start_time() : 0.0; };
      auto ref = make_reference(ph.target, run, pf + ".target", start);
      run.references.push_back(ref);
      run.tracks_position.push_back(ph.controller.type != ScenarioControllerType::kAttitude ||
                                    ph.target.kind == ReferenceSpec::Kind::kWindowPassage);
      run.laws.emplace_back(run.vehicle, ph.controller.gains, ph.controller.options);
      run.law_gains.push_back(ph.controller.gains);
      control::Phase cp;
      cp.name = ph.name;
      cp.controller = make_law(run.vehicle, ph.controller);
      cp.reference = [ref, start](double tp) { return ref(start() + tp); };
      cp.until = make_condition(ph.until, sc.world, pf + ".until");
      seq_phases.push_back(std::move(cp));
    }
    run.sequencer = std::make_shared<control::Sequencer>(std::move(seq_phases));
    *holder = run.sequencer.get();

    Agent a{run.vehicle, spec.start, control::AnyController{}, {}, spec.control_rate, {}, {},
            {},          {}};
    if (spec.start_on_reference) {
      const control::Reference r0 = run.references.front()(0.0);
      a.initial.position = r0.flat.position;
      a.initial.velocity = r0.flat.velocity;
      flatness::FlatState fs;
      if (flatness::flat_state(r0.flat, run.vehicle, fs) == flatness::Singularity::kNone) {
        a.initial.R_WB = fs.R_WB;
        a.initial.omega_B = fs.omega_B;
        a.initial.rotor_speeds = fs.rotor_speeds;
      }
    }
    a.sequencer = run.sequencer;
    a.diagnostic_names = diagnostic_names();
    VehicleRun* rp = &run;
    a.diagnostics = [rp](double t, const model::State& s, const model::Command&, double* out) {
      const control::Sequencer& seq = *rp->sequencer;
      const auto p = static_cast<std::size_t>(seq.current_phase());
      control::Reference ref = rp->references[p](t);
      ref.flat.time = t;
      const bool tracks = rp->tracks_position[p];
      const Vector3d pos = tracks ? ref.flat.position : s.position;
      const Vector3d vel = tracks ? ref.flat.velocity : s.velocity;
      out[kPhase] = static_cast<double>(p);
      for (int k = 0; k < 3; ++k) {
        out[kXRef + k] = pos[k];
        out[kVxRef + k] = vel[k];
      }
      out[kYawRef] = ref.flat.yaw;
      out[kPositionError] = (s.position - pos).norm();
      // The attitude the law wants and its basin inequality [Lee10] (control/basin.hpp).
      Matrix3d R_des = ref.attitude;
      Vector3d e_omega = s.omega_B;
      if (!ref.has_attitude) {
        const control::GeometricOutput o = rp->laws[p].evaluate(s, ref);
        R_des = o.R_des;
        e_omega = o.e_omega;
      }
      out[kAttitudeError] = math::rotation_angle(R_des.transpose() * s.R_WB);
      const control::BasinMargins b =
          control::basin_margins(s.R_WB, R_des, e_omega, rp->vehicle.inertia(), rp->law_gains[p]);
      out[kTrackingMargin] = b.tracking_rate_margin;
      out[kAttitudeMargin] = b.attitude_rate_margin;
    };
    const planning::VehicleShape shape = shapes[i];
    const bool first = i == 0;
    auto progress = options.progress;
    a.disturbance = [rp, &geo, shape, first, progress, progress_next, duration](
                        double t, const model::State& s) {
      monitor(*rp, geo, shape, t, s);
      if (first && progress && t >= *progress_next * duration) {
        progress(std::min(1.0, t / duration));
        *progress_next += 0.01;
      }
      return model::Disturbance{};
    };
    agents.push_back(std::move(a));
  }

  Options o;
  o.duration = duration;
  o.physics_dt = sc.settings.physics_dt;
  o.log_rate = sc.settings.log_rate;
  o.impulses = sc.impulses;
  o.restitution = sc.restitution;
  o.friction = sc.friction;
  o.ground.mode = sc.world.ground ? GroundMode::kAuto : GroundMode::kOff;
  o.ground.height = sc.world.ground_height;
  o.ground.restitution = sc.world.ground_restitution;
  o.ground.friction = sc.world.ground_friction;
  o.wind = scenario_wind(sc);
  ScenarioResult result;
  if (detail::is_planar(sc)) {
    // Planar vehicles fly their own loop (sim/planar_flight.cpp), logged in the same columns.
    std::vector<const planning::Plan*> plans;
    for (const auto& run : runs) plans.push_back(run->plan ? &*run->plan : nullptr);
    std::vector<double> min_altitude;
    result.simulation =
        detail::fly_planar(sc, plans, diagnostic_names(), options.progress, min_altitude);
    for (std::size_t i = 0; i < runs.size(); ++i) runs[i]->min_altitude = min_altitude[i];
  } else {
    result.simulation = simulate(agents, o);
  }
  if (options.progress) options.progress(1.0);

  const double log_period = 1.0 / sc.settings.log_rate;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    VehicleRun& run = *runs[i];
    VehicleOutcome out;
    out.name = run.spec->name;
    out.plan = run.plan;
    const Log& log = result.simulation.logs[i];
    out.metrics = measure(log, run, log_period);
    const control::Sequencer& seq = *run.sequencer;
    double start = 0.0;
    int current = 0;
    const double end = log.samples.empty() ? 0.0 : log.samples.back().t;
    for (const control::SwitchEvent& e : seq.switches()) {
      out.phases.push_back({seq.phase(current).name, start, e.time, e.reason});
      start = e.time;
      current = e.to;
    }
    out.phases.push_back({seq.phase(current).name, start, end, ""});
    result.vehicles.push_back(std::move(out));
  }

  // The criteria.
  result.passed = !result.simulation.diverged;
  if (result.simulation.diverged) result.failure = result.simulation.message;
  for (const Criterion& c : sc.criteria) {
    CriterionOutcome r;
    r.criterion = c;
    const VehicleOutcome& v = result.vehicles[static_cast<std::size_t>(c.vehicle)];
    bool defined = true;
    double value = metric_value(v.metrics, c.metric, &defined);
    std::string what = v.name + " " + to_string(c.metric);
    if (c.ratio_to >= 0) {
      bool d2 = true;
      const VehicleOutcome& other = result.vehicles[static_cast<std::size_t>(c.ratio_to)];
      const double base = metric_value(other.metrics, c.metric, &d2);
      defined = defined && d2 && base > 0.0;
      value = defined ? value / base : 0.0;
      what += " / " + other.name + "'s";
    }
    // Stated the way a reader states them: angles in degrees, a ratio without a unit.
    const bool angle = c.metric == Metric::kMaxTilt && c.ratio_to < 0;
    const double k = angle ? 180.0 / std::numbers::pi : 1.0;
    const std::string unit = c.ratio_to >= 0 ? ""
                             : angle         ? " deg"
                                             : " " + std::string(metric_unit(c.metric));
    r.name = c.name;
    if (r.name.empty()) {
      r.name = what;
      if (c.min) r.name += " >= " + g(*c.min * k) + unit;
      if (c.max) r.name += std::string(c.min ? " and" : "") + " <= " + g(*c.max * k) + unit;
    }
    r.value = value;
    r.defined = defined;
    r.passed = defined && (!c.max || value <= *c.max) && (!c.min || value >= *c.min);
    if (!defined) {
      r.reason = r.name + ": " + what + ": nothing measured (" +
                 (c.metric == Metric::kRecovered ? std::string("never recovered")
                                                 : std::string("no window or obstacle in reach")) +
                 ")";
    } else if (!r.passed) {
      r.reason = r.name + ": " + what + " = " + g(value * k) + unit + ", " +
                 (c.max && value > *c.max ? "above the maximum " + g(*c.max * k)
                                          : "below the minimum " + g(*c.min * k)) +
                 unit;
    }
    if (!r.passed && result.passed) {
      result.passed = false;
      result.failure = r.reason;
    } else if (!r.passed && result.failure.empty()) {
      result.failure = r.reason;
    }
    result.criteria.push_back(std::move(r));
  }
  return result;
}

}  // namespace flatflight::sim

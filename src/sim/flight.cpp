#include "flatflight/sim/flight.hpp"

#include <algorithm>
#include <cmath>

#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/trajectory/refit.hpp"

namespace flatflight::sim {

const char* to_string(ControllerKind kind) {
  return kind == ControllerKind::kGeometric ? "geometric" : "hover";
}

ControllerKind controller_kind_from_name(std::string_view name, const std::string& field) {
  for (ControllerKind k : {ControllerKind::kGeometric, ControllerKind::kHover}) {
    if (name == to_string(k)) return k;
  }
  throw InputError(field, "expected geometric or hover, got '" + std::string(name) + "'");
}

namespace {

// One line per range: "must be in [1e-07, 1] s, got 1e-09".
void require_in(double value, const char* field, double lo, double hi, bool open_lo,
                const char* unit) {
  require_finite(value, field);
  if ((open_lo ? value > lo : value >= lo) && value <= hi) return;
  throw InputError(field, std::string("must be in ") + (open_lo ? "(" : "[") + format_number(lo) +
                              ", " + format_number(hi) + "]" + unit + ", got " +
                              format_number(value));
}

}  // namespace

void validate(const FlightCriteria& c) {
  const struct {
    const char* field;
    double value;
  } bounds[] = {
      {"max_rms_position_error", c.max_rms_position_error},
      {"max_position_error", c.max_position_error},
      {"max_final_position_error", c.max_final_position_error},
      {"max_tilt", c.max_tilt},
      {"max_saturated_fraction", c.max_saturated_fraction},
  };
  for (const auto& b : bounds) {
    require_finite(b.value, b.field);
    if (b.value < 0.0)
      throw InputError(b.field, "must not be negative, got " + format_number(b.value));
  }
}

void validate(const FlightSettings& s) {
  require_in(s.control_rate, "control_rate", kMinControlRate, kMaxControlRate, false, " Hz");
  require_in(s.physics_dt, "physics_dt", kMinPhysicsDt, kMaxPhysicsDt, false, " s");
  require_in(s.log_rate, "log_rate", 0.0, kMaxLogRate, true, " Hz");
  require_in(s.settle, "settle", 0.0, kMaxSettle, false, " s");
  validate(s.criteria);
}

FlightWork estimate_work(double T, const FlightSettings& s) {
  const long double run = static_cast<long double>(T) + s.settle;
  return {run / s.physics_dt, run * s.log_rate + 1};
}

void check_work(double T, const FlightSettings& s) {
  const FlightWork w = estimate_work(T, s);
  if (w.physics_steps > kMaxPhysicsSteps) {
    throw InputError("physics_dt", format_number(s.physics_dt) + " s over a run of " +
                                       format_number(T + s.settle) + " s is " +
                                       format_number(static_cast<double>(w.physics_steps), 3) +
                                       " physics steps, beyond the cap of " +
                                       format_number(kMaxPhysicsSteps));
  }
  if (w.log_samples > kMaxLogSamples) {
    throw InputError(
        "log_rate", format_number(s.log_rate) + " Hz over a run of " + format_number(T + s.settle) +
                        " s is " + format_number(static_cast<double>(w.log_samples), 3) +
                        " log samples, beyond the cap of " + format_number(kMaxLogSamples));
  }
  // The first sample is at t = 0; the trajectory window needs more than that one.
  if (static_cast<long double>(T) * s.log_rate < 1) {
    throw InputError("log_rate", format_number(s.log_rate) +
                                     " Hz logs fewer than 2 samples over the trajectory's " +
                                     format_number(T) + " s: its figures would come from nothing");
  }
}

std::string StartMismatch::describe() const {
  return "the vehicle starts " + format_number(position, 3) + " m and " +
         format_number(velocity, 3) + " m/s away from the trajectory's start";
}

model::State initial_state(const model::Vehicle& vehicle,
                           const trajectory::PiecewisePolynomial& traj,
                           const FlightSettings& settings) {
  if (settings.initial) return *settings.initial;
  const control::Reference start = control::reference_at(traj, 0.0, vehicle);
  model::State initial = model::hover_state(vehicle, start.flat.position);
  initial.R_WB = math::exp_so3(Eigen::Vector3d(0.0, 0.0, start.flat.yaw));
  return initial;
}

StartMismatch start_mismatch(const model::Vehicle& vehicle,
                             const trajectory::PiecewisePolynomial& traj,
                             const FlightSettings& settings) {
  const model::State s = initial_state(vehicle, traj, settings);
  const control::Reference r = control::reference_at(traj, 0.0, vehicle);
  return {(s.position - r.flat.position).norm(), (s.velocity - r.flat.velocity).norm()};
}

std::vector<CriterionResult> evaluate(const FlightCriteria& c, const FlightMetrics& m,
                                      bool diverged) {
  std::vector<CriterionResult> out = {
      {"rms_position_error", "trajectory", m.rms_position_error, c.max_rms_position_error, "m"},
      {"max_position_error", "trajectory", m.max_position_error, c.max_position_error, "m"},
      {"final_position_error", "end", m.final_position_error, c.max_final_position_error, "m"},
      {"max_tilt", "run", m.max_tilt, c.max_tilt, "rad"},
      {"saturated_fraction", "run", m.saturated_fraction, c.max_saturated_fraction, ""},
  };
  if (c.require_not_diverged) out.push_back({"diverged", "run", diverged ? 1.0 : 0.0, 0.0, ""});
  // A NaN measure fails (value <= bound is false).
  for (CriterionResult& r : out) r.pass = r.value <= r.bound;
  return out;
}

bool FlightResult::passed() const {
  return std::all_of(criteria.begin(), criteria.end(),
                     [](const CriterionResult& c) { return c.pass; });
}

control::AnyController make_controller(const model::Vehicle& vehicle, const FlightSettings& s) {
  if (s.controller == ControllerKind::kGeometric) {
    control::GeometricController c(vehicle, s.geometric_gains, s.geometric_options);
    if (s.motor_lag_compensation) return control::MotorLagCompensated(vehicle, std::move(c));
    return c;
  }
  control::HoverController c(vehicle, s.hover_gains);
  if (s.motor_lag_compensation) return control::MotorLagCompensated(vehicle, std::move(c));
  return c;
}

void check_flyable(const trajectory::PiecewisePolynomial& traj) {
  if (traj.dimension() != 3 && traj.dimension() != 4) {
    throw InputError("trajectory", "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                                       std::to_string(traj.dimension()));
  }
  // A reference beyond the simulator's divergence bounds cannot be flown; a feasibility
  // check against a vehicle without a speed limit would call it "within every limit".
  const Options bounds;
  const double max_position = trajectory::max_norm(traj, 0, 0, 3, 1e-9).value;
  const double max_speed = trajectory::max_norm(traj, 1, 0, 3, 1e-9).value;
  if (!(max_position <= bounds.max_position) || !(max_speed <= bounds.max_speed)) {
    throw InputError("trajectory", "reaches " + format_number(max_position, 3) + " m and " +
                                       format_number(max_speed, 3) +
                                       " m/s, beyond the simulator's bounds (" +
                                       format_number(bounds.max_position) + " m, " +
                                       format_number(bounds.max_speed) + " m/s)");
  }
}

FlightResult fly(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& traj,
                 const FlightSettings& settings) {
  check_flyable(traj);
  validate(settings);
  check_work(traj.total_duration(), settings);
  FlightResult out;
  out.vehicle = vehicle.name();
  out.settings = settings;
  out.trajectory = traj;
  const double T = traj.total_duration();
  out.metrics.duration = T;
  // Exact maxima (Bernstein branch and bound), not samples.
  out.metrics.max_speed = trajectory::max_norm(traj, 1, 0, 3, 1e-9).value;
  out.metrics.max_acceleration = trajectory::max_norm(traj, 2, 0, 3, 1e-9).value;
  out.feasibility = flatness::check_feasibility(traj, vehicle, settings.feasibility);

  // After the end: hold the final point (not the last sample, whose snap and rotor rates
  // need not be zero).
  const control::Reference end = control::reference_at(traj, T, vehicle);
  const control::Reference hold = control::Reference::hover(end.flat.position, end.flat.yaw);
  const ReferenceSource reference = [&traj, &vehicle, hold, T](double t) {
    return t < T ? control::reference_at(traj, t, vehicle) : hold;
  };

  const model::State initial = initial_state(vehicle, traj, settings);
  out.start = start_mismatch(vehicle, traj, settings);
  const flatness::SingularityTolerance tolerance = settings.geometric_options.singularity;
  DiagnosticsFn diagnostics = [&reference, &vehicle, tolerance](double t, const model::State& s,
                                                                const model::Command&,
                                                                double* values) {
    const control::Reference r = reference(t);
    const flatness::FlatOutput& f = r.flat;
    values[0] = f.position.x();
    values[1] = f.position.y();
    values[2] = f.position.z();
    values[3] = f.yaw;
    values[4] = (s.position - f.position).norm();
    Eigen::Matrix3d R_ref;
    flatness::body_frame_or_limit(f.acceleration + Eigen::Vector3d(0.0, 0.0, vehicle.gravity()),
                                  flatness::Heading(f.yaw), s.R_WB.col(2), R_ref, tolerance);
    values[5] = math::rotation_angle(s.R_WB.transpose() * R_ref);
  };
  const std::vector<Agent> agents{
      Agent{vehicle,
            initial,
            make_controller(vehicle, settings),
            reference,
            settings.control_rate,
            {},
            {"x_ref", "y_ref", "z_ref", "yaw_ref", "position_error", "attitude_error"},
            diagnostics,
            {}}};
  Options sim_options;
  sim_options.duration = T + settings.settle;
  sim_options.physics_dt = settings.physics_dt;
  sim_options.log_rate = settings.log_rate;
  sim_options.progress = settings.progress;
  out.simulation = simulate(agents, sim_options);

  const Log& log = out.simulation.logs[0];
  const std::size_t nd = log.diagnostic_names.size();
  FlightMetrics& m = out.metrics;
  double sum_sq = 0.0;
  std::size_t saturated = 0;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const LogSample& sample = log.samples[k];
    const double e = log.diagnostics[k * nd + 4];
    if (sample.t <= T) {
      sum_sq += e * e;
      ++m.trajectory_samples;
      if (e > m.max_position_error) {
        m.max_position_error = e;
        m.max_position_error_time = sample.t;
      }
    }
    const double cos_tilt = std::clamp(sample.state.R_WB(2, 2), -1.0, 1.0);
    m.max_tilt = std::max(m.max_tilt, std::acos(cos_tilt));
    for (int i = 0; i < vehicle.rotor_count(); ++i) {
      const model::Rotor& rotor = vehicle.rotor(i);
      const double w = sample.rotor_setpoints[i];
      const double eps = 1e-9 * rotor.max_speed;
      if (w <= rotor.min_speed + eps || w >= rotor.max_speed - eps) {
        ++saturated;
        break;
      }
    }
  }
  m.run_samples = log.samples.size();
  if (m.trajectory_samples > 0) {
    m.rms_position_error = std::sqrt(sum_sq / static_cast<double>(m.trajectory_samples));
  }
  if (m.run_samples > 0) {
    m.final_position_error = log.diagnostics[(m.run_samples - 1) * nd + 4];
    m.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(m.run_samples);
  }
  out.criteria = evaluate(settings.criteria, m, out.simulation.diverged);
  return out;
}

}  // namespace flatflight::sim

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

void validate(const FlightSettings& s) {
  const struct {
    const char* field;
    double value;
    bool in_range;
    const char* range;
  } checks[] = {
      {"control_rate", s.control_rate, s.control_rate > 0.0, "must be positive"},
      {"physics_dt", s.physics_dt, s.physics_dt > 0.0, "must be positive"},
      {"log_rate", s.log_rate, s.log_rate >= 0.0, "must not be negative"},
      {"settle", s.settle, s.settle >= 0.0, "must not be negative"},
  };
  for (const auto& c : checks) {
    require_finite(c.value, c.field);
    if (!c.in_range) throw InputError(c.field, c.range);
  }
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

FlightResult fly(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& traj,
                 const FlightSettings& settings) {
  if (traj.dimension() != 3 && traj.dimension() != 4) {
    throw InputError("trajectory", "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                                       std::to_string(traj.dimension()));
  }
  validate(settings);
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

  model::State initial;
  if (settings.initial) {
    initial = *settings.initial;
  } else {
    const control::Reference start = reference(0.0);
    initial = model::hover_state(vehicle, start.flat.position);
    initial.R_WB = math::exp_so3(Eigen::Vector3d(0.0, 0.0, start.flat.yaw));
  }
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
  out.simulation = simulate(agents, sim_options);

  const Log& log = out.simulation.logs[0];
  const std::size_t nd = log.diagnostic_names.size();
  FlightMetrics& m = out.metrics;
  double sum_sq = 0.0;
  std::size_t tracked = 0;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const double e = log.diagnostics[k * nd + 4];
    if (log.samples[k].t <= T) {
      sum_sq += e * e;
      ++tracked;
    }
    if (e > m.max_position_error) {
      m.max_position_error = e;
      m.max_position_error_time = log.samples[k].t;
    }
    const double cos_tilt = std::clamp(log.samples[k].state.R_WB(2, 2), -1.0, 1.0);
    m.max_tilt = std::max(m.max_tilt, std::acos(cos_tilt));
  }
  if (tracked > 0) m.rms_position_error = std::sqrt(sum_sq / static_cast<double>(tracked));
  if (!log.samples.empty()) {
    m.final_position_error = log.diagnostics[(log.samples.size() - 1) * nd + 4];
  }
  return out;
}

}  // namespace flatflight::sim

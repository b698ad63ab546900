#include "flatflight/sim/tracking.hpp"

#include <algorithm>
#include <cmath>

#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::sim {

TrackingResult track_trajectory(const model::Vehicle& vehicle,
                                const trajectory::PiecewisePolynomial& traj,
                                const TrackingOptions& o) {
  if (traj.dimension() != 3 && traj.dimension() != 4) {
    throw InputError("trajectory", "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                                       std::to_string(traj.dimension()));
  }
  require_finite(o.settle, "settle");
  if (o.settle < 0.0) throw InputError("settle", "must not be negative");
  const double T = traj.total_duration();
  // After the end: hold the final point (not the last sample, whose snap and rotor rates
  // need not be zero).
  const control::Reference end = control::reference_at(traj, T, vehicle);
  const control::Reference hold = control::Reference::hover(end.position, end.yaw);
  auto reference = [&](double t) {
    return t < T ? control::reference_at(traj, t, vehicle) : hold;
  };
  const control::GeometricController geometric(vehicle, o.geometric_gains, o.geometric_options);
  const control::HoverController hover(vehicle, o.hover_gains);

  model::State initial;
  if (o.initial) {
    initial = *o.initial;
  } else {
    const control::Reference start = reference(0.0);
    initial = model::hover_state(vehicle, start.position);
    initial.R_WB = math::exp_so3(Eigen::Vector3d(0.0, 0.0, start.yaw));
  }
  ControlLaw law = [&](double t, const model::State& s) {
    const control::Reference r = reference(t);
    const model::Command c = o.controller == TrackingController::kGeometric
                                 ? geometric.compute(s, r)
                                 : hover.compute(s, r);
    return o.motor_lag_compensation ? control::compensate_motor_lag(vehicle, c, r) : c;
  };
  DiagnosticsFn diagnostics = [&](double t, const model::State& s, const model::Command&,
                                  double* out) {
    const control::Reference r = reference(t);
    out[0] = r.position.x();
    out[1] = r.position.y();
    out[2] = r.position.z();
    out[3] = r.yaw;
    out[4] = (s.position - r.position).norm();
    const control::DesiredAttitude d = control::desired_attitude(
        r.acceleration + Eigen::Vector3d(0.0, 0.0, vehicle.gravity()), r.yaw, s.R_WB.col(2),
        control::kFreeFallThrust);
    out[5] = math::rotation_angle(s.R_WB.transpose() * d.R_des);
  };
  std::vector<Agent> agents{Agent{vehicle, initial, law, o.control_rate, {},
                                  {"x_ref", "y_ref", "z_ref", "yaw_ref", "position_error",
                                   "attitude_error"},
                                  diagnostics}};
  Options sim_options;
  sim_options.duration = T + o.settle;
  sim_options.physics_dt = o.physics_dt;
  sim_options.log_rate = o.log_rate;

  TrackingResult out;
  out.simulation = simulate(agents, sim_options);
  const Log& log = out.simulation.logs[0];
  const std::size_t nd = log.diagnostic_names.size();
  double sum_sq = 0.0;
  std::size_t tracked = 0;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const double e = log.diagnostics[k * nd + 4];
    if (log.samples[k].t <= T) {
      sum_sq += e * e;
      ++tracked;
    }
    if (e > out.max_position_error) {
      out.max_position_error = e;
      out.max_position_error_time = log.samples[k].t;
    }
    const double cos_tilt = std::clamp(log.samples[k].state.R_WB(2, 2), -1.0, 1.0);
    out.max_tilt = std::max(out.max_tilt, std::acos(cos_tilt));
  }
  if (tracked > 0) out.rms_position_error = std::sqrt(sum_sq / static_cast<double>(tracked));
  if (!log.samples.empty()) out.final_position_error = log.diagnostics[(log.samples.size() - 1) * nd + 4];
  return out;
}

}  // namespace flatflight::sim

#include "flatflight/model/planar.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::model {

void validate(const PlanarParams& p) {
  require_finite(p.mass, "mass");
  require_finite(p.inertia_xx, "inertia_xx");
  require_finite(p.gravity, "gravity");
  if (!(p.mass > 0.0)) throw InputError("mass", "must be positive");
  if (!(p.inertia_xx > 0.0)) throw InputError("inertia_xx", "must be positive");
  if (p.gravity < 0.0) throw InputError("gravity", "must not be negative");
}

PlanarState planar_derivative(const PlanarParams& p, const PlanarState& s, const PlanarInput& u) {
  PlanarState d;
  d.y = s.y_dot;
  d.z = s.z_dot;
  d.phi = s.phi_dot;
  d.y_dot = -(u.u1 / p.mass) * std::sin(s.phi);
  d.z_dot = (u.u1 / p.mass) * std::cos(s.phi) - p.gravity;
  d.phi_dot = u.u2 / p.inertia_xx;
  return d;
}

namespace {
PlanarState axpy(const PlanarState& s, const PlanarState& d, double h) {
  return {s.y + h * d.y,         s.z + h * d.z,         s.phi + h * d.phi,
          s.y_dot + h * d.y_dot, s.z_dot + h * d.z_dot, s.phi_dot + h * d.phi_dot};
}
}  // namespace

namespace {
// Classical RK4 with the input at the stages' times: u0 at t, u_half at t + h/2, u_full at
// t + h (all equal for a held input).
PlanarState rk4(const PlanarParams& p, const PlanarState& s, const PlanarInput& u0,
                const PlanarInput& u_half, const PlanarInput& u_full, double dt) {
  const PlanarState k1 = planar_derivative(p, s, u0);
  const PlanarState k2 = planar_derivative(p, axpy(s, k1, 0.5 * dt), u_half);
  const PlanarState k3 = planar_derivative(p, axpy(s, k2, 0.5 * dt), u_half);
  const PlanarState k4 = planar_derivative(p, axpy(s, k3, dt), u_full);
  PlanarState out = s;
  out = axpy(out, k1, dt / 6.0);
  out = axpy(out, k2, dt / 3.0);
  out = axpy(out, k3, dt / 3.0);
  out = axpy(out, k4, dt / 6.0);
  return out;
}

void require_positive(double v, const std::string& field) {
  require_finite(v, field);
  if (!(v > 0.0)) throw InputError(field, "must be positive");
}
}  // namespace

PlanarState planar_step_rk4(const PlanarParams& p, const PlanarState& s, const PlanarInput& u,
                            double dt) {
  return rk4(p, s, u, u, u, dt);
}

double PlanarVehicle::force_min() const {
  return rotor.thrust_coefficient * rotor.min_speed * rotor.min_speed;
}
double PlanarVehicle::force_max() const {
  return rotor.thrust_coefficient * rotor.max_speed * rotor.max_speed;
}

void validate(const PlanarVehicle& v) {
  validate(v.params);
  require_positive(v.arm_length, "arm_length");
  require_positive(v.rotor.thrust_coefficient, "rotor.thrust_coefficient");
  require_finite(v.rotor.min_speed, "rotor.min_speed");
  if (v.rotor.min_speed < 0.0) throw InputError("rotor.min_speed", "must not be negative");
  require_positive(v.rotor.max_speed, "rotor.max_speed");
  if (!(v.rotor.max_speed > v.rotor.min_speed))
    throw InputError("rotor.max_speed", "must exceed min_speed");
  require_finite(v.rotor.motor_time_constant, "rotor.motor_time_constant");
  if (v.rotor.motor_time_constant < 0.0)
    throw InputError("rotor.motor_time_constant", "must not be negative");
  if (!std::isfinite(v.force_max()))
    throw InputError("rotor.thrust_coefficient", "with max_speed gives an infinite force");
}

PlanarVehicle planar_vehicle(const VehicleParams& p) {
  validate(p);
  PlanarVehicle v;
  v.name = p.name;
  v.params.mass = p.mass;
  v.params.inertia_xx = p.inertia(0, 0);
  v.params.gravity = p.gravity;
  const Rotor& r0 = p.rotors.front();
  double kF = 0.0, arm = 0.0;
  for (const Rotor& r : p.rotors) {
    if (r.min_speed != r0.min_speed || r.max_speed != r0.max_speed ||
        r.motor_time_constant != r0.motor_time_constant) {
      throw InputError("rotors",
                       "a planar vehicle needs rotors alike in speed range and time constant");
    }
    kF += r.thrust_coefficient;
    arm += std::abs(r.position_B.y());
  }
  v.rotor.thrust_coefficient = 0.5 * kF;
  v.rotor.min_speed = r0.min_speed;
  v.rotor.max_speed = r0.max_speed;
  v.rotor.motor_time_constant = r0.motor_time_constant;
  v.arm_length = arm / static_cast<double>(p.rotors.size());
  validate(v);
  return v;
}

PlanarInput planar_input_from_forces(const PlanarVehicle& v, const Eigen::Vector2d& f) {
  return {f[0] + f[1], v.arm_length * (f[0] - f[1])};
}

Eigen::Vector2d planar_forces_from_speeds(const PlanarVehicle& v, const Eigen::Vector2d& w) {
  return v.rotor.thrust_coefficient * w.cwiseProduct(w);
}

Eigen::Vector2d planar_speeds_from_forces(const PlanarVehicle& v, const Eigen::Vector2d& f) {
  return (f.cwiseMax(0.0) / v.rotor.thrust_coefficient).cwiseSqrt();
}

PlanarMix planar_mix(const PlanarVehicle& v, const PlanarInput& request) {
  const double lo = v.force_min(), hi = v.force_max();
  PlanarMix out;
  // Thrust first: each rotor's share of u1, within the rotors' range.
  const double half = std::clamp(0.5 * request.u1, lo, hi);
  // Then the moment: F_0,1 = u1/2 +- d with d = u2 / (2 L), scaled into the room left.
  const double d_request = 0.5 * request.u2 / v.arm_length;
  const double room = std::min(half - lo, hi - half);
  const double d = std::clamp(d_request, -room, room);
  out.forces = Eigen::Vector2d(half + d, half - d);
  out.achieved = planar_input_from_forces(v, out.forces);
  out.saturated = half != 0.5 * request.u1 || d != d_request;
  return out;
}

double planar_thrust_for_moment(const PlanarVehicle& v, double u1, double u2) {
  const double need = std::abs(u2) / v.arm_length;  // F_0 - F_1 in absolute value
  const double lo = 2.0 * v.force_min() + need, hi = 2.0 * v.force_max() - need;
  if (lo > hi) return v.force_min() + v.force_max();
  return std::clamp(u1, lo, hi);
}

PlanarVehicleState planar_hover_state(const PlanarVehicle& v, double y, double z) {
  PlanarVehicleState s;
  s.body.y = y;
  s.body.z = z;
  const double f = 0.5 * v.params.mass * v.params.gravity;
  s.rotor_speeds = planar_speeds_from_forces(v, Eigen::Vector2d(f, f));
  return s;
}

PlanarVehicleState planar_vehicle_step(const PlanarVehicle& v, const PlanarVehicleState& s,
                                       const Eigen::Vector2d& setpoints, double dt) {
  const Eigen::Vector2d w_cmd = setpoints.cwiseMax(v.rotor.min_speed).cwiseMin(v.rotor.max_speed);
  const double tau = v.rotor.motor_time_constant;
  auto speeds_at = [&](double h) -> Eigen::Vector2d {
    if (!(tau > 0.0)) return w_cmd;
    return w_cmd + (s.rotor_speeds - w_cmd) * std::exp(-h / tau);
  };
  auto input_at = [&](const Eigen::Vector2d& w) {
    return planar_input_from_forces(v, planar_forces_from_speeds(v, w));
  };
  // Without a lag the speeds jump to the set-point at the step's start, as in the 3D model.
  const Eigen::Vector2d w0 = tau > 0.0 ? s.rotor_speeds : w_cmd;
  PlanarVehicleState out;
  out.body = rk4(v.params, s.body, input_at(w0), input_at(speeds_at(0.5 * dt)),
                 input_at(speeds_at(dt)), dt);
  out.rotor_speeds = speeds_at(dt);
  return out;
}

}  // namespace flatflight::model

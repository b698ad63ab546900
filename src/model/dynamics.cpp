#include "flatflight/model/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "flatflight/math/so3.hpp"

namespace flatflight::model {

State hover_state(const Vehicle& vehicle, const Vector3d& position) {
  State s;
  s.position = position;
  s.rotor_speeds = vehicle.hover_rotor_speeds();
  return s;
}

RotorVector rotor_speed_setpoints(const Vehicle& vehicle, const Command& command) {
  if (command.kind == Command::Kind::kThrustMoment) {
    return vehicle.speeds_from_forces(vehicle.mix(command.thrust, command.moment_B).forces);
  }
  RotorVector w = command.rotor_speeds;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const Rotor& r = vehicle.rotor(static_cast<int>(i));
    w[i] = std::isnan(w[i]) ? r.min_speed : std::clamp(w[i], r.min_speed, r.max_speed);
  }
  return w;
}

RigidBodyDerivative rigid_body_derivative(const Vehicle& vehicle, const State& s,
                                          const RotorVector& rotor_speeds,
                                          const Disturbance& d) {
  return rigid_body_derivative(vehicle, s, vehicle.wrench_from_speeds(rotor_speeds), d);
}

RigidBodyDerivative rigid_body_derivative(const Vehicle& vehicle, const State& s,
                                          const Vector4d& wrench, const Disturbance& d) {
  const VehicleParams& p = vehicle.params();
  Vector3d force_B(0.0, 0.0, wrench[0]);
  const Vector3d v_air = s.velocity - d.air_velocity_W;  // drag sees the air, not the ground
  if (!p.linear_drag.isZero() || !p.quadratic_drag.isZero()) {
    const Vector3d v_B = s.R_WB.transpose() * v_air;
    force_B -= p.linear_drag.cwiseProduct(v_B) +
               p.quadratic_drag.cwiseProduct(v_B.cwiseAbs().cwiseProduct(v_B));
  }
  Vector3d force_W = d.force_W;
  if (d.air_drag_linear != 0.0 || d.air_drag_quadratic != 0.0) {
    force_W -= (d.air_drag_linear + d.air_drag_quadratic * v_air.norm()) * v_air;
  }
  RigidBodyDerivative out;
  out.velocity = s.velocity;
  out.acceleration = (s.R_WB * force_B + force_W) / p.mass;
  out.acceleration.z() -= p.gravity;
  out.R_dot = s.R_WB * math::hat(s.omega_B);
  const Vector3d moment = wrench.tail<3>() + d.torque_B;
  // [docs/math.md] J w' = u2 - w x J w
  out.omega_dot =
      vehicle.inertia_inverse() * (moment - s.omega_B.cross(vehicle.inertia() * s.omega_B));
  return out;
}

Integrator::Integrator(Vehicle vehicle, double dt) : vehicle_(std::move(vehicle)), dt_(dt) {
  const Vehicle& v = vehicle_;
  const auto n = static_cast<Eigen::Index>(v.rotor_count());
  decay_start_.resize(n);
  decay_half_.resize(n);
  decay_full_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = v.rotor(static_cast<int>(i)).motor_time_constant;
    decay_start_[i] = tau > 0.0 ? 1.0 : 0.0;  // without lag the set-point acts at once
    decay_half_[i] = tau > 0.0 ? std::exp(-0.5 * dt / tau) : 0.0;
    decay_full_[i] = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
  }
}

namespace {
// The RK4 update of R leaves SO(3) by O(h^5) per step, which one Newton-Schulz step squares
// away. At |omega| h of order 1 (a spin-up far beyond the step the simulator was set up
// for) the drift is large and RK4's polynomial in h hat(omega) even amplifies it; then
// project exactly (SVD), so R stays a rotation whatever the step.
Matrix3d back_onto_so3(const Matrix3d& R) {
  const Matrix3d M = R.transpose() * R;
  if ((M - Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-7) {
    return 0.5 * R * (3.0 * Matrix3d::Identity() - M);
  }
  return math::project_to_so3(R);
}

State advance(const State& s0, const RigidBodyDerivative& k, double h) {
  State s;
  s.position = s0.position + h * k.velocity;
  s.velocity = s0.velocity + h * k.acceleration;
  s.R_WB = s0.R_WB + h * k.R_dot;
  s.omega_B = s0.omega_B + h * k.omega_dot;
  return s;
}
}  // namespace

State Integrator::step(const State& s0, const RotorSpeedCommand& command,
                       const Disturbance& disturbance) const {
  const Vehicle& v = vehicle_;
  const double h = dt_;
  const RotorVector& w_cmd = command.speeds;
  // Exact motor-lag solution at the stage times 0, h/2 and h.
  const RotorVector w0 = w_cmd + decay_start_.cwiseProduct(s0.rotor_speeds - w_cmd);
  const RotorVector w_half = w_cmd + decay_half_.cwiseProduct(s0.rotor_speeds - w_cmd);
  const RotorVector w_full = w_cmd + decay_full_.cwiseProduct(s0.rotor_speeds - w_cmd);

  // The rotor wrench depends on the stage time only: three evaluations serve four stages.
  const Vector4d u0 = v.wrench_from_speeds(w0);
  const Vector4d u_half = v.wrench_from_speeds(w_half);
  const Vector4d u_full = v.wrench_from_speeds(w_full);
  const RigidBodyDerivative k1 = rigid_body_derivative(v, s0, u0, disturbance);
  const RigidBodyDerivative k2 = rigid_body_derivative(v, advance(s0, k1, 0.5 * h), u_half, disturbance);
  const RigidBodyDerivative k3 = rigid_body_derivative(v, advance(s0, k2, 0.5 * h), u_half, disturbance);
  const RigidBodyDerivative k4 = rigid_body_derivative(v, advance(s0, k3, h), u_full, disturbance);

  const double c = h / 6.0;
  State s;
  s.position = s0.position + c * (k1.velocity + 2.0 * (k2.velocity + k3.velocity) + k4.velocity);
  s.velocity = s0.velocity +
               c * (k1.acceleration + 2.0 * (k2.acceleration + k3.acceleration) + k4.acceleration);
  s.R_WB = back_onto_so3(s0.R_WB + c * (k1.R_dot + 2.0 * (k2.R_dot + k3.R_dot) + k4.R_dot));
  s.omega_B = s0.omega_B +
              c * (k1.omega_dot + 2.0 * (k2.omega_dot + k3.omega_dot) + k4.omega_dot);
  s.rotor_speeds = w_full;
  return s;
}

State step_rk4(const Vehicle& vehicle, const State& state, const RotorSpeedCommand& command,
               const Disturbance& disturbance, double dt) {
  return Integrator(vehicle, dt).step(state, command, disturbance);
}

void apply_impulse(const Vehicle& vehicle, State& state, const Vector3d& linear_impulse_W,
                   const Vector3d& angular_impulse_B) {
  state.velocity += linear_impulse_W / vehicle.mass();
  state.omega_B += vehicle.inertia_inverse() * angular_impulse_B;
}

Vector3d angular_momentum_W(const Vehicle& vehicle, const State& s) {
  return s.R_WB * (vehicle.inertia() * s.omega_B);
}

double rotational_kinetic_energy(const Vehicle& vehicle, const State& s) {
  return 0.5 * s.omega_B.dot(vehicle.inertia() * s.omega_B);
}

}  // namespace flatflight::model

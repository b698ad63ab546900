#pragma once
// Newton-Euler dynamics of docs/math.md with rotor speeds as state, and a fixed-step integrator.
//
//   m r'' = -m g e3 + R (sum F_i) e3 + R F_drag(v_B) + F_air(v_a) + f_ext,  v_a = v - v_wind
//   J w'  = u2 - w x J w + tau_ext,      R' = R hat(w),
//   w_i'  = (w_i,cmd - w_i) / tau_i      (first-order motor lag, set-points saturated)
//
// Integrator: classical RK4 on (p, v, R, omega) with R carried as a 3x3 matrix and pulled
// back onto SO(3) after every step by one Newton-Schulz step (the drift of a step is
// O(h^5), so the projection keeps fourth order and R orthonormal to ~1e-15; should the drift
// exceed 1e-7, at |omega| h of order 1, the exact SVD projection is used). The motor lag
// is linear with a set-point that is constant over the step, so it is integrated exactly:
// every RK stage uses w(t + c h) = w_cmd + (w(t) - w_cmd) exp(-c h / tau). That makes the
// step unconditionally stable in the lag for any h / tau (a stiff lag cannot blow it up).
#include "flatflight/model/state.hpp"

namespace flatflight::model {

// External force (world frame) and torque (body frame), and the air the vehicle flies in,
// all constant over a step. Drag acts on the air-relative velocity v_a = v - air_velocity_W:
// the vehicle's own (VehicleParams::linear_drag, quadratic_drag, body axes) and the isotropic
// F = -(air_drag_linear + air_drag_quadratic |v_a|) v_a (world frame), which gives wind a
// force on a vehicle whose parameters carry no drag.
struct Disturbance {
  Vector3d force_W = Vector3d::Zero();
  Vector3d torque_B = Vector3d::Zero();
  Vector3d air_velocity_W = Vector3d::Zero();  // m/s, the wind at the vehicle
  double air_drag_linear = 0.0;                // N/(m/s)
  double air_drag_quadratic = 0.0;             // N/(m/s)^2
};

// What the rotor speeds were commanded to, already saturated (see rotor_speed_setpoints).
struct RotorSpeedCommand {
  RotorVector speeds;
};

struct RigidBodyDerivative {
  Vector3d velocity;      // p'
  Vector3d acceleration;  // v'
  Matrix3d R_dot;         // R'
  Vector3d omega_dot;     // omega'
};

// The rigid-body derivative at a state whose rotors spin at `rotor_speeds`.
RigidBodyDerivative rigid_body_derivative(const Vehicle& vehicle, const State& state,
                                          const RotorVector& rotor_speeds,
                                          const Disturbance& disturbance);
// The same with the rotors' wrench [u1; u2] already computed.
RigidBodyDerivative rigid_body_derivative(const Vehicle& vehicle, const State& state,
                                          const Vector4d& rotor_wrench,
                                          const Disturbance& disturbance);

// A fixed-step integrator for one vehicle; precomputes the motor-lag decay for its step.
// Holds its own copy of the vehicle (nothing to keep alive beside it).
class Integrator {
 public:
  Integrator(Vehicle vehicle, double dt);
  double dt() const { return dt_; }
  const Vehicle& vehicle() const { return vehicle_; }
  // One step. `command` must already be saturated; it is held over the step.
  State step(const State& state, const RotorSpeedCommand& command,
             const Disturbance& disturbance = {}) const;

 private:
  Vehicle vehicle_;
  double dt_;
  // Per rotor: 1 (0 without lag), exp(-h/(2 tau)), exp(-h/tau).
  RotorVector decay_start_, decay_half_, decay_full_;
};

// Convenience: one RK4 step (builds an Integrator each call; use Integrator in loops).
State step_rk4(const Vehicle& vehicle, const State& state, const RotorSpeedCommand& command,
               const Disturbance& disturbance, double dt);

// An impulse (a collision): linear impulse in the world frame (N s), angular impulse in the
// body frame (N m s); velocities jump by J/m and J^-1 L.
void apply_impulse(const Vehicle& vehicle, State& state, const Vector3d& linear_impulse_W,
                   const Vector3d& angular_impulse_B);

// Energy and momentum, for conservation checks and logs.
Vector3d angular_momentum_W(const Vehicle& vehicle, const State& state);
double rotational_kinetic_energy(const Vehicle& vehicle, const State& state);

}  // namespace flatflight::model

#pragma once
// The planar (y-z) quadrotor of the lecture and docs/math.md, its own small type:
//   y'' = -(u1/m) sin(phi),   z'' = (u1/m) cos(phi) - g,   Ixx phi'' = u2.
// It is the 3D model restricted to motion in the y-z plane with R = Rx(phi).
//
// PlanarVehicle adds the actuators: two rotors on the body y axis, rotor 0 at y_B = +L and
// rotor 1 at y_B = -L, each with the force F_i = kF w_i^2 along b3, w_i in [min, max] and the
// first-order motor lag w_i' = (w_i,cmd - w_i) / tau of the 3D model (model/dynamics.hpp):
//   u1 = F_0 + F_1,   u2 = L (F_0 - F_1)        (the moment of F e3 at (0, +-L, 0) about x).
// planar_vehicle() derives it from a 3D vehicle (docs/vehicles.md, "Planar vehicle").
#include <Eigen/Core>
#include <string>

#include "flatflight/model/vehicle.hpp"

namespace flatflight::model {

struct PlanarParams {
  double mass = 0.0;        // kg
  double inertia_xx = 0.0;  // kg m^2
  double gravity = 9.81;    // m/s^2
};

struct PlanarState {
  double y = 0.0, z = 0.0, phi = 0.0;           // m, m, rad
  double y_dot = 0.0, z_dot = 0.0, phi_dot = 0.0;  // m/s, m/s, rad/s
};

struct PlanarInput {
  double u1 = 0.0;  // N, thrust along the body z axis
  double u2 = 0.0;  // N m, moment about x
};

// Throws InputError("mass" / "inertia_xx" / "gravity") for non-positive or non-finite values.
void validate(const PlanarParams& params);

PlanarState planar_derivative(const PlanarParams& params, const PlanarState& state,
                              const PlanarInput& input);
// One classical RK4 step with the input held.
PlanarState planar_step_rk4(const PlanarParams& params, const PlanarState& state,
                            const PlanarInput& input, double dt);

// One of the two rotors (both alike).
struct PlanarRotor {
  double thrust_coefficient = 0.0;   // kF, N/(rad/s)^2
  double min_speed = 0.0;            // rad/s
  double max_speed = 0.0;            // rad/s
  double motor_time_constant = 0.0;  // s; 0: no lag
};

struct PlanarVehicle {
  std::string name;
  PlanarParams params;
  double arm_length = 0.0;  // L, m: the rotors' distance from the centre along b2
  PlanarRotor rotor;
  double force_min() const;  // N per rotor, kF w_min^2
  double force_max() const;  // N per rotor, kF w_max^2
};

// Throws InputError naming the field ("arm_length", "rotor.max_speed", ... or the params').
void validate(const PlanarVehicle& vehicle);

// The planar vehicle of a 3D one: its mass, J_xx and gravity; the 3D rotors' total thrust
// range split over the two rotors (kF = sum kF_i / 2, the speeds and time constant of the
// rotors, which must be alike); arm L = the mean |y_B| of the 3D rotors, so that L (F_max -
// F_min) is the 3D vehicle's largest roll moment (the X layout's L/sqrt 2, the plus layout's
// L/2 with its pair on +-y). Drag is not carried over. Throws InputError("rotors", ...) when
// the rotors differ in speed range or time constant, or the vehicle's (validate).
PlanarVehicle planar_vehicle(const VehicleParams& params);

// Rotor forces (F_0, F_1) <-> the input, and rotor speeds <-> forces (no reversal).
PlanarInput planar_input_from_forces(const PlanarVehicle& vehicle, const Eigen::Vector2d& forces);
Eigen::Vector2d planar_forces_from_speeds(const PlanarVehicle& vehicle,
                                          const Eigen::Vector2d& speeds);
Eigen::Vector2d planar_speeds_from_forces(const PlanarVehicle& vehicle,
                                          const Eigen::Vector2d& forces);

struct PlanarMix {
  Eigen::Vector2d forces = Eigen::Vector2d::Zero();  // N, within [force_min, force_max]
  PlanarInput achieved;                              // what the forces produce
  bool saturated = false;  // the request was outside what the rotors can produce
};
// The saturating mixer, with the 3D mixer's priority (Vehicle::mix): u1 clamped to
// [2 F_min, 2 F_max] first, then u2 scaled down to the largest fraction that keeps both
// rotors within their limits.
PlanarMix planar_mix(const PlanarVehicle& vehicle, const PlanarInput& request);
// Attitude priority (control::ThrustRange in the plane): u1 moved into the interval
// [2 F_min + |u2|/L, 2 F_max - |u2|/L] in which the whole u2 fits, its middle when empty.
double planar_thrust_for_moment(const PlanarVehicle& vehicle, double u1, double u2);

// The planar vehicle's state: the rigid body and its rotor speeds.
struct PlanarVehicleState {
  PlanarState body;
  Eigen::Vector2d rotor_speeds = Eigen::Vector2d::Zero();  // rad/s (actual, after the lag)
};
// At rest at (y, z), level, the rotors at hover speed.
PlanarVehicleState planar_hover_state(const PlanarVehicle& vehicle, double y = 0.0, double z = 0.0);
// One RK4 step with the set-points (clamped to [min, max]) held; the lag integrated exactly
// at every stage, w(t + c h) = w_cmd + (w(t) - w_cmd) exp(-c h / tau), as the 3D
// integrator does (model/dynamics.hpp).
PlanarVehicleState planar_vehicle_step(const PlanarVehicle& vehicle,
                                       const PlanarVehicleState& state,
                                       const Eigen::Vector2d& speed_setpoints, double dt);

}  // namespace flatflight::model

#pragma once
// The 3D differential-flatness map of a quadrotor, both directions [MK11, Fae18, docs/math.md].
//
// Forward: (r, v, a, j, s, psi, psi', psi'') -> R, omega, omega', u1, u1', u1'', u2, rotor
// forces and speeds; with crackle and psi''' also omega'', u2', and the rates of the rotor
// forces and speeds. R is the geometric controller's desired attitude (docs/math.md):
//   b3 = t/|t|, t = a + g e3;  c = [cos psi, sin psi, 0];  b2 = b3 x c / |b3 x c|;  b1 = b2 x b3.
// Every derivative is exact (derivatives of the normalisations, no small-angle or
// r ~ psi' (e3.b3) shortcut), so a finite-difference check holds to rounding.
// Inverse: (r, v, R, omega, u1, u1', u1'', u2) -> the flat outputs through snap and psi''.
#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/vehicle.hpp"

namespace flatflight::flatness {

// The full state and inputs along a flat trajectory at one instant.
struct FlatState {
  FlatOutput flat;                                  // the sample it came from
  Matrix3d R_WB = Matrix3d::Identity();             // body to world, columns b1 b2 b3
  math::EulerZXY euler;                             // Z-X-Y angles of R_WB (docs/math.md)
  Vector4d quaternion_wxyz = Vector4d(1, 0, 0, 0);  // (w, x, y, z), w >= 0
  Vector3d omega_B = Vector3d::Zero();              // rad/s, body frame
  Vector3d omega_dot_B = Vector3d::Zero();          // rad/s^2
  Vector3d omega_ddot_B = Vector3d::Zero();         // rad/s^3 (needs crackle, yaw jerk)
  double thrust = 0.0;                              // u1, N
  double thrust_rate = 0.0;                         // u1', N/s
  double thrust_acceleration = 0.0;                 // u1'', N/s^2
  double thrust_jerk = 0.0;                         // u1''', N/s^3 (needs crackle)
  Vector3d moment_B = Vector3d::Zero();             // u2 = J omega' + omega x J omega, N m
  Vector3d moment_rate_B = Vector3d::Zero();        // u2', N m/s (needs crackle, yaw jerk)
  model::RotorVector rotor_forces;                  // N, exact inverse allocation (unsaturated)
  model::RotorVector rotor_force_rates;             // N/s
  model::RotorVector rotor_speeds;                  // rad/s, sqrt(F / kF); 0 where F <= 0
  model::RotorVector rotor_speed_rates;             // rad/s^2, F' / (2 kF w); 0 where w = 0
  bool negative_rotor_force = false;                // some F_i < 0: no rotor speed produces it
};

// The forward map. Returns Singularity::kNone and fills `out`, or the kind of singular point
// (out is then left as it was). No heap allocation; never produces NaN for finite input.
Singularity flat_state(const FlatOutput& flat, const model::Vehicle& vehicle, FlatState& out,
                       const SingularityTolerance& tolerance = {});
// Throwing form: SingularityError(kind, flat.time) at a singular point.
FlatState flat_state(const FlatOutput& flat, const model::Vehicle& vehicle,
                     const SingularityTolerance& tolerance = {});

// The lean forward map for hot loops (a feasibility scan, a reference at the control rate):
// what a controller and the rotors need, without Euler angles, quaternion, third derivatives
// or rotor speeds. R, omega and omega' come from attitude_from_flat (attitude.hpp), the one
// closed-form derivation; u1 = m |t| and u2 = J omega' + omega x J omega. Agrees with
// flat_state to rounding (tested).
struct FlatInputs {
  Matrix3d R_WB = Matrix3d::Identity();
  Vector3d omega_B = Vector3d::Zero();
  Vector3d omega_dot_B = Vector3d::Zero();
  double thrust = 0.0, thrust_rate = 0.0, thrust_acceleration = 0.0;  // u1, u1', u1''
  Vector3d moment_B = Vector3d::Zero();                               // u2
  model::RotorVector rotor_forces;                                    // N, unsaturated
};
Singularity flat_inputs(const FlatOutput& flat, const model::Vehicle& vehicle, FlatInputs& out,
                        const SingularityTolerance& tolerance = {});

// What the inverse map needs: the state (without rotor speeds) and the inputs with the
// thrust's first two derivatives.
struct StateAndInputs {
  double time = 0.0;
  Vector3d position = Vector3d::Zero();
  Vector3d velocity = Vector3d::Zero();
  Matrix3d R_WB = Matrix3d::Identity();
  Vector3d omega_B = Vector3d::Zero();
  double thrust = 0.0;                   // u1, N
  double thrust_rate = 0.0;              // u1', N/s
  double thrust_acceleration = 0.0;      // u1'', N/s^2
  Vector3d moment_B = Vector3d::Zero();  // u2, N m
};
StateAndInputs state_and_inputs(const FlatState& s);

// The inverse map: a = u1 b3/m - g e3, j = (u1' b3 + u1 b3')/m, s = (u1'' b3 + 2 u1' b3' +
// u1 b3'')/m with b3' = R (omega x e3), b3'' = R (omega' x e3 + omega x (omega x e3)),
// omega' = J^-1 (u2 - omega x J omega); psi from b2 . c = 0 with b1 . c > 0 (the forward
// construction), psi' and psi'' from its first two derivatives. psi is returned in
// (-pi, pi]. Singularity::kYawUnobservable where |b3 . e3| < tolerance.heading.
Singularity flat_output_from_state(const StateAndInputs& state, const model::Vehicle& vehicle,
                                   FlatOutput& out, const SingularityTolerance& tolerance = {});
FlatOutput flat_output_from_state(const StateAndInputs& state, const model::Vehicle& vehicle,
                                  const SingularityTolerance& tolerance = {});

}  // namespace flatflight::flatness

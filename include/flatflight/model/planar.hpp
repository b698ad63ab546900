#pragma once
// The planar (y-z) quadrotor of the lecture and docs/math.md, its own small type:
//   y'' = -(u1/m) sin(phi),   z'' = (u1/m) cos(phi) - g,   Ixx phi'' = u2.
// It is the 3D model restricted to motion in the y-z plane with R = Rx(phi).
#include <Eigen/Core>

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

}  // namespace flatflight::model

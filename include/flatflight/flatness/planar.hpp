#pragma once
// Differential flatness of the planar (y-z) quadrotor of the lecture and docs/math.md, both ways:
//   y'' = -(u1/m) sin phi,   z'' = (u1/m) cos phi - g,   Ixx phi'' = u2.
// With b = (-sin phi, cos phi) the thrust direction in the y-z plane and e = (cos phi,
// sin phi) = -db/dphi, the flat outputs (y, z) and their derivatives give
//   (y'', z'' + g)  = (u1/m) b                                         (2nd derivative)
//   (y''', z''')    = (u1'/m) b - (u1/m) phi' e                          (3rd)
//   (y'''', z'''')  = (u1''/m - (u1/m) phi'^2) b - (2 u1' phi' + u1 phi'')/m e   (4th)
// so phi = atan2(-y'', z'' + g), u1 = m |(y'', z'' + g)|, u1' = m j.b, phi' = -m j.e / u1,
// u1'' = m s.b + u1 phi'^2, phi'' = -(m s.e + 2 u1' phi') / u1, u2 = Ixx phi''.
// (The lecture's garbled vectors list these relations; this is the form that is implemented.)
#include <Eigen/Core>

#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/model/planar.hpp"

namespace flatflight::flatness {

using Eigen::Vector2d;

// Flat outputs (y, z) and derivatives through snap.
struct PlanarFlatOutput {
  double time = 0.0;
  Vector2d position = Vector2d::Zero();      // (y, z), m
  Vector2d velocity = Vector2d::Zero();      // m/s
  Vector2d acceleration = Vector2d::Zero();  // m/s^2
  Vector2d jerk = Vector2d::Zero();          // m/s^3
  Vector2d snap = Vector2d::Zero();          // m/s^4
};

// The state, the inputs with the thrust's derivatives, and phi''.
struct PlanarFlatState {
  model::PlanarState state;
  double phi_ddot = 0.0;  // rad/s^2
  double u1 = 0.0;        // N
  double u1_dot = 0.0;    // N/s
  double u1_ddot = 0.0;   // N/s^2
  double u2 = 0.0;        // N m
  model::PlanarInput input() const { return {u1, u2}; }
};

// Forward map; Singularity::kFreeFall (and `out` untouched) where |(y'', z'' + g)| <
// tolerance.thrust.
Singularity planar_flat_state(const PlanarFlatOutput& flat, const model::PlanarParams& params,
                              PlanarFlatState& out, const SingularityTolerance& tolerance = {});
// Throwing form (SingularityError with flat.time).
PlanarFlatState planar_flat_state(const PlanarFlatOutput& flat, const model::PlanarParams& params,
                                  const SingularityTolerance& tolerance = {});

// Inverse map through the relations above (never singular: u1 = 0 is allowed).
PlanarFlatOutput planar_flat_output(const PlanarFlatState& state, const model::PlanarParams& params,
                                    double time = 0.0);

}  // namespace flatflight::flatness

#include "flatflight/flatness/planar.hpp"

#include <cmath>

#include "or_throw.hpp"

namespace flatflight::flatness {

Singularity planar_flat_state(const PlanarFlatOutput& flat, const model::PlanarParams& params,
                              PlanarFlatState& out, const SingularityTolerance& tolerance) {
  const double m = params.mass;
  const Vector2d t = flat.acceleration + Vector2d(0.0, params.gravity);
  const double t_norm = t.norm();
  if (!(t_norm >= tolerance.thrust)) return Singularity::kFreeFall;
  const Vector2d b = t / t_norm;    // (-sin phi, cos phi)
  const Vector2d e(b.y(), -b.x());  // (cos phi, sin phi)
  out.state.y = flat.position.x();
  out.state.z = flat.position.y();
  out.state.y_dot = flat.velocity.x();
  out.state.z_dot = flat.velocity.y();
  out.state.phi = std::atan2(-t.x(), t.y());
  out.u1 = m * t_norm;
  out.u1_dot = m * flat.jerk.dot(b);
  out.state.phi_dot = -m * flat.jerk.dot(e) / out.u1;
  const double phi_dot = out.state.phi_dot;
  out.u1_ddot = m * flat.snap.dot(b) + out.u1 * phi_dot * phi_dot;
  out.phi_ddot = -(m * flat.snap.dot(e) + 2.0 * out.u1_dot * phi_dot) / out.u1;
  out.u2 = params.inertia_xx * out.phi_ddot;
  return Singularity::kNone;
}

PlanarFlatState planar_flat_state(const PlanarFlatOutput& flat, const model::PlanarParams& params,
                                  const SingularityTolerance& tolerance) {
  return detail::or_throw<PlanarFlatState>(
      flat.time, [&](PlanarFlatState& s) { return planar_flat_state(flat, params, s, tolerance); });
}

PlanarFlatOutput planar_flat_output(const PlanarFlatState& s, const model::PlanarParams& params,
                                    double time) {
  const double m = params.mass;
  const double phi = s.state.phi, phi_dot = s.state.phi_dot;
  const double phi_ddot = s.u2 / params.inertia_xx;
  const Vector2d b(-std::sin(phi), std::cos(phi));
  const Vector2d e(std::cos(phi), std::sin(phi));
  PlanarFlatOutput f;
  f.time = time;
  f.position = Vector2d(s.state.y, s.state.z);
  f.velocity = Vector2d(s.state.y_dot, s.state.z_dot);
  f.acceleration = (s.u1 / m) * b - Vector2d(0.0, params.gravity);
  f.jerk = (s.u1_dot / m) * b - (s.u1 / m) * phi_dot * e;
  f.snap = (s.u1_ddot / m - (s.u1 / m) * phi_dot * phi_dot) * b -
           ((2.0 * s.u1_dot * phi_dot + s.u1 * phi_ddot) / m) * e;
  return f;
}

}  // namespace flatflight::flatness

#include "flatflight/model/planar.hpp"

#include <cmath>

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

PlanarState planar_step_rk4(const PlanarParams& p, const PlanarState& s, const PlanarInput& u,
                            double dt) {
  const PlanarState k1 = planar_derivative(p, s, u);
  const PlanarState k2 = planar_derivative(p, axpy(s, k1, 0.5 * dt), u);
  const PlanarState k3 = planar_derivative(p, axpy(s, k2, 0.5 * dt), u);
  const PlanarState k4 = planar_derivative(p, axpy(s, k3, dt), u);
  PlanarState out = s;
  out = axpy(out, k1, dt / 6.0);
  out = axpy(out, k2, dt / 3.0);
  out = axpy(out, k3, dt / 3.0);
  out = axpy(out, k4, dt / 6.0);
  return out;
}

}  // namespace flatflight::model

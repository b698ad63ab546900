#include "flatflight/control/planar.hpp"

#include <cmath>

#include "flatflight/math/so3.hpp"

namespace flatflight::control {

using math::wrap_angle;

PlanarGeometricController::PlanarGeometricController(const model::PlanarVehicle& vehicle,
                                                     const PlanarGains& gains,
                                                     const PlanarControllerOptions& options)
    : vehicle_(vehicle), gains_(gains), options_(options) {
  model::validate(vehicle_);
}

PlanarGeometricOutput PlanarGeometricController::evaluate(const model::PlanarState& s,
                                                          const PlanarReference& ref) const {
  const model::PlanarParams& p = vehicle_.params;
  const flatness::PlanarFlatOutput& f = ref.flat;
  PlanarGeometricOutput out;
  const Eigen::Vector2d r(s.y, s.z), v(s.y_dot, s.z_dot);
  // [Lee10] eq. 12 in the plane: the commanded force over m.
  out.acceleration_command = f.acceleration + gains_.position.cwiseProduct(f.position - r) +
                             gains_.velocity.cwiseProduct(f.velocity - v) +
                             Eigen::Vector2d(0.0, p.gravity);
  const Eigen::Vector2d& a = out.acceleration_command;
  const Eigen::Vector2d b(-std::sin(s.phi), std::cos(s.phi));
  double u1 = p.mass * a.dot(b);
  // The commanded thrust axis; in free fall (no direction to point) the current one, as the
  // 3D law does (flatness::body_frame_or_limit).
  const flatness::SingularityTolerance tol{1e-5, 1e-6};
  out.phi_c = a.norm() >= tol.thrust ? std::atan2(-a.x(), a.y()) : s.phi;
  // The feed-forward: the reference's own phi' and phi'' (flatness/planar.hpp).
  if (options_.feed_forward) {
    flatness::PlanarFlatState fs;
    if (flatness::planar_flat_state(f, p, fs, tol) == flatness::Singularity::kNone) {
      out.phi_dot_ref = fs.state.phi_dot;
      out.phi_ddot_ref = fs.phi_ddot;
    }
  }
  out.attitude_error = wrap_angle(s.phi - out.phi_c);
  out.rate_error = s.phi_dot - out.phi_dot_ref;
  const double u2 = p.inertia_xx * (out.phi_ddot_ref - gains_.attitude * out.attitude_error -
                                    gains_.rate * out.rate_error);
  if (options_.attitude_priority) u1 = model::planar_thrust_for_moment(vehicle_, u1, u2);
  out.input = {u1, u2};
  return out;
}

PlanarHoverController::PlanarHoverController(const model::PlanarVehicle& vehicle,
                                             const PlanarGains& gains,
                                             const PlanarControllerOptions& options)
    : vehicle_(vehicle), gains_(gains), options_(options) {
  model::validate(vehicle_);
}

model::PlanarInput PlanarHoverController::compute(const model::PlanarState& s,
                                                  const PlanarReference& ref) const {
  const model::PlanarParams& p = vehicle_.params;
  const flatness::PlanarFlatOutput& f = ref.flat;
  const Eigen::Vector2d a =
      f.acceleration + gains_.position.cwiseProduct(f.position - Eigen::Vector2d(s.y, s.z)) +
      gains_.velocity.cwiseProduct(f.velocity - Eigen::Vector2d(s.y_dot, s.z_dot));
  double u1 = p.mass * (p.gravity + a.y());
  const double phi_c = -a.x() / p.gravity;
  const double u2 =
      p.inertia_xx * (gains_.attitude * wrap_angle(phi_c - s.phi) - gains_.rate * s.phi_dot);
  if (options_.attitude_priority) u1 = model::planar_thrust_for_moment(vehicle_, u1, u2);
  return {u1, u2};
}

}  // namespace flatflight::control

#include "flatflight/control/hover.hpp"

#include <cmath>

#include "flatflight/math/so3.hpp"

namespace flatflight::control {

using math::wrap_angle;

HoverController::HoverController(const model::Vehicle& vehicle, const HoverGains& gains)
    : mass_(vehicle.mass()),
      gravity_(vehicle.gravity()),
      inertia_(vehicle.inertia()),
      gains_(gains),
      thrust_range_(vehicle) {}

model::Command HoverController::compute(const model::State& state, const Reference& ref) const {
  const flatness::FlatOutput& f = ref.flat;
  const Vector3d acc = f.acceleration + gains_.velocity.cwiseProduct(f.velocity - state.velocity) +
                       gains_.position.cwiseProduct(f.position - state.position);
  double u1 = mass_ * (gravity_ + acc.z());
  const double s = std::sin(f.yaw), c = std::cos(f.yaw);
  const double phi_des = (acc.x() * s - acc.y() * c) / gravity_;
  const double theta_des = (acc.x() * c + acc.y() * s) / gravity_;
  const math::EulerZXY e = math::euler_zxy_from_rotation(state.R_WB);
  const Vector3d& w = state.omega_B;
  const Vector3d angle_error(phi_des - e.roll, theta_des - e.pitch, wrap_angle(f.yaw - e.yaw));
  const Vector3d rate_error(-w.x(), -w.y(), f.yaw_rate - w.z());
  const Vector3d u2 =
      inertia_ * (gains_.angle.cwiseProduct(angle_error) + gains_.rate.cwiseProduct(rate_error));
  if (gains_.attitude_priority) u1 = thrust_range_.clamp(u1, u2);
  return model::Command::thrust_moment(u1, u2);
}

}  // namespace flatflight::control

#include "flatflight/control/attitude.hpp"

#include "flatflight/math/so3.hpp"

namespace flatflight::control {

AttitudeController::AttitudeController(const model::Vehicle& vehicle, const GeometricGains& gains,
                                       const GeometricOptions& options)
    : hover_thrust_(vehicle.hover_thrust()),
      inertia_(vehicle.inertia()),
      gains_(gains),
      options_(options),
      thrust_range_(vehicle) {}

model::Command AttitudeController::compute(const model::State& state, const Reference& ref) const {
  Matrix3d R_des;
  double thrust;
  if (ref.has_attitude) {
    R_des = ref.attitude;
    thrust = ref.thrust;
  } else {
    R_des = math::rotation_from_euler_zxy({0.0, 0.0, ref.flat.yaw});
    thrust = hover_thrust_;
  }
  const Vector3d omega_des = ref.has_body_rates ? ref.omega_des : Vector3d::Zero();
  const Vector3d omega_dot_des = ref.has_body_rates ? ref.omega_dot_des : Vector3d::Zero();
  const Vector3d u2 =
      attitude_moment(inertia_, gains_, options_, state, R_des, omega_des, omega_dot_des);
  if (options_.attitude_priority) thrust = thrust_range_.clamp(thrust, u2);
  return model::Command::thrust_moment(thrust, u2);
}

}  // namespace flatflight::control

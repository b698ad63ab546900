#include "flatflight/control/motor_lag.hpp"

#include <Eigen/Geometry>

#include "flatflight/control/geometric.hpp"

namespace flatflight::control {

model::Command compensate_motor_lag(const model::Vehicle& vehicle, const model::Command& command,
                                    const Reference& reference) {
  model::RotorVector w =
      command.kind == model::Command::Kind::kRotorSpeeds
          ? command.rotor_speeds
          : vehicle.speeds_from_forces(vehicle.mix(command.thrust, command.moment_B).forces);
  if (reference.has_rotor_rates && reference.rotor_speed_rates.size() == w.size()) {
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      w[i] +=
          vehicle.rotor(static_cast<int>(i)).motor_time_constant * reference.rotor_speed_rates[i];
    }
  }
  return model::Command::speeds(w);
}

model::RotorVector feedforward_rotor_speeds(const model::Vehicle& vehicle,
                                            const Reference& reference) {
  const FeedForwardRates ff = feed_forward_rates(reference, vehicle.gravity());
  const double u1 =
      vehicle.mass() * (reference.flat.acceleration + Vector3d(0.0, 0.0, vehicle.gravity())).norm();
  const Matrix3d& J = vehicle.inertia();
  // [MK11] u2 = J omega' + omega x J omega.
  const Vector3d u2 = J * ff.omega_dot + ff.omega.cross(J * ff.omega);
  return vehicle.speeds_from_forces(vehicle.forces_from_wrench(u1, u2));
}

}  // namespace flatflight::control

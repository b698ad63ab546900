#pragma once
// The attitude controller: tracks Reference::attitude (R_des) and, when given, the body
// rates omega_des / omega_dot_des, while holding the commanded collective thrust
// Reference::thrust. The moment is the geometric attitude law of geometric.hpp (same gains,
// same error forms). Used for flips and the lecture's window manoeuvre. Without an attitude
// target (has_attitude false) it holds level at the reference yaw with thrust m g.
// No hidden state.
#include "flatflight/control/geometric.hpp"

namespace flatflight::control {

class AttitudeController {
 public:
  AttitudeController(const model::Vehicle& vehicle, const GeometricGains& gains = {},
                     const GeometricOptions& options = {});
  model::Command compute(const model::State& state, const Reference& reference) const;

 private:
  double hover_thrust_;
  Matrix3d inertia_;
  GeometricGains gains_;
  GeometricOptions options_;
  ThrustRange thrust_range_;
};

}  // namespace flatflight::control

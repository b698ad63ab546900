#pragma once
// The linearised hover controller, the lecture's baseline (docs/math.md, Z-X-Y small-angle laws):
//
//   r''_des = r''_T + K_v (v_T - v) + K_p (r_T - r),   u1 = m (g + r''_des,3)
//   phi_des   = (r''_des,1 sin psi_T - r''_des,2 cos psi_T) / g
//   theta_des = (r''_des,1 cos psi_T + r''_des,2 sin psi_T) / g
//   u2 = J [k_p,phi (phi_des - phi) + k_d,phi (p_des - p), ... theta ..., ... psi ...]
//
// The attitude gains are J-scaled, like GeometricGains' default, so the two controllers can
// share numbers. Only the yaw error is wrapped to (-pi, pi]; roll and pitch differences are
// used as they are (the law is linear about hover). p_des = q_des = 0, r_des = psi'_T.
// No hidden state.
#include "flatflight/control/geometric.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::control {

struct HoverGains {
  Vector3d position = Vector3d(16.0, 16.0, 16.0);  // K_p, 1/s^2
  Vector3d velocity = Vector3d(5.6, 5.6, 5.6);     // K_v, 1/s
  Vector3d angle = Vector3d(400.0, 400.0, 150.0);  // k_p (phi, theta, psi), 1/s^2
  Vector3d rate = Vector3d(40.0, 40.0, 25.0);      // k_d (p, q, r), 1/s
  // The thrust shaping of GeometricOptions::attitude_priority. Off by default: the lecture's
  // baseline is u1 = m (g + r''_des,3) as it stands, and with the shaping it recovers from
  // smaller tilts, not larger ones (measured in docs/control.md).
  bool attitude_priority = false;
};

class HoverController {
 public:
  HoverController(const model::Vehicle& vehicle, const HoverGains& gains = {});
  model::Command compute(const model::State& state, const Reference& reference) const;
  const HoverGains& gains() const { return gains_; }

 private:
  double mass_, gravity_;
  Matrix3d inertia_;
  HoverGains gains_;
  ThrustRange thrust_range_;
};

}  // namespace flatflight::control

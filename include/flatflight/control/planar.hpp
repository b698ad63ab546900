#pragma once
// Controllers for the planar (y-z) quadrotor (model/planar.hpp), each of the form
// `PlanarInput compute(const PlanarState&, const PlanarReference&)`.
//
// PlanarGeometricController: the geometric law of [Lee10] restricted to the plane, R = Rx(phi),
// with the planar flatness feed-forward (flatness/planar.hpp) of the reference's jerk and snap:
//   a_cmd = y''_T + K_p (r_T - r) + K_v (v_T - v) + g e_z,     b(phi) = (-sin phi, cos phi)
//   u1 = m a_cmd . b(phi),    phi_c = atan2(-a_cmd,y, a_cmd,z)
//   u2 = J_xx (phi''_T - K_R wrap(phi - phi_c) - K_w (phi' - phi'_T))
// with phi'_T, phi''_T = planar_flat_state(reference) (the reference's own attitude motion,
// as the 3D law's feed-forward takes it from the reference: control/geometric.hpp). In the
// plane Lee's e_R = 1/2 (R_c^T R - R^T R_c)^vee is sin(phi - phi_c) e_x; the wrapped angle is
// used instead (the Rodrigues form, whose gain does not fade towards 180 degrees).
//
// PlanarHoverController: the lecture's linearised hover law (control/hover.hpp in the plane),
// small angles about hover and no attitude feed-forward:
//   a = y''_T + K_p (r_T - r) + K_v (v_T - v),   u1 = m (g + a_z),   phi_c = -a_y / g
//   u2 = J_xx (k_p (phi_c - phi) - k_d phi')
//
// Both optionally move u1 so that the whole u2 fits within the rotors' limits
// (model::planar_thrust_for_moment, the 3D attitude priority).
#include "flatflight/flatness/planar.hpp"
#include "flatflight/model/planar.hpp"

namespace flatflight::control {

// What the planar controllers track: flat outputs (y, z) through snap.
struct PlanarReference {
  flatness::PlanarFlatOutput flat;
  static PlanarReference hover(double y, double z) {
    PlanarReference r;
    r.flat.position = Eigen::Vector2d(y, z);
    return r;
  }
};

// Gains for (y, z) and the roll angle; the attitude gains are J_xx-scaled (as the 3D default).
struct PlanarGains {
  Eigen::Vector2d position = Eigen::Vector2d(16.0, 16.0);  // K_p, 1/s^2
  Eigen::Vector2d velocity = Eigen::Vector2d(5.6, 5.6);    // K_v, 1/s
  double attitude = 400.0;                                 // K_R, 1/s^2
  double rate = 40.0;                                      // K_w, 1/s
};

struct PlanarControllerOptions {
  bool feed_forward = true;       // the phi'_T, phi''_T terms (geometric law)
  bool attitude_priority = true;  // model::planar_thrust_for_moment
};

// Everything one evaluation of the geometric law computes.
struct PlanarGeometricOutput {
  model::PlanarInput input;
  Eigen::Vector2d acceleration_command = Eigen::Vector2d::Zero();  // a_cmd (with g e_z), m/s^2
  double phi_c = 0.0;                                              // rad
  double phi_dot_ref = 0.0, phi_ddot_ref = 0.0;                    // rad/s, rad/s^2
  double attitude_error = 0.0;                                     // wrap(phi - phi_c), rad
  double rate_error = 0.0;                                         // phi' - phi'_T, rad/s
};

class PlanarGeometricController {
 public:
  // Copies what it needs from the vehicle (m, J_xx, g, the rotor limits).
  explicit PlanarGeometricController(const model::PlanarVehicle& vehicle,
                                     const PlanarGains& gains = {},
                                     const PlanarControllerOptions& options = {});
  model::PlanarInput compute(const model::PlanarState& state,
                             const PlanarReference& reference) const {
    return evaluate(state, reference).input;
  }
  PlanarGeometricOutput evaluate(const model::PlanarState& state,
                                 const PlanarReference& reference) const;
  const PlanarGains& gains() const { return gains_; }

 private:
  model::PlanarVehicle vehicle_;
  PlanarGains gains_;
  PlanarControllerOptions options_;
};

class PlanarHoverController {
 public:
  explicit PlanarHoverController(const model::PlanarVehicle& vehicle, const PlanarGains& gains = {},
                                 const PlanarControllerOptions& options = {false, false});
  model::PlanarInput compute(const model::PlanarState& state,
                             const PlanarReference& reference) const;
  const PlanarGains& gains() const { return gains_; }

 private:
  model::PlanarVehicle vehicle_;
  PlanarGains gains_;
  PlanarControllerOptions options_;
};

}  // namespace flatflight::control

#pragma once
// The geometric tracking controller on SE(3) [Lee10, MK11] (docs/math.md, "Geometric controller"):
//
//   r''_des = r''_T + K_v (v_T - v) + K_p (r_T - r),   t = m (r''_des + g e3),  u1 = t . R e3
//   R_des = [b2_des x b3_des, b2_des, b3_des],  b3_des = t/|t|,  b2_des = b3_des x c / |.|,
//   c = [cos psi_T, sin psi_T, 0]
//   u2 = w x J w - J (K_R e_R + K_w e_w) - J (hat(w) R^T R_des w_des - R^T R_des w'_des)
//
// with e_w = w - R^T R_des w_des. Gains are diagonal. Attitude gains are J-scaled (the lecture,
// K_R in 1/s^2 and K_w in 1/s) by default, or unscaled ([Lee10], N m and N m s) if chosen.
//
// Singular points, each with a defined behaviour (never NaN), with the one convention of
// flatness::SingularityTolerance (GeometricOptions::singularity):
// - R_des is flatness::body_frame_or_limit of the commanded force t: in free fall
//   (|t| / m below the thrust tolerance) b3_des is the current thrust axis R e3 (no attitude
//   is demanded that the thrust could not use), and u1 = t . R e3 as always (then shaped by
//   min_thrust_ratio and attitude_priority); with b3_des parallel to the heading c, b2_des is
//   the limit of the regular formula as b3_des tilts towards c from above;
// - the feed-forward w_des, w'_des: the reference's own (Reference::has_body_rates), else
//   flatness::attitude_from_flat of the reference's flat outputs (feed_forward_rates); where
//   the reference itself is singular, its yaw motion alone, (0, 0, psi') and (0, 0, psi'').
#include <array>

#include "flatflight/control/reference.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::control {

enum class AttitudeErrorForm {
  kVee,        // [Lee10]: e_R = 1/2 (R_des^T R - R^T R_des)^vee
  kRodrigues,  // the lecture: R^T R_des = exp(theta hat(a)), e_R = -theta a
};

enum class AttitudeGainScaling {
  kInertiaScaled,  // the lecture: moment -J (K_R e_R + K_w e_w); K_R in 1/s^2, K_w in 1/s
  kUnscaled,       // [Lee10]: moment -(K_R e_R + K_w e_w);    K_R in N m,  K_w in N m s
};

struct GeometricGains {
  Vector3d position = Vector3d(16.0, 16.0, 16.0);     // K_p, 1/s^2
  Vector3d velocity = Vector3d(5.6, 5.6, 5.6);        // K_v, 1/s
  Vector3d attitude = Vector3d(400.0, 400.0, 150.0);  // K_R
  Vector3d rate = Vector3d(40.0, 40.0, 25.0);         // K_w
  AttitudeGainScaling scaling = AttitudeGainScaling::kInertiaScaled;
};

struct GeometricOptions {
  AttitudeErrorForm error_form = AttitudeErrorForm::kVee;
  // Lee's full feed-forward, both places w_des, w'_des enter: the desired rate in the rate
  // error e_w = w - R^T R_des w_des, and the moment term -J (hat(w) R^T R_des w_des -
  // R^T R_des w'_des). Off gives the plain PD attitude law (w_des = w'_des = 0, e_w = w),
  // whatever rates the reference carries; the acceleration feed-forward r''_T in the
  // position loop stays (it is the trajectory, not the attitude law's feed-forward).
  bool feed_forward = true;
  // Floor on the collective thrust, as a fraction of m g: u1 = max(t . R e3, ratio m g).
  // Past 90 degrees of tilt t . R e3 is negative; rotors cannot reverse, so the mixer clamps
  // every rotor to its minimum and no moment is left to turn the vehicle back: it stays
  // inverted for ever (docs/control.md, measured). The floor keeps attitude authority.
  // 0 (the default) gives the pure projection of [Lee10]; attitude_priority below is the
  // better cure, this floor is kept for comparison.
  double min_thrust_ratio = 0.0;
  // Attitude priority: move u1 into the range of collective thrusts for which the whole u2
  // fits within the rotors' force limits (ThrustRange), or to its middle when no thrust
  // does. The vehicle's mixer puts thrust first; near saturation (a recovery from a large
  // tilt that has built up a position error) that leaves no moment to stop the rotation,
  // and the vehicle tumbles past its target (measured in docs/control.md).
  bool attitude_priority = true;
  // Where R_des and the feed-forward are singular (see above): |t| below 1e-5 m/s^2 (about
  // 1e-6 g) or |b3 x c| below 1e-6. Wider than the flatness map's default (1e-9): the
  // controller takes the defined limit before the regular formula loses its digits.
  flatness::SingularityTolerance singularity{1e-5, 1e-6};
};

// The collective thrusts for which a moment u2 is producible within the rotor limits.
class ThrustRange {
 public:
  explicit ThrustRange(const model::Vehicle& vehicle);
  // u1 clamped to [lo(u2), hi(u2)]; the middle of the interval when it is empty.
  double clamp(double u1, const Vector3d& u2) const;

 private:
  struct Row {
    double inverse_per_newton = 0.0;          // 1 / (force per newton of collective thrust)
    std::array<double, 3> per_moment{};       // force per N m of each moment
    double force_min = 0.0, force_max = 0.0;  // N
  };
  std::array<Row, model::kMaxRotors> rows_{};
  int count_ = 0;
};

// The feed-forward body rates of a reference, in its own desired body frame: omega_des and
// omega_dot_des when the reference carries them, else those of flatness::attitude_from_flat
// on reference.flat, else (a singular reference) the yaw motion alone. `singularity` tells
// which reference point was singular (kNone when the rates are the map's).
struct FeedForwardRates {
  Vector3d omega = Vector3d::Zero();
  Vector3d omega_dot = Vector3d::Zero();
  flatness::Singularity singularity = flatness::Singularity::kNone;
};
FeedForwardRates feed_forward_rates(const Reference& reference, double gravity,
                                    const flatness::SingularityTolerance& tolerance = {});

// e_R in the chosen form, from the attitude R and R_des.
Vector3d attitude_error(const Matrix3d& R, const Matrix3d& R_des, AttitudeErrorForm form);
// e_w = w - R^T R_des w_des  [Lee10] (both rates in their own body frames).
Vector3d angular_velocity_error(const Matrix3d& R, const Vector3d& omega, const Matrix3d& R_des,
                                const Vector3d& omega_des);

// Everything one evaluation computes, for logs, tests and the basin inequalities.
struct GeometricOutput {
  model::Command command;
  Vector3d force_des = Vector3d::Zero();  // t, N
  Matrix3d R_des = Matrix3d::Identity();
  Vector3d omega_des = Vector3d::Zero();  // in the R_des frame
  Vector3d omega_dot_des = Vector3d::Zero();
  Vector3d e_R = Vector3d::Zero();
  Vector3d e_omega = Vector3d::Zero();
  bool free_fall = false;         // R_des took the free-fall branch
  bool heading_singular = false;  // R_des took the heading limit
};

// The attitude law alone: u2 for an attitude target (used by the attitude controller too).
Vector3d attitude_moment(const Matrix3d& inertia, const GeometricGains& gains,
                         const GeometricOptions& options, const model::State& state,
                         const Matrix3d& R_des, const Vector3d& omega_des,
                         const Vector3d& omega_dot_des, Vector3d* e_R_out = nullptr,
                         Vector3d* e_omega_out = nullptr);

class GeometricController {
 public:
  // Copies what it needs from the vehicle (mass, gravity, J); no hidden state.
  GeometricController(const model::Vehicle& vehicle, const GeometricGains& gains = {},
                      const GeometricOptions& options = {});

  model::Command compute(const model::State& state, const Reference& reference) const {
    return evaluate(state, reference).command;
  }
  GeometricOutput evaluate(const model::State& state, const Reference& reference) const;

  const GeometricGains& gains() const { return gains_; }
  const GeometricOptions& options() const { return options_; }
  const Matrix3d& inertia() const { return inertia_; }

 private:
  double mass_, gravity_;
  Matrix3d inertia_;
  GeometricGains gains_;
  GeometricOptions options_;
  ThrustRange thrust_range_;
};

}  // namespace flatflight::control

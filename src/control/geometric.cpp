#include "flatflight/control/geometric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/math/so3.hpp"

namespace flatflight::control {

namespace {

// The yaw motion alone, for a reference whose attitude is undefined.
FeedForwardRates yaw_motion(const flatness::FlatOutput& f, flatness::Singularity kind) {
  return {Vector3d(0.0, 0.0, f.yaw_rate), Vector3d(0.0, 0.0, f.yaw_acceleration), kind};
}

FeedForwardRates rates_from_flat(const flatness::FlatOutput& f, double gravity,
                                 const flatness::Heading& heading,
                                 const flatness::SingularityTolerance& tolerance) {
  flatness::FlatAttitude a;
  const flatness::Singularity kind =
      flatness::attitude_from_flat(f, gravity, heading, a, tolerance);
  if (kind != flatness::Singularity::kNone) return yaw_motion(f, kind);
  return {a.omega_B, a.omega_dot_B, kind};
}

}  // namespace

FeedForwardRates feed_forward_rates(const Reference& ref, double gravity,
                                    const flatness::SingularityTolerance& tolerance) {
  if (ref.has_body_rates) return {ref.omega_des, ref.omega_dot_des, flatness::Singularity::kNone};
  return rates_from_flat(ref.flat, gravity, flatness::Heading(ref.flat.yaw), tolerance);
}

Vector3d attitude_error(const Matrix3d& R, const Matrix3d& R_des, AttitudeErrorForm form) {
  if (form == AttitudeErrorForm::kRodrigues) {
    // R^T R_des = exp(theta hat(a))  =>  e_R = -theta a  (agrees with kVee to first order)
    return -math::log_so3(R.transpose() * R_des);
  }
  // [Lee10] eq. 10
  return 0.5 * math::vee(R_des.transpose() * R - R.transpose() * R_des);
}

Vector3d angular_velocity_error(const Matrix3d& R, const Vector3d& omega, const Matrix3d& R_des,
                                const Vector3d& omega_des) {
  // [Lee10] eq. 11: the desired rate brought into the current body frame.
  return omega - R.transpose() * (R_des * omega_des);
}

Vector3d attitude_moment(const Matrix3d& J, const GeometricGains& gains,
                         const GeometricOptions& options, const model::State& state,
                         const Matrix3d& R_des, const Vector3d& omega_des,
                         const Vector3d& omega_dot_des, Vector3d* e_R_out, Vector3d* e_omega_out) {
  const Matrix3d& R = state.R_WB;
  const Vector3d& w = state.omega_B;
  const Matrix3d RtRd = R.transpose() * R_des;
  // Vee form: 1/2 (R_des^T R - R^T R_des)^vee = vee(R_des^T R) = -vee(R^T R_des), since vee
  // takes the skew part.
  const Vector3d e_R = options.error_form == AttitudeErrorForm::kVee
                           ? Vector3d(-math::vee(RtRd))
                           : Vector3d(-math::log_so3(RtRd));
  // Without the feed-forward the law is the plain PD one: no w_des in the rate error either
  // (keeping it there while dropping the moment term below would be half of each).
  const Vector3d w_des_B = options.feed_forward ? Vector3d(RtRd * omega_des) : Vector3d::Zero();
  const Vector3d e_w = w - w_des_B;
  const Vector3d feedback = gains.attitude.cwiseProduct(e_R) + gains.rate.cwiseProduct(e_w);
  // Gyroscopic term w x J w (docs/math.md; the lecture's "w + I w").
  Vector3d u2 = w.cross(J * w);
  u2 -= gains.scaling == AttitudeGainScaling::kInertiaScaled ? Vector3d(J * feedback) : feedback;
  if (options.feed_forward) {
    // [Lee10] eq. 16: - J (hat(w) R^T R_des w_des - R^T R_des w'_des)
    u2 -= J * (w.cross(w_des_B) - RtRd * omega_dot_des);
  }
  if (e_R_out) *e_R_out = e_R;
  if (e_omega_out) *e_omega_out = e_w;
  return u2;
}

ThrustRange::ThrustRange(const model::Vehicle& vehicle) {
  const auto& P = vehicle.allocation_inverse();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    // Rotors that pure thrust does not move cannot bound it (none in the presets).
    if (!(P(i, 0) > 0.0)) continue;
    Row& r = rows_[static_cast<std::size_t>(count_++)];
    r.inverse_per_newton = 1.0 / P(i, 0);
    r.per_moment = {P(i, 1), P(i, 2), P(i, 3)};
    r.force_min = vehicle.force_min()[i];
    r.force_max = vehicle.force_max()[i];
  }
}

double ThrustRange::clamp(double u1, const Vector3d& u2) const {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count_; ++i) {
    const Row& r = rows_[static_cast<std::size_t>(i)];
    const double from_moment =
        r.per_moment[0] * u2.x() + r.per_moment[1] * u2.y() + r.per_moment[2] * u2.z();
    lo = std::max(lo, (r.force_min - from_moment) * r.inverse_per_newton);
    hi = std::min(hi, (r.force_max - from_moment) * r.inverse_per_newton);
  }
  if (lo > hi) return 0.5 * (lo + hi);
  return std::clamp(u1, lo, hi);
}

GeometricController::GeometricController(const model::Vehicle& vehicle, const GeometricGains& gains,
                                         const GeometricOptions& options)
    : mass_(vehicle.mass()),
      gravity_(vehicle.gravity()),
      inertia_(vehicle.inertia()),
      gains_(gains),
      options_(options),
      thrust_range_(vehicle) {}

GeometricOutput GeometricController::evaluate(const model::State& state,
                                              const Reference& ref) const {
  GeometricOutput out;
  const flatness::FlatOutput& f = ref.flat;
  // [Lee10] eq. 12: PD with acceleration feed-forward and gravity.
  const Vector3d acc_des = f.acceleration +
                           gains_.velocity.cwiseProduct(f.velocity - state.velocity) +
                           gains_.position.cwiseProduct(f.position - state.position);
  out.force_des = mass_ * (acc_des + Vector3d(0.0, 0.0, gravity_));
  const Vector3d b3 = state.R_WB.col(2);
  double u1 = std::max(out.force_des.dot(b3), options_.min_thrust_ratio * mass_ * gravity_);
  const flatness::Heading heading(f.yaw);
  // The force is m t: the thrust tolerance scales with it.
  flatness::SingularityTolerance force_tolerance = options_.singularity;
  force_tolerance.thrust *= mass_;
  const flatness::Singularity kind =
      flatness::body_frame_or_limit(out.force_des, heading, b3, out.R_des, force_tolerance);
  out.free_fall = kind == flatness::Singularity::kFreeFall;
  out.heading_singular = kind == flatness::Singularity::kThrustParallelToHeading;
  if (!options_.feed_forward) {
    // The plain PD attitude law: w_des = w'_des = 0 whatever the reference carries.
  } else if (ref.has_body_rates) {
    out.omega_des = ref.omega_des;
    out.omega_dot_des = ref.omega_dot_des;
  } else if (!f.jerk.isZero(0.0) || !f.snap.isZero(0.0) || f.yaw_rate != 0.0 ||
             f.yaw_acceleration != 0.0) {
    const FeedForwardRates ff = rates_from_flat(f, gravity_, heading, options_.singularity);
    out.omega_des = ff.omega;
    out.omega_dot_des = ff.omega_dot;
  }
  const Vector3d u2 = attitude_moment(inertia_, gains_, options_, state, out.R_des, out.omega_des,
                                      out.omega_dot_des, &out.e_R, &out.e_omega);
  if (options_.attitude_priority) u1 = thrust_range_.clamp(u1, u2);
  out.command = model::Command::thrust_moment(u1, u2);
  return out;
}

}  // namespace flatflight::control

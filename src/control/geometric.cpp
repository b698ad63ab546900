#include "flatflight/control/geometric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/math/so3.hpp"

namespace flatflight::control {

namespace {

DesiredAttitude desired_attitude_cs(const Vector3d& force, double cy, double sy,
                                    const Vector3d& current_b3, double free_fall_threshold) {
  DesiredAttitude out;
  const double norm = force.norm();
  Vector3d b3;
  if (!(norm >= free_fall_threshold) || norm == 0.0) {
    out.free_fall = true;
    const double n3 = current_b3.norm();
    b3 = n3 > 0.0 ? Vector3d(current_b3 / n3) : Vector3d::UnitZ();
  } else {
    b3 = force / norm;
  }
  const Vector3d c(cy, sy, 0.0);
  const Vector3d b3_x_c = b3.cross(c);
  const double s = b3_x_c.norm();
  Vector3d b2;
  if (s < kHeadingSingular) {
    // The limit of b3 x c / |b3 x c| as b3 tilts towards c from above: y_c, made normal to b3.
    out.heading_singular = true;
    const Vector3d y_c(-sy, cy, 0.0);
    b2 = (y_c - y_c.dot(b3) * b3).normalized();
  } else {
    b2 = b3_x_c / s;
  }
  out.R_des.col(0) = b2.cross(b3);
  out.R_des.col(1) = b2;
  out.R_des.col(2) = b3;
  return out;
}

ReferenceAttitude reference_attitude_cs(const Reference& ref, double gravity, double cy,
                                        double sy) {
  ReferenceAttitude out;
  const Vector3d t = ref.acceleration + Vector3d(0.0, 0.0, gravity);
  out.attitude = desired_attitude_cs(t, cy, sy, Vector3d::UnitZ(), kFreeFallThrust * gravity);
  if (out.attitude.free_fall) {
    // The attitude is undefined in free fall; so are its rates. Hold the yaw motion only.
    out.omega = Vector3d(0.0, 0.0, ref.yaw_rate);
    out.omega_dot = Vector3d(0.0, 0.0, ref.yaw_acceleration);
    return out;
  }
  const Matrix3d& R = out.attitude.R_des;
  const Vector3d b1 = R.col(0), b2 = R.col(1), b3 = R.col(2);
  const double n = t.norm();
  const Vector3d& j = ref.jerk;
  const Vector3d& s = ref.snap;
  // b3' = h = (j - (b3.j) b3)/|t| = q b1 - p b2  (math.md, with m/u1 = 1/|t|)
  const Vector3d h = (j - b3.dot(j) * b3) / n;
  const double p = -h.dot(b2);
  const double q = h.dot(b1);
  const Vector3d c(cy, sy, 0.0), y_c(-sy, cy, 0.0);
  const Vector3d c_dot = ref.yaw_rate * y_c;
  const Vector3d c_ddot = ref.yaw_acceleration * y_c - ref.yaw_rate * ref.yaw_rate * c;
  const double b1c = b1.dot(c);
  if (out.attitude.heading_singular || std::abs(b1c) < kHeadingSingular) {
    out.omega = Vector3d(p, q, ref.yaw_rate);
    out.omega_dot = Vector3d(0.0, 0.0, ref.yaw_acceleration);
    return out;
  }
  // b2 . c = 0 for all t; with b2' = -r b1 + p b3 this gives r exactly.
  const double r = (p * b3.dot(c) + b2.dot(c_dot)) / b1c;
  const Vector3d b1_dot = r * b2 - q * b3;
  const Vector3d b2_dot = -r * b1 + p * b3;
  const Vector3d b3_dot = h;
  const Vector3d h_dot = (s - (h.dot(j) + b3.dot(s)) * b3 - 2.0 * b3.dot(j) * h) / n;
  const double p_dot = -h_dot.dot(b2) - h.dot(b2_dot);
  const double q_dot = h_dot.dot(b1) + h.dot(b1_dot);
  const double r_dot = (p_dot * b3.dot(c) + p * (b3_dot.dot(c) + b3.dot(c_dot)) +
                        b2_dot.dot(c_dot) + b2.dot(c_ddot) - r * (b1_dot.dot(c) + b1.dot(c_dot))) /
                       b1c;
  out.omega = Vector3d(p, q, r);
  out.omega_dot = Vector3d(p_dot, q_dot, r_dot);
  return out;
}

}  // namespace

DesiredAttitude desired_attitude(const Vector3d& force, double yaw, const Vector3d& current_b3,
                                 double free_fall_threshold) {
  return desired_attitude_cs(force, std::cos(yaw), std::sin(yaw), current_b3, free_fall_threshold);
}

ReferenceAttitude reference_attitude(const Reference& ref, double gravity) {
  return reference_attitude_cs(ref, gravity, std::cos(ref.yaw), std::sin(ref.yaw));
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
  const Vector3d w_des_B = RtRd * omega_des;
  const Vector3d e_w = w - w_des_B;
  const Vector3d feedback = gains.attitude.cwiseProduct(e_R) + gains.rate.cwiseProduct(e_w);
  // Gyroscopic term w x J w (math.md; the seed's "w + I w").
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
  // [Lee10] eq. 12 / math.md: PD with acceleration feed-forward and gravity.
  const Vector3d acc_des = ref.acceleration +
                           gains_.velocity.cwiseProduct(ref.velocity - state.velocity) +
                           gains_.position.cwiseProduct(ref.position - state.position);
  out.force_des = mass_ * (acc_des + Vector3d(0.0, 0.0, gravity_));
  const Vector3d b3 = state.R_WB.col(2);
  double u1 = std::max(out.force_des.dot(b3), options_.min_thrust_ratio * mass_ * gravity_);
  const double cy = std::cos(ref.yaw), sy = std::sin(ref.yaw);
  const DesiredAttitude da =
      desired_attitude_cs(out.force_des, cy, sy, b3, kFreeFallThrust * mass_ * gravity_);
  out.R_des = da.R_des;
  out.free_fall = da.free_fall;
  out.heading_singular = da.heading_singular;
  if (ref.has_body_rates) {
    out.omega_des = ref.omega_des;
    out.omega_dot_des = ref.omega_dot_des;
  } else if (options_.feed_forward && (!ref.jerk.isZero(0.0) || !ref.snap.isZero(0.0) ||
                                       ref.yaw_rate != 0.0 || ref.yaw_acceleration != 0.0)) {
    const ReferenceAttitude ra = reference_attitude_cs(ref, gravity_, cy, sy);
    out.omega_des = ra.omega;
    out.omega_dot_des = ra.omega_dot;
  }
  const Vector3d u2 = attitude_moment(inertia_, gains_, options_, state, out.R_des, out.omega_des,
                                      out.omega_dot_des, &out.e_R, &out.e_omega);
  if (options_.attitude_priority) u1 = thrust_range_.clamp(u1, u2);
  out.command = model::Command::thrust_moment(u1, u2);
  return out;
}

}  // namespace flatflight::control

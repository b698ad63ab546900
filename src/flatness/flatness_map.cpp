#include "flatflight/flatness/flatness_map.hpp"

#include <cmath>

#include "core.hpp"
#include "lean_attitude.hpp"
#include "or_throw.hpp"

namespace flatflight::flatness {

namespace {

using detail::Vec3;

inline Vec3<double> to_vec(const Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
inline Vector3d to_eigen(const Vec3<double>& v) {
  return {v.x, v.y, v.z};
}

}  // namespace

Singularity flat_state(const FlatOutput& flat, const model::Vehicle& vehicle, FlatState& out,
                       const SingularityTolerance& tolerance) {
  const double g = vehicle.gravity();
  detail::CoreInput<double, 3> in;
  in.thrust_vector[0] = to_vec(flat.acceleration + Vector3d(0.0, 0.0, g));
  in.thrust_vector[1] = to_vec(flat.jerk);
  in.thrust_vector[2] = to_vec(flat.snap);
  in.thrust_vector[3] = to_vec(flat.crackle);
  in.cos_yaw = std::cos(flat.yaw);
  in.sin_yaw = std::sin(flat.yaw);
  in.yaw = {flat.yaw, flat.yaw_rate, flat.yaw_acceleration, flat.yaw_jerk};
  detail::CoreOutput<double, 3> c;
  const auto positive = [](double v, double tol) { return v >= tol; };
  switch (detail::flatness_core<double, 3>(in, tolerance.thrust, tolerance.heading, positive, c)) {
    case detail::CoreStatus::kFreeFall:
      return Singularity::kFreeFall;
    case detail::CoreStatus::kHeadingParallel:
      return Singularity::kThrustParallelToHeading;
    case detail::CoreStatus::kOk:
      break;
  }
  const double m = vehicle.mass();
  out.flat = flat;
  out.R_WB.col(0) = to_eigen(c.b1[0]);
  out.R_WB.col(1) = to_eigen(c.b2[0]);
  out.R_WB.col(2) = to_eigen(c.b3[0]);
  out.euler = math::euler_zxy_from_rotation(out.R_WB);
  out.quaternion_wxyz = math::quaternion_wxyz_from_rotation(out.R_WB);
  out.omega_B = to_eigen(c.omega[0]);
  out.omega_dot_B = to_eigen(c.omega[1]);
  out.omega_ddot_B = to_eigen(c.omega[2]);
  out.thrust = m * c.thrust_per_mass[0];
  out.thrust_rate = m * c.thrust_per_mass[1];
  out.thrust_acceleration = m * c.thrust_per_mass[2];
  out.thrust_jerk = m * c.thrust_per_mass[3];
  // [MK11] u2 = J omega' + omega x J omega, and its derivative.
  const Matrix3d& J = vehicle.inertia();
  const Vector3d J_omega = J * out.omega_B;
  const Vector3d J_omega_dot = J * out.omega_dot_B;
  out.moment_B = J_omega_dot + out.omega_B.cross(J_omega);
  out.moment_rate_B =
      J * out.omega_ddot_B + out.omega_dot_B.cross(J_omega) + out.omega_B.cross(J_omega_dot);
  const model::AllocationInverse& P = vehicle.allocation_inverse();
  out.rotor_forces = P * Vector4d(out.thrust, out.moment_B.x(), out.moment_B.y(), out.moment_B.z());
  out.rotor_force_rates = P * Vector4d(out.thrust_rate, out.moment_rate_B.x(),
                                       out.moment_rate_B.y(), out.moment_rate_B.z());
  const Eigen::Index n = out.rotor_forces.size();
  out.rotor_speeds.resize(n);
  out.rotor_speed_rates.resize(n);
  out.negative_rotor_force = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double kF = vehicle.rotor(static_cast<int>(i)).thrust_coefficient;
    const double F = out.rotor_forces[i];
    if (F > 0.0) {
      // F = kF w^2  =>  w = sqrt(F / kF),  w' = F' / (2 kF w).
      const double w = std::sqrt(F / kF);
      out.rotor_speeds[i] = w;
      out.rotor_speed_rates[i] = out.rotor_force_rates[i] / (2.0 * kF * w);
    } else {
      out.negative_rotor_force = out.negative_rotor_force || F < 0.0;
      out.rotor_speeds[i] = 0.0;
      out.rotor_speed_rates[i] = 0.0;
    }
  }
  return Singularity::kNone;
}

Singularity flat_inputs(const FlatOutput& flat, const model::Vehicle& vehicle, FlatInputs& out,
                        const SingularityTolerance& tolerance) {
  double tau[3];  // |t| and its two derivatives
  const Singularity kind =
      detail::lean_attitude(flat, vehicle.gravity(), Heading(flat.yaw), tolerance, out.R_WB,
                            out.omega_B, out.omega_dot_B, tau);
  if (kind != Singularity::kNone) return kind;
  const double m = vehicle.mass();
  out.thrust = m * tau[0];
  out.thrust_rate = m * tau[1];
  out.thrust_acceleration = m * tau[2];
  // [MK11] u2 = J omega' + omega x J omega.
  const Matrix3d& J = vehicle.inertia();
  out.moment_B = J * out.omega_dot_B + out.omega_B.cross(J * out.omega_B);
  out.rotor_forces = vehicle.allocation_inverse() *
                     Vector4d(out.thrust, out.moment_B.x(), out.moment_B.y(), out.moment_B.z());
  return Singularity::kNone;
}

FlatState flat_state(const FlatOutput& flat, const model::Vehicle& vehicle,
                     const SingularityTolerance& tolerance) {
  return detail::or_throw<FlatState>(
      flat.time, [&](FlatState& s) { return flat_state(flat, vehicle, s, tolerance); });
}

StateAndInputs state_and_inputs(const FlatState& s) {
  StateAndInputs x;
  x.time = s.flat.time;
  x.position = s.flat.position;
  x.velocity = s.flat.velocity;
  x.R_WB = s.R_WB;
  x.omega_B = s.omega_B;
  x.thrust = s.thrust;
  x.thrust_rate = s.thrust_rate;
  x.thrust_acceleration = s.thrust_acceleration;
  x.moment_B = s.moment_B;
  return x;
}

Singularity flat_output_from_state(const StateAndInputs& x, const model::Vehicle& vehicle,
                                   FlatOutput& out, const SingularityTolerance& tolerance) {
  const Matrix3d& R = x.R_WB;
  const Vector3d b1 = R.col(0), b2 = R.col(1), b3 = R.col(2);
  // b2 . c = 0 with c horizontal: c = +-(b2y, -b2x, 0) / |.|; |(b2x, b2y)| = |b3 . e3| / |b3 x c|
  // vanishes exactly when b3 is horizontal.
  if (!(std::abs(b3.z()) >= tolerance.heading)) return Singularity::kYawUnobservable;
  const double m = vehicle.mass();
  const Matrix3d& J = vehicle.inertia();
  const Vector3d& w = x.omega_B;
  const Vector3d w_dot = vehicle.inertia_inverse() * (x.moment_B - w.cross(J * w));
  const Vector3d e2(0, 1, 0), e3(0, 0, 1);
  const Vector3d b3_dot = R * w.cross(e3);
  const Vector3d b3_ddot = R * (w_dot.cross(e3) + w.cross(w.cross(e3)));
  const Vector3d b2_dot = R * w.cross(e2);
  const Vector3d b2_ddot = R * (w_dot.cross(e2) + w.cross(w.cross(e2)));

  out.time = x.time;
  out.position = x.position;
  out.velocity = x.velocity;
  out.acceleration = (x.thrust / m) * b3 - Vector3d(0.0, 0.0, vehicle.gravity());
  out.jerk = (x.thrust_rate * b3 + x.thrust * b3_dot) / m;
  out.snap = (x.thrust_acceleration * b3 + 2.0 * x.thrust_rate * b3_dot + x.thrust * b3_ddot) / m;
  out.crackle = Vector3d::Zero();

  Vector3d c(b2.y(), -b2.x(), 0.0);
  c /= c.norm();
  if (c.dot(b1) < 0.0) c = -c;
  const Vector3d cp(-c.y(), c.x(), 0.0);  // dc/dpsi
  out.yaw = std::atan2(c.y(), c.x());
  // d/dt (b2 . c) = 0 and d^2/dt^2 (b2 . c) = 0, with c' = psi' cp, cp' = -psi' c.
  const double b2_cp = b2.dot(cp);
  out.yaw_rate = -b2_dot.dot(c) / b2_cp;
  out.yaw_acceleration = -(b2_ddot.dot(c) + 2.0 * out.yaw_rate * b2_dot.dot(cp)) / b2_cp;
  out.yaw_jerk = 0.0;
  return Singularity::kNone;
}

FlatOutput flat_output_from_state(const StateAndInputs& state, const model::Vehicle& vehicle,
                                  const SingularityTolerance& tolerance) {
  return detail::or_throw<FlatOutput>(state.time, [&](FlatOutput& f) {
    return flat_output_from_state(state, vehicle, f, tolerance);
  });
}

}  // namespace flatflight::flatness

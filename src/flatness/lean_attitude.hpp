#pragma once
// Library-internal: the closed-form attitude of flatness/attitude.hpp as inline functions,
// so that the lean map (flat_inputs) and attitude_from_flat share one body without a call
// or a copy in between.
#include <Eigen/Geometry>

#include "flatflight/flatness/attitude.hpp"

namespace flatflight::flatness::detail {

// The frame and the norms its derivatives need.
struct Frame {
  Vector3d b1, b2, b3;
  double tau = 0.0, inv_tau = 0.0;  // |t|, 1 / |t|
  double nu = 0.0;                  // |b3 x c| (= b1 . c)
};

inline Singularity frame(const Vector3d& t, const Heading& h, const SingularityTolerance& tol,
                         Frame& f) {
  f.tau = t.norm();
  if (!(f.tau >= tol.thrust) || f.tau == 0.0) return Singularity::kFreeFall;
  f.inv_tau = 1.0 / f.tau;
  f.b3 = f.inv_tau * t;
  const Vector3d c(h.cos_yaw, h.sin_yaw, 0.0);
  const Vector3d n = f.b3.cross(c);
  f.nu = n.norm();
  if (!(f.nu >= tol.heading) || f.nu == 0.0) return Singularity::kThrustParallelToHeading;
  f.b2 = n / f.nu;
  f.b1 = f.b2.cross(f.b3);
  return Singularity::kNone;
}

inline void store(const Frame& f, Matrix3d& R) {
  R.col(0) = f.b1;
  R.col(1) = f.b2;
  R.col(2) = f.b3;
}

// R, omega, omega' and |t|, |t|', |t|'' (thrust[0..2]) of a flat output; see attitude.hpp.
inline Singularity lean_attitude(const FlatOutput& flat, double gravity, const Heading& heading,
                                 const SingularityTolerance& tolerance, Matrix3d& R,
                                 Vector3d& omega, Vector3d& omega_dot, double (&thrust)[3]) {
  Frame f;
  const Singularity kind =
      frame(flat.acceleration + Vector3d(0.0, 0.0, gravity), heading, tolerance, f);
  if (kind != Singularity::kNone) return kind;
  const Vector3d &b1 = f.b1, &b2 = f.b2, &b3 = f.b3;
  const double tau = f.tau, inv_tau = f.inv_tau, nu = f.nu;
  const Vector3d c(heading.cos_yaw, heading.sin_yaw, 0.0),
      cp(-heading.sin_yaw, heading.cos_yaw, 0.0);
  const Vector3d& j = flat.jerk;
  const Vector3d& s = flat.snap;
  const double psi1 = flat.yaw_rate, psi2 = flat.yaw_acceleration;
  // b1 . c = nu (b1 = (c - (c.b3) b3) / nu).
  const double b3c = b3.dot(c), b2cp = b2.dot(cp), b1cp = b1.dot(cp), b3cp = b3.dot(cp);
  const double b1j = b1.dot(j), b2j = b2.dot(j);
  const double tau1 = b3.dot(j);
  const double p = -b2j * inv_tau, q = b1j * inv_tau;
  const double inv_nu = 1.0 / nu;
  const double r = (p * b3c + psi1 * b2cp) * inv_nu;
  // tau q = b1.j, tau p = -b2.j, nu r = p b3.c + psi' b2.cp, differentiated with
  // b1' = r b2 - q b3, b2' = -r b1 + p b3, b3' = q b1 - p b2, c' = psi' cp, cp' = -psi' c.
  const double tau2 = b3.dot(s) + tau * (p * p + q * q);
  const double p1 = (-b2.dot(s) + r * b1j - 2.0 * tau1 * p) * inv_tau;
  const double q1 = (b1.dot(s) + r * b2j - 2.0 * tau1 * q) * inv_tau;
  const double d_b1c = -q * b3c + psi1 * b1cp;
  const double d_b3c = q * nu + psi1 * b3cp;
  const double d_b2cp = -r * b1cp + p * b3cp;
  const double r1 = (p1 * b3c + p * d_b3c + psi2 * b2cp + psi1 * d_b2cp - r * d_b1c) * inv_nu;
  store(f, R);
  omega = Vector3d(p, q, r);
  omega_dot = Vector3d(p1, q1, r1);
  thrust[0] = tau;
  thrust[1] = tau1;
  thrust[2] = tau2;
  return Singularity::kNone;
}

}  // namespace flatflight::flatness::detail

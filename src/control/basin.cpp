#include "flatflight/control/basin.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "flatflight/error.hpp"

namespace flatflight::control {

double attitude_error_function(const Matrix3d& R, const Matrix3d& R_des) {
  // [Lee10] eq. 8; clamped to its exact range [0, 2] against rounding.
  return std::clamp(0.5 * (3.0 - (R_des.transpose() * R).trace()), 0.0, 2.0);
}

double smallest_eigenvalue(const Matrix3d& m) {
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(m, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

namespace {
struct Scalars {
  double lambda_min, k_R;
};
Scalars inequality_scalars(const Matrix3d& J, const GeometricGains& g) {
  if (!(g.attitude.minCoeff() > 0.0) || !g.attitude.allFinite()) {
    throw InputError("gains", "attitude gains K_R must be positive and finite");
  }
  if (!J.allFinite() || !(J - J.transpose()).isZero(1e-12 * J.norm())) {
    throw InputError("inertia", "must be symmetric and finite");
  }
  const double lambda_min = smallest_eigenvalue(J);
  if (!(lambda_min > 0.0)) throw InputError("inertia", "must be positive definite");
  if (g.scaling == AttitudeGainScaling::kInertiaScaled) return {1.0, g.attitude.minCoeff()};
  return {lambda_min, g.attitude.minCoeff()};
}
}  // namespace

BasinMargins basin_margins(const Matrix3d& R, const Matrix3d& R_des, const Vector3d& e_omega,
                           const Matrix3d& J, const GeometricGains& g) {
  const Scalars sc = inequality_scalars(J, g);
  BasinMargins m;
  m.psi = attitude_error_function(R, R_des);
  m.e_omega_squared = e_omega.squaredNorm();
  m.lambda_min = sc.lambda_min;
  m.k_R = sc.k_R;
  const double scale = 2.0 * sc.k_R / sc.lambda_min;
  m.tracking_angle_margin = 1.0 - m.psi;
  m.tracking_rate_bound = scale * m.tracking_angle_margin;
  m.tracking_rate_margin = m.tracking_rate_bound - m.e_omega_squared;
  m.tracking_guaranteed = m.psi < 1.0 && m.tracking_rate_margin >= 0.0;
  m.attitude_angle_margin = 2.0 - m.psi;
  m.attitude_rate_bound = scale * m.attitude_angle_margin;
  m.attitude_rate_margin = m.attitude_rate_bound - m.e_omega_squared;
  m.attitude_guaranteed = m.psi < 2.0 && m.attitude_rate_margin >= 0.0;
  // Energy form: M = K_R^-1 J (unscaled) or K_R^-1 (J-scaled), for diagonal J.
  double kinetic;
  const bool diagonal = (J - Matrix3d(J.diagonal().asDiagonal())).isZero(0.0);
  if (g.scaling == AttitudeGainScaling::kInertiaScaled) {
    kinetic = 0.5 * e_omega.cwiseProduct(e_omega).cwiseQuotient(g.attitude).sum();
  } else if (diagonal) {
    kinetic =
        0.5 *
        e_omega.cwiseProduct(J.diagonal().cwiseProduct(e_omega)).cwiseQuotient(g.attitude).sum();
  } else {
    const double lambda_max =
        Eigen::SelfAdjointEigenSolver<Matrix3d>(J, Eigen::EigenvaluesOnly).eigenvalues()[2];
    kinetic = 0.5 * lambda_max * m.e_omega_squared / sc.k_R;
  }
  m.tracking_energy_margin = 1.0 - (kinetic + m.psi);
  m.attitude_energy_margin = 2.0 - (kinetic + m.psi);
  return m;
}

double guaranteed_rate_at_zero_attitude_error(const Matrix3d& J, const GeometricGains& g) {
  const Scalars sc = inequality_scalars(J, g);
  return std::sqrt(2.0 * sc.k_R / sc.lambda_min);
}

}  // namespace flatflight::control

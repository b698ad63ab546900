#pragma once
// The basin-of-attraction inequalities of [Lee10] as the lecture quotes them (docs/math.md):
//
//   Psi(R, R_des) = 1/2 tr[I - R_des^T R]
//   tracking (position) result:  Psi < 1  and  |e_w|^2 <= (2 / lambda_min(J)) k_R (1 - Psi)
//   attitude-only result:        Psi < 2  and  |e_w|^2 <= (2 / lambda_min(J)) k_R (2 - Psi)
//
// What "k_R" and "J" mean depends on the gains' scaling. With unscaled gains ([Lee10],
// moment -K_R e_R - ...), k_R is min_i K_R,ii and J the vehicle's inertia. With J-scaled gains
// (the lecture, moment -J K_R e_R - ...), the closed loop is Lee's with inertia I and gain
// matrix K_R, so lambda_min = 1 and k_R = min_i K_R,ii: the bound no longer depends on J.
//
// The energy form is the bound that the Lyapunov argument actually delivers for the
// attitude dynamics with diagonal J and K_R: along the closed loop (constant R_des, w_des = 0)
// W = 1/2 e_w^T M e_w + Psi, M = K_R^-1 J (unscaled) or K_R^-1 (J-scaled), is non-increasing
// (dW/dt = -e_w^T K_R^-1 K_w e_w), so W(0) < c keeps Psi < c for ever. It differs from the
// lecture's form by lambda_max(M) versus 1/(k_R/lambda_min): the lecture's inequality with
// lambda_min(J) is not sufficient on its own when J is not isotropic (docs/control.md).
// For a non-diagonal J the energy form uses the conservative M = lambda_max(J)/k_R I.
#include "flatflight/control/geometric.hpp"

namespace flatflight::control {

// Psi(R, R_des) = 1/2 tr[I - R_des^T R], in [0, 2]; 1 - cos(angle of R_des^T R).
double attitude_error_function(const Matrix3d& R, const Matrix3d& R_des);

struct BasinMargins {
  double psi = 0.0;              // Psi(R, R_des)
  double e_omega_squared = 0.0;  // |e_w|^2, (rad/s)^2
  double lambda_min = 0.0;       // the lambda_min of the inequality (1 for J-scaled gains)
  double k_R = 0.0;              // the scalar gain of the inequality
  // Tracking result: margins are positive inside the basin.
  double tracking_angle_margin = 0.0;  // 1 - Psi
  double tracking_rate_bound = 0.0;    // (2/lambda_min) k_R (1 - Psi), (rad/s)^2; <= 0 if Psi >= 1
  double tracking_rate_margin = 0.0;   // tracking_rate_bound - |e_w|^2
  bool tracking_guaranteed = false;    // Psi < 1 and |e_w|^2 <= bound
  // Attitude-only result.
  double attitude_angle_margin = 0.0;  // 2 - Psi
  double attitude_rate_bound = 0.0;    // (2/lambda_min) k_R (2 - Psi)
  double attitude_rate_margin = 0.0;
  bool attitude_guaranteed = false;
  // Energy forms: c - (1/2 e_w^T M e_w + Psi), c = 1 (tracking) or 2 (attitude only).
  double tracking_energy_margin = 0.0;
  double attitude_energy_margin = 0.0;
};

// e_omega = w - R^T R_des w_des (angular_velocity_error). Throws InputError("gains", ...)
// for non-positive attitude gains and InputError("inertia", ...) for a J that is not
// symmetric positive definite.
BasinMargins basin_margins(const Matrix3d& R, const Matrix3d& R_des, const Vector3d& e_omega,
                           const Matrix3d& inertia, const GeometricGains& gains);

// The guaranteed |e_w(0)| at R = R_des (Psi = 0) for the tracking result:
// sqrt(2 k_R / lambda_min). rad/s.
double guaranteed_rate_at_zero_attitude_error(const Matrix3d& inertia, const GeometricGains& g);

// lambda_min of a symmetric 3x3 matrix.
double smallest_eigenvalue(const Matrix3d& symmetric);

}  // namespace flatflight::control

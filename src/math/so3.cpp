#include "flatflight/math/so3.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace flatflight::math {

Matrix3d exp_so3(const Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a, b;  // sin(t)/t and (1 - cos(t))/t^2
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0 * (1.0 - theta2 / 20.0);
    b = 0.5 - theta2 / 24.0 * (1.0 - theta2 / 30.0);
  } else {
    a = std::sin(theta) / theta;
    // (1 - cos t) = 2 sin^2(t/2) avoids cancellation for small t.
    const double s = std::sin(0.5 * theta);
    b = 2.0 * s * s / theta2;
  }
  const Matrix3d K = hat(phi);
  return Matrix3d::Identity() + a * K + b * K * K;
}

double rotation_angle(const Matrix3d& R) {
  const Vector3d v = vee(R);  // sin(theta) * axis
  const double c = 0.5 * (R.trace() - 1.0);
  return std::atan2(v.norm(), c);
}

Vector3d log_so3(const Matrix3d& R) {
  const Vector3d v = vee(R);
  const double s = v.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(s, c);
  if (c > 0.0) {
    // theta < pi/2: phi = v * theta / sin(theta), with the series for tiny angles.
    const double scale = s < 1e-6 ? 1.0 + s * s / 6.0 : theta / s;
    return scale * v;
  }
  // theta >= pi/2: sin(theta) loses the axis near pi; take it from the symmetric part,
  // (R + R^T)/2 - c I = (1 - c) a a^T, and its sign from v = sin(theta) a.
  const Matrix3d B = 0.5 * (R + R.transpose()) - c * Matrix3d::Identity();
  int i = 0;
  B.diagonal().maxCoeff(&i);
  Vector3d axis = B.col(i) / std::sqrt(B(i, i) * (1.0 - c));
  axis.normalize();
  if (axis.dot(v) < 0.0) axis = -axis;
  return theta * axis;
}

Matrix3d project_to_so3(const Matrix3d& m) {
  Eigen::JacobiSVD<Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d U = svd.matrixU();
  const Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

Matrix3d rotation_from_euler_zxy(const EulerZXY& e) {
  const double cf = std::cos(e.roll), sf = std::sin(e.roll);
  const double ct = std::cos(e.pitch), st = std::sin(e.pitch);
  const double cp = std::cos(e.yaw), sp = std::sin(e.yaw);
  Matrix3d R;
  R << cp * ct - sf * sp * st, -cf * sp, cp * st + ct * sf * sp,  //
      ct * sp + cp * sf * st, cf * cp, sp * st - cp * ct * sf,    //
      -cf * st, sf, cf * ct;
  return R;
}

EulerZXY euler_zxy_from_rotation(const Matrix3d& R) {
  EulerZXY e;
  e.roll = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  const double cf = std::hypot(R(0, 1), R(1, 1));
  if (cf < 1e-12) {
    // Gimbal lock: R = Rz(yaw + sign * pitch) Rx(+-pi/2); report it all as yaw.
    e.pitch = 0.0;
    e.yaw = std::atan2(R(1, 0), R(0, 0));
    return e;
  }
  e.yaw = std::atan2(-R(0, 1), R(1, 1));
  e.pitch = std::atan2(-R(2, 0), R(2, 2));
  return e;
}

Matrix3d euler_zxy_rates_to_body_rates(const EulerZXY& e) {
  const double cf = std::cos(e.roll), sf = std::sin(e.roll);
  const double ct = std::cos(e.pitch), st = std::sin(e.pitch);
  Matrix3d W;
  // p = ct phi' - cf st psi',  q = theta' + sf psi',  r = st phi' + cf ct psi'
  W << ct, 0.0, -cf * st,  //
      0.0, 1.0, sf,        //
      st, 0.0, cf * ct;
  return W;
}

Vector4d quaternion_wxyz_from_rotation(const Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  Vector4d out(q.w(), q.x(), q.y(), q.z());
  if (out[0] < 0.0) out = -out;
  return out;
}

Matrix3d rotation_from_quaternion_wxyz(const Vector4d& q_wxyz) {
  const double n = q_wxyz.norm();
  if (!std::isfinite(n) || n == 0.0) {
    throw std::invalid_argument("quaternion (w, x, y, z) must be finite and non-zero");
  }
  const Eigen::Quaterniond q(q_wxyz[0] / n, q_wxyz[1] / n, q_wxyz[2] / n, q_wxyz[3] / n);
  return q.toRotationMatrix();
}

Matrix3d random_rotation(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(gen), u2 = u(gen), u3 = u(gen);
  const double two_pi = 2.0 * std::numbers::pi;
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(a * std::sin(two_pi * u2), a * std::cos(two_pi * u2),
                             b * std::sin(two_pi * u3), b * std::cos(two_pi * u3));
  return q.normalized().toRotationMatrix();
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace flatflight::math

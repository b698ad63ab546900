#pragma once
// Rotations: hat/vee, SO(3) exponential and logarithm, Z-X-Y Euler angles, quaternions.
//
// Conventions (docs/architecture.md): R maps body to world (R_WB); angular velocity is in
// the body frame, Rdot = R hat(omega_B); quaternions are written (w, x, y, z).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

namespace flatflight::math {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

// hat(a) b = a x b.
inline Matrix3d hat(const Vector3d& a) {
  Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// Inverse of hat, applied to the skew-symmetric part of m (so vee(hat(a)) == a exactly).
inline Vector3d vee(const Matrix3d& m) {
  return 0.5 * Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

// Rodrigues' formula, exp(hat(phi)); series near |phi| = 0 keep full precision.
Matrix3d exp_so3(const Vector3d& phi);

// Principal logarithm: returns phi with |phi| in [0, pi] and exp_so3(phi) == R. Accurate
// near 0 (series) and near pi (axis from the symmetric part, sign from the skew part).
Vector3d log_so3(const Matrix3d& R);

// Rotation angle in [0, pi] of R, accurate over the whole range.
double rotation_angle(const Matrix3d& R);

// The nearest rotation matrix to m in the Frobenius norm (SVD, det = +1 enforced).
Matrix3d project_to_so3(const Matrix3d& m);

// One Newton-Schulz step towards the polar factor, m (3I - m^T m) / 2: for an m that is
// orthonormal up to e it returns one orthonormal up to O(e^2). Cheap; for integrators.
inline Matrix3d reorthonormalize(const Matrix3d& m) {
  return 0.5 * m * (3.0 * Matrix3d::Identity() - m.transpose() * m);
}

// Z-X-Y Euler angles of docs/math.md: R = Rz(yaw) Rx(roll) Ry(pitch).
struct EulerZXY {
  double roll = 0.0;   // phi, about the intermediate x axis, in [-pi/2, pi/2]
  double pitch = 0.0;  // theta, about the body y axis, in (-pi, pi]
  double yaw = 0.0;    // psi, about world z, in (-pi, pi]
};
Matrix3d rotation_from_euler_zxy(const EulerZXY& angles);
// Singular at roll = +-pi/2 (gimbal lock), where yaw and pitch are not separable: there it
// returns pitch = 0 and puts the whole rotation about z into yaw.
EulerZXY euler_zxy_from_rotation(const Matrix3d& R);
// omega_B = W(roll, pitch) * [roll_rate, pitch_rate, yaw_rate]  (docs/math.md).
Matrix3d euler_zxy_rates_to_body_rates(const EulerZXY& angles);

// Quaternions, always (w, x, y, z). The returned quaternion has w >= 0.
Vector4d quaternion_wxyz_from_rotation(const Matrix3d& R);
// Normalises its argument; throws std::invalid_argument for a zero or non-finite quaternion.
Matrix3d rotation_from_quaternion_wxyz(const Vector4d& q_wxyz);

// A rotation drawn uniformly (Haar measure) on SO(3) [Shoemake 1992].
Matrix3d random_rotation(std::mt19937_64& gen);

// An angle wrapped into (-pi, pi].
double wrap_angle(double angle);

}  // namespace flatflight::math

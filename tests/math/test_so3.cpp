#include "flatflight/math/so3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <random>

namespace fm = flatflight::math;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
constexpr double kPi = std::numbers::pi;

Vector3d random_unit(std::mt19937_64& gen) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d v(n(gen), n(gen), n(gen));
  return v.normalized();
}

double orthonormality_error(const Matrix3d& R) {
  return (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff();
}
}  // namespace

TEST(So3, HatIsTheCrossProductAndVeeInvertsIt) {
  std::mt19937_64 gen(1);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d a = 3.0 * random_unit(gen), b = random_unit(gen);
    EXPECT_LT((fm::hat(a) * b - a.cross(b)).norm(), 1e-15);
    EXPECT_EQ(fm::vee(fm::hat(a)), a);
  }
}

TEST(So3, ExpMatchesAngleAxisOverTheWholeRange) {
  std::mt19937_64 gen(2);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 5000; ++i) {
    const Vector3d axis = random_unit(gen);
    const double theta = angle(gen);
    const Matrix3d reference = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((fm::exp_so3(theta * axis) - reference).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(So3, LogInvertsExpNearZeroNearPiAndBetween) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0;
  for (int i = 0; i < 6000; ++i) {
    const Vector3d axis = random_unit(gen);
    double theta;
    switch (i % 3) {
      case 0: theta = u(gen) * kPi; break;                // anywhere
      case 1: theta = u(gen) * 1e-8; break;               // within 1e-8 of 0
      default: theta = kPi - 1e-12 - u(gen) * 1e-8; break;  // within 1e-8 of pi
    }
    const Vector3d phi = theta * axis;
    const Matrix3d R = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    const Vector3d back = fm::log_so3(R);
    // Near pi the rotation itself is only known to ~1e-16 per entry; the angle-axis vector
    // is then determined to ~1e-15 / sin-free accuracy.
    EXPECT_LT((back - phi).norm(), 2e-15 + 1e-14 * theta) << "theta = " << theta;
    EXPECT_LT((fm::exp_so3(back) - R).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(fm::rotation_angle(R), theta, 1e-14);
    ++cases;
  }
  EXPECT_EQ(cases, 6000);
}

TEST(So3, LogOfExactHalfTurnHasAnglepi) {
  for (const Vector3d& axis : {Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1),
                              Vector3d(1, 1, 1).normalized()}) {
    const Matrix3d R = 2.0 * axis * axis.transpose() - Matrix3d::Identity();
    const Vector3d phi = fm::log_so3(R);
    EXPECT_NEAR(phi.norm(), kPi, 1e-15);
    EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-15);
  }
}

TEST(So3, EulerZxyIsRzRxRyAndRoundTrips) {
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    fm::EulerZXY e{0.999 * u(gen) * kPi / 2, u(gen) * kPi, u(gen) * kPi};
    const Matrix3d reference = (Eigen::AngleAxisd(e.yaw, Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(e.roll, Vector3d::UnitX()) *
                                Eigen::AngleAxisd(e.pitch, Vector3d::UnitY()))
                                   .toRotationMatrix();
    const Matrix3d R = fm::rotation_from_euler_zxy(e);
    EXPECT_LT((R - reference).cwiseAbs().maxCoeff(), 1e-15);
    const fm::EulerZXY back = fm::euler_zxy_from_rotation(R);
    EXPECT_NEAR(back.roll, e.roll, 1e-12);
    EXPECT_NEAR(back.pitch, e.pitch, 1e-12);
    EXPECT_NEAR(back.yaw, e.yaw, 1e-12);
  }
}

TEST(So3, EulerRatesMapToBodyRatesLikeRtransposeRdot) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const fm::EulerZXY e{0.9 * u(gen), u(gen) * 3.0, u(gen) * 3.0};
    const Vector3d rates(u(gen), u(gen), u(gen));  // roll, pitch, yaw rates
    const double h = 1e-6;
    auto at = [&](double s) {
      return fm::rotation_from_euler_zxy(
          {e.roll + s * rates[0], e.pitch + s * rates[1], e.yaw + s * rates[2]});
    };
    const Matrix3d R_dot = (at(h) - at(-h)) / (2 * h);
    const Vector3d omega_fd = fm::vee(at(0).transpose() * R_dot);
    const Vector3d omega = fm::euler_zxy_rates_to_body_rates(e) * rates;
    EXPECT_LT((omega - omega_fd).norm(), 1e-8);
  }
}

TEST(So3, QuaternionsAreWxyzAndRoundTrip) {
  std::mt19937_64 gen(6);
  for (int i = 0; i < 3000; ++i) {
    const Matrix3d R = fm::random_rotation(gen);
    const Eigen::Vector4d q = fm::quaternion_wxyz_from_rotation(R);
    EXPECT_GE(q[0], 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((fm::rotation_from_quaternion_wxyz(q) - R).cwiseAbs().maxCoeff(), 4e-15);
    const Eigen::Quaterniond reference(R);
    EXPECT_NEAR(std::abs(q.dot(Eigen::Vector4d(reference.w(), reference.x(), reference.y(),
                                               reference.z()))),
                1.0, 1e-14);
  }
  // 90 degrees about z: (w, x, y, z) = (cos 45, 0, 0, sin 45).
  const Eigen::Vector4d qz = fm::quaternion_wxyz_from_rotation(
      Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()).toRotationMatrix());
  EXPECT_NEAR(qz[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(qz[3], std::sqrt(0.5), 1e-15);
  EXPECT_THROW(fm::rotation_from_quaternion_wxyz(Eigen::Vector4d::Zero()), std::invalid_argument);
}

TEST(So3, ReorthonormalisationSquaresTheErrorAndProjectionIsExact) {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Matrix3d R = fm::random_rotation(gen);
    Matrix3d noise;
    for (int k = 0; k < 9; ++k) noise(k / 3, k % 3) = n(gen);
    const Matrix3d perturbed = R + 1e-6 * noise;
    const double e0 = orthonormality_error(perturbed);
    EXPECT_LT(orthonormality_error(fm::reorthonormalize(perturbed)), 3.0 * e0 * e0 + 1e-15);
    const Matrix3d P = fm::project_to_so3(perturbed);
    EXPECT_LT(orthonormality_error(P), 4e-15);
    EXPECT_NEAR(P.determinant(), 1.0, 4e-15);
    EXPECT_LT((P - R).norm(), 1e-5);
  }
}

TEST(So3, RandomRotationsAreHaarDistributed) {
  // Under the Haar measure E[R] = 0 and the angle has CDF (theta - sin theta) / pi.
  std::mt19937_64 gen(8);
  const int n = 20000;
  Matrix3d mean = Matrix3d::Zero();
  int below_half_pi = 0;
  for (int i = 0; i < n; ++i) {
    const Matrix3d R = fm::random_rotation(gen);
    mean += R / n;
    below_half_pi += fm::rotation_angle(R) < kPi / 2;
  }
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.03);
  const double expected = (kPi / 2 - 1.0) / kPi;  // 0.1817
  EXPECT_NEAR(static_cast<double>(below_half_pi) / n, expected, 0.01);
}

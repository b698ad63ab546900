// The geometric controller against hand computations, finite differences and the defects
// found in peer implementations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "closed_loop.hpp"
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

model::Vehicle test_vehicle() {
  model::VehicleParams p = model::preset_params("plus");
  p.inertia = Vector3d(2.0e-3, 3.0e-3, 4.5e-3).asDiagonal();
  return model::Vehicle(p);
}

Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}

TEST(GeometricController, MatchesHandComputationAtAFixedState) {
  const model::Vehicle v = test_vehicle();
  GeometricGains g;
  g.position = Vector3d(2.0, 3.0, 4.0);
  g.velocity = Vector3d(1.0, 1.5, 2.0);
  g.attitude = Vector3d(100.0, 200.0, 50.0);
  g.rate = Vector3d(10.0, 20.0, 5.0);
  GeometricOptions pure;  // the bare law of docs/math.md, no thrust shaping
  pure.attitude_priority = false;
  const GeometricController ctl(v, g, pure);
  model::State s;
  s.position = Vector3d(0.1, -0.2, 0.3);
  s.velocity = Vector3d(0.5, 0.0, -0.5);
  const double alpha = 0.3;
  s.R_WB = rot_x(alpha);
  s.omega_B = Vector3d(1.0, 2.0, 3.0);
  Reference r = Reference::hover();
  r.flat.acceleration =
      Vector3d(0.0, 0.0, 0.19);  // t = m (a + g e3) stays vertical at e_p, e_v = 0
  const GeometricOutput out = ctl.evaluate(s, r);

  // Desired acceleration by hand: a_T + K_v (0 - v) + K_p (0 - p).
  const double m = 0.5, gz = 9.81;
  const Vector3d acc(-1.0 * 0.5 - 2.0 * 0.1, 0.0 - 3.0 * -0.2, 0.19 - 2.0 * -0.5 - 4.0 * 0.3);
  const Vector3d t = m * (acc + Vector3d(0, 0, gz));
  EXPECT_NEAR((out.force_des - t).norm(), 0.0, 1e-13);
  // u1 = t . R e3, R e3 = (0, -sin a, cos a).
  EXPECT_NEAR(out.command.thrust, t.y() * -std::sin(alpha) + t.z() * std::cos(alpha), 1e-13);
  // R_des from the Z-X-Y Euler solution with yaw 0: b3 = (s_theta, -s_phi c_theta, c_phi c_theta).
  const Vector3d b3 = t.normalized();
  const double theta = std::asin(b3.x()), phi = std::atan2(-b3.y(), b3.z());
  const Matrix3d R_des = math::rotation_from_euler_zxy({phi, theta, 0.0});
  EXPECT_NEAR((out.R_des - R_des).norm(), 0.0, 1e-14);
  // e_R = 1/2 (R_des^T R - R^T R_des)^vee; e_w = w (w_des = 0).
  const Matrix3d E = R_des.transpose() * s.R_WB - s.R_WB.transpose() * R_des;
  const Vector3d e_R(0.5 * E(2, 1), 0.5 * E(0, 2), 0.5 * E(1, 0));
  EXPECT_NEAR((out.e_R - e_R).norm(), 0.0, 1e-14);
  EXPECT_NEAR((out.e_omega - s.omega_B).norm(), 0.0, 1e-15);
  // u2 = w x J w - J (K_R e_R + K_w e_w), with w x J w written out by components.
  const double Jx = 2.0e-3, Jy = 3.0e-3, Jz = 4.5e-3, p = 1.0, q = 2.0, rr = 3.0;
  const Vector3d gyro((Jz - Jy) * q * rr, (Jx - Jz) * p * rr, (Jy - Jx) * p * q);
  const Vector3d u2(gyro.x() - Jx * (100.0 * e_R.x() + 10.0 * p),
                    gyro.y() - Jy * (200.0 * e_R.y() + 20.0 * q),
                    gyro.z() - Jz * (50.0 * e_R.z() + 5.0 * rr));
  EXPECT_NEAR((out.command.moment_B - u2).norm(), 0.0, 1e-15);
}

// Defect 1: the gyroscopic term written w x w is always zero. Here it is 40% of the moment.
TEST(GeometricController, GyroscopicTermIsOmegaCrossJOmega) {
  const model::Vehicle v = test_vehicle();
  const GeometricController ctl(v);
  model::State s;
  s.omega_B = Vector3d(4.0, -3.0, 2.0);
  // Zero gains isolate the gyroscopic term: u2 = w x J w exactly.
  GeometricGains zero;
  zero.attitude = Vector3d::Constant(1e-300);
  zero.rate = Vector3d::Zero();
  const GeometricController bare(v, zero);
  const Vector3d u2 = bare.evaluate(s, Reference::hover()).command.moment_B;
  const Vector3d expected((4.5e-3 - 3.0e-3) * -3.0 * 2.0, (2.0e-3 - 4.5e-3) * 4.0 * 2.0,
                          (3.0e-3 - 2.0e-3) * 4.0 * -3.0);
  EXPECT_NEAR((u2 - expected).norm(), 0.0, 1e-15);
  EXPECT_GT(expected.norm(), 0.01);  // what a w x w implementation would have dropped
  (void)ctl;
}

// Defect 2: e_w in the wrong frame. e_w must vanish exactly when the body turns with the
// desired body in the world frame, R w = R_des w_des.
TEST(GeometricController, AngularVelocityErrorIsInTheCurrentBodyFrame) {
  std::mt19937_64 gen(7);
  for (int i = 0; i < 20; ++i) {
    const Matrix3d R = math::random_rotation(gen), R_des = math::random_rotation(gen);
    const Vector3d w_des(0.3 * i - 2.0, 1.0, -0.5 * i);
    const Vector3d w = R.transpose() * (R_des * w_des);  // same world angular velocity
    EXPECT_LT(angular_velocity_error(R, w, R_des, w_des).norm(), 1e-13 * (1.0 + w_des.norm()));
    // The peer form R_des^T R w_des does not vanish there.
    const Vector3d wrong = w - R_des.transpose() * R * w_des;
    if (w_des.norm() > 0.5) {
      EXPECT_GT(wrong.norm(), 1e-3);
    }
  }
}

// The reference's own attitude rates against central finite differences of R_T(t):
// hat(w) ~ R^T R', w' ~ (w(t+h) - w(t-h)) / 2h. Catches r = psi' e3.b3 (docs/math.md).
TEST(AttitudeFromFlat, RatesMatchFiniteDifferences) {
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.1, 2.5, 4.0}) {
    const flatness::FlatAttitude ra = testing::attitude_of(testing::wobble(t), 9.81);
    const flatness::FlatAttitude ap = testing::attitude_of(testing::wobble(t + h), 9.81);
    const flatness::FlatAttitude am = testing::attitude_of(testing::wobble(t - h), 9.81);
    const Matrix3d R_dot = (ap.R_WB - am.R_WB) / (2.0 * h);
    const Vector3d w_fd = math::vee(ra.R_WB.transpose() * R_dot);
    EXPECT_LT((ra.omega_B - w_fd).norm(), 1e-8) << "t=" << t;
    const Vector3d w_dot_fd = (ap.omega_B - am.omega_B) / (2.0 * h);
    EXPECT_LT((ra.omega_dot_B - w_dot_fd).norm(), 1e-7) << "t=" << t;
    // The approximation r = psi' (e3 . b3) is visibly off on this curve.
    EXPECT_GT(std::abs(ra.omega_B.z() - testing::wobble(t).flat.yaw_rate * ra.R_WB(2, 2)), 1e-4)
        << "t=" << t;
  }
}

// Defect 3: dropping the angular-velocity feed-forward (w_des = [0, 0, psi']). On the
// reference, with R = R_T and w = w_T, Lee's law has e_R = e_w = 0 and returns the
// flatness moment J w' + w x J w; the peer form leaves an e_w of the size of w_T.
TEST(GeometricController, FullFeedForwardIsExactOnTheReference) {
  const model::Vehicle v = test_vehicle();
  GeometricOptions pure;
  pure.attitude_priority = false;
  const GeometricController ctl(v, {}, pure);
  for (double t : {0.2, 1.0, 1.7}) {
    const Reference r = testing::wobble(t);
    const flatness::FlatAttitude ra = testing::attitude_of(r, v.gravity());
    model::State s;
    s.position = r.flat.position;
    s.velocity = r.flat.velocity;
    s.R_WB = ra.R_WB;
    s.omega_B = ra.omega_B;
    const GeometricOutput out = ctl.evaluate(s, r);
    EXPECT_LT(out.e_R.norm(), 1e-14);
    EXPECT_LT(out.e_omega.norm(), 1e-14);
    const Matrix3d& J = v.inertia();
    const Vector3d u2 = J * ra.omega_dot_B + ra.omega_B.cross(J * ra.omega_B);
    EXPECT_LT((out.command.moment_B - u2).norm(), 1e-12);
    EXPECT_NEAR(out.command.thrust, v.mass() * (r.flat.acceleration + Vector3d(0, 0, 9.81)).norm(),
                1e-12);
    Reference peer = r;
    peer.has_body_rates = true;
    peer.omega_des = Vector3d(0.0, 0.0, r.flat.yaw_rate);
    peer.omega_dot_des = Vector3d::Zero();
    const GeometricOutput bad = ctl.evaluate(s, peer);
    EXPECT_GT(bad.e_omega.norm(), 0.02) << "t=" << t;
  }
}

// Without the feed-forward the attitude law is the plain PD one whatever the reference
// carries: w_des enters neither the rate error nor the moment, so a reference with the
// flatness map's body rates gives the same command as its bare flat outputs, and
// u2 = w x J w - J (K_R e_R + K_w w) by hand.
TEST(GeometricController, NoFeedForwardDropsTheDesiredRatesEverywhere) {
  const model::Vehicle v = test_vehicle();
  GeometricOptions plain;
  plain.feed_forward = false;
  plain.attitude_priority = false;
  const GeometricController ctl(v, {}, plain);
  for (double t : {0.2, 1.0, 1.7}) {
    const Reference bare = testing::wobble(t);
    const flatness::FlatAttitude ra = testing::attitude_of(bare, v.gravity());
    Reference rich = bare;
    rich.has_body_rates = true;
    rich.omega_des = ra.omega_B;
    rich.omega_dot_des = ra.omega_dot_B;
    model::State s;
    s.position = bare.flat.position + Vector3d(0.01, -0.02, 0.03);
    s.velocity = bare.flat.velocity;
    s.R_WB = rot_x(0.1) * ra.R_WB;
    s.omega_B = Vector3d(0.3, -0.2, 0.1);
    const GeometricOutput a = ctl.evaluate(s, bare), b = ctl.evaluate(s, rich);
    EXPECT_EQ(a.command.moment_B, b.command.moment_B) << "t=" << t;
    EXPECT_EQ(a.command.thrust, b.command.thrust);
    EXPECT_EQ(b.e_omega, s.omega_B);
    EXPECT_EQ(b.omega_des, Vector3d::Zero());
    const Matrix3d& J = v.inertia();
    const GeometricGains g;
    const Vector3d by_hand = s.omega_B.cross(J * s.omega_B) -
                             J * (g.attitude.cwiseProduct(b.e_R) + g.rate.cwiseProduct(s.omega_B));
    EXPECT_LT((b.command.moment_B - by_hand).norm(), 1e-12 * by_hand.norm());
  }
}

// The attitude controller follows the same option: with the feed-forward off a target that
// carries body rates gives the command of the bare attitude target; with it on, it does not.
TEST(AttitudeController, NoFeedForwardDropsTheTargetsRates) {
  const model::Vehicle v = test_vehicle();
  GeometricOptions plain;
  plain.feed_forward = false;
  plain.attitude_priority = false;
  GeometricOptions full = plain;
  full.feed_forward = true;
  Reference bare;
  bare.has_attitude = true;
  bare.attitude = rot_x(0.6);
  bare.thrust = v.hover_thrust();
  Reference rich = bare;
  rich.has_body_rates = true;
  rich.omega_des = Vector3d(1.5, -0.5, 0.25);
  rich.omega_dot_des = Vector3d(4.0, 2.0, -1.0);
  model::State s;
  s.R_WB = rot_x(0.5);
  s.omega_B = Vector3d(0.3, -0.2, 0.1);
  const AttitudeController off(v, {}, plain), on(v, {}, full);
  EXPECT_EQ(off.compute(s, rich).moment_B, off.compute(s, bare).moment_B);
  EXPECT_GT((on.compute(s, rich).moment_B - on.compute(s, bare).moment_B).norm(), 1e-4);
}

TEST(GeometricController, FreeFallHoldsTheCurrentThrustAxis) {
  const model::Vehicle v = test_vehicle();
  GeometricOptions pure;
  pure.attitude_priority = false;
  const GeometricController ctl(v, {}, pure);
  const GeometricController shaped(v);
  model::State s;
  s.R_WB = rot_x(0.7);
  s.omega_B = Vector3d(0.1, 0.2, 0.3);
  for (double residual : {0.0, 1e-12, -1e-9}) {
    Reference r = Reference::hover();
    r.flat.acceleration = Vector3d(0.0, 0.0, -9.81 + residual);  // t = m (a + g e3) ~ 0
    const GeometricOutput out = ctl.evaluate(s, r);
    EXPECT_TRUE(out.free_fall);
    EXPECT_TRUE(out.command.moment_B.allFinite());
    EXPECT_TRUE(out.R_des.allFinite());
    EXPECT_NEAR((out.R_des.col(2) - s.R_WB.col(2)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((out.R_des.transpose() * out.R_des - Matrix3d::Identity()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(out.command.thrust, 0.0, 1e-8);
    // With attitude priority the thrust is the least that lets the rotors make u2.
    const GeometricOutput o2 = shaped.evaluate(s, r);
    EXPECT_TRUE(o2.free_fall);
    EXPECT_GE(o2.command.thrust, 0.0);
    EXPECT_FALSE(v.mix(o2.command.thrust, o2.command.moment_B).saturated);
    // Heading still tracked: R_des's b2 is horizontal-perpendicular to c as usual.
    EXPECT_NEAR(out.R_des.col(1).x(), 0.0, 1e-15);
  }
  // Just above the threshold the regular formula applies and agrees with the fallback here.
  Reference r = Reference::hover();
  r.flat.acceleration = Vector3d(0.0, 0.0, -9.81 + 1e-3);
  EXPECT_FALSE(ctl.evaluate(s, r).free_fall);
}

struct DesiredFrame {
  Matrix3d R_des = Matrix3d::Identity();
  flatness::Singularity kind = flatness::Singularity::kNone;
};

TEST(DesiredAttitude, ThrustParallelToHeadingIsDefined) {
  for (double yaw : {0.0, 0.8, -2.5}) {
    const Vector3d c(std::cos(yaw), std::sin(yaw), 0.0), y_c(-std::sin(yaw), std::cos(yaw), 0.0);
    for (double sign : {1.0, -1.0}) {
      DesiredFrame d;
      d.kind = flatness::body_frame_or_limit(sign * 3.0 * c, flatness::Heading(yaw),
                                             Vector3d::UnitZ(), d.R_des, {1e-9, 1e-6});
      EXPECT_EQ(d.kind, flatness::Singularity::kThrustParallelToHeading);
      EXPECT_TRUE(d.R_des.allFinite());
      EXPECT_NEAR((d.R_des.transpose() * d.R_des - Matrix3d::Identity()).norm(), 0.0, 1e-15);
      EXPECT_NEAR(d.R_des.determinant(), 1.0, 1e-15);
      EXPECT_NEAR((d.R_des.col(2) - sign * c).norm(), 0.0, 1e-15);
      EXPECT_NEAR((d.R_des.col(1) - y_c).norm(), 0.0, 1e-15);
      // The limit from above: thrust tilted up by 1e-4 rad gives almost the same R_des.
      const Vector3d tilted = sign * std::cos(1e-4) * c + std::sin(1e-4) * Vector3d::UnitZ();
      DesiredFrame near;
      near.kind = flatness::body_frame_or_limit(tilted, flatness::Heading(yaw), Vector3d::UnitZ(),
                                                near.R_des, {1e-9, 1e-6});
      EXPECT_EQ(near.kind, flatness::Singularity::kNone);
      EXPECT_LT((near.R_des - d.R_des).norm(), 1e-3);
    }
  }
}

TEST(AttitudeError, RodriguesAndVeeFormsAgreeToFirstOrderAndDifferBeyond) {
  const Matrix3d R_des = math::rotation_from_euler_zxy({0.2, -0.1, 0.4});
  for (double a : {1e-4, 0.5, 2.0, 3.0}) {
    const Vector3d axis = Vector3d(1.0, -2.0, 0.5).normalized();
    const Matrix3d R = R_des * math::exp_so3(a * axis);  // R^T R_des = exp(-a axis)
    const Vector3d vee = attitude_error(R, R_des, AttitudeErrorForm::kVee);
    const Vector3d rod = attitude_error(R, R_des, AttitudeErrorForm::kRodrigues);
    EXPECT_NEAR((rod - a * axis).norm(), 0.0, 1e-12);            // e_R = -theta a with a -> -axis
    EXPECT_NEAR((vee - std::sin(a) * axis).norm(), 0.0, 1e-12);  // vee form: sin(theta) axis
  }
}

// With a yaw error psi on top of a tilt phi (R_des^T R = Rz(psi) Rx(phi)) the vee form's
// tilt part is sin(phi) cos(psi / 2): worked out by hand from the skew part of
// Rz(psi) Rx(phi), e_R = 1/2 (sin phi (1 + cos psi), sin psi sin phi, sin psi (1 + cos phi)).
// Half a turn of yaw error leaves no torque against the tilt (docs/simulation.md, the
// collision-recovery experiment).
TEST(AttitudeError, VeeTiltPartFadesWithTheYawErrorAsCosHalfPsi) {
  const Matrix3d R_des = math::rotation_from_euler_zxy({0.3, 0.1, -0.7});
  for (double phi : {0.1, 0.6, 1.2}) {
    for (double psi : {0.0, 1.0, 2.2, 3.0, std::numbers::pi}) {
      const Matrix3d E =
          math::exp_so3(psi * Vector3d::UnitZ()) * math::exp_so3(phi * Vector3d::UnitX());
      const Vector3d e = attitude_error(R_des * E, R_des, AttitudeErrorForm::kVee);
      const Vector3d hand(std::sin(phi) * (1 + std::cos(psi)), std::sin(psi) * std::sin(phi),
                          std::sin(psi) * (1 + std::cos(phi)));
      EXPECT_NEAR((e - 0.5 * hand).norm(), 0.0, 1e-12) << phi << " " << psi;
      EXPECT_NEAR(e.head<2>().norm(), std::sin(phi) * std::abs(std::cos(psi / 2)), 1e-12);
    }
  }
}

}  // namespace
}  // namespace flatflight::control

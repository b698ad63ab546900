#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"

using namespace flatflight::model;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// A vehicle with a full, non-symmetric (all three principal moments distinct, axes not
// aligned with the body frame) inertia.
Vehicle tumbling_vehicle(double tau = 0.0) {
  VehicleParams p = preset_params("hummingbird");
  const Matrix3d Q = Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Matrix3d J = Q * Vector3d(2.0e-3, 3.1e-3, 4.4e-3).asDiagonal() * Q.transpose();
  p.inertia = 0.5 * (J + J.transpose());
  for (auto& r : p.rotors) {
    r.min_speed = 0.0;
    r.motor_time_constant = tau;
  }
  return Vehicle(p);
}

RotorSpeedCommand zero_rotors(const Vehicle& v) {
  return {RotorVector::Zero(v.rotor_count())};
}

}  // namespace

TEST(Dynamics, TorqueFreeBodyConservesMomentumAndEnergy) {
  const Vehicle v = tumbling_vehicle();
  State s;
  s.omega_B = Vector3d(0.5, 2.0, -1.0);
  s.rotor_speeds = RotorVector::Zero(4);
  const Vector3d L0 = angular_momentum_W(v, s);
  const double E0 = rotational_kinetic_energy(v, s);
  const Integrator integrator(v, 1e-3);
  double worst_orthonormality = 0.0;
  for (int k = 0; k < 10000; ++k) {
    s = integrator.step(s, zero_rotors(v));
    worst_orthonormality = std::max(
        worst_orthonormality,
        (s.R_WB.transpose() * s.R_WB - Matrix3d::Identity()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT((angular_momentum_W(v, s) - L0).norm() / L0.norm(), 1e-9);
  EXPECT_LT(std::abs(rotational_kinetic_energy(v, s) - E0) / E0, 1e-9);
  EXPECT_LT(worst_orthonormality, 1e-12);
  // The body really tumbled (this is not a trivial rotation about a principal axis).
  EXPECT_GT(flatflight::math::rotation_angle(s.R_WB), 0.1);
}

TEST(Dynamics, ExactHoverStaysStill) {
  for (const auto& name : preset_names()) {
    const Vehicle v = preset(name);
    State s = hover_state(v, Vector3d(1, 2, 3));
    const Integrator integrator(v, 1e-3);
    const RotorSpeedCommand hold{s.rotor_speeds};
    for (int k = 0; k < 10000; ++k) s = integrator.step(s, hold);
    EXPECT_LT((s.position - Vector3d(1, 2, 3)).norm(), 1e-9) << name;
    EXPECT_LT(s.omega_B.norm(), 1e-12) << name;
  }
}

TEST(Dynamics, FreeFallAndConstantThrustMatchTheAnalyticSolution) {
  const Vehicle v = preset("crazyflie");
  State s;
  s.velocity = Vector3d(1.0, -0.5, 2.0);
  s.rotor_speeds = RotorVector::Zero(4);
  const Integrator integrator(v, 1e-3);
  for (int k = 0; k < 2000; ++k) s = integrator.step(s, zero_rotors(v));
  const double t = 2.0, g = v.gravity();
  EXPECT_LT((s.position - Vector3d(1.0 * t, -0.5 * t, 2.0 * t - 0.5 * g * t * t)).norm(), 1e-12);

  // Tilted by 0.3 rad about x with equal rotor speeds: constant acceleration R e3 T/m - g e3.
  State c;
  c.R_WB = Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix();
  c.rotor_speeds = RotorVector::Constant(4, 2000.0);
  const RotorSpeedCommand hold{c.rotor_speeds};
  const double T = 4 * 2.3e-8 * 2000.0 * 2000.0;
  const Vector3d a = c.R_WB.col(2) * T / v.mass() - Vector3d(0, 0, g);
  for (int k = 0; k < 1000; ++k) c = integrator.step(c, hold);
  EXPECT_LT((c.position - 0.5 * a * 1.0).norm(), 1e-12);
  EXPECT_LT((c.R_WB - Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix()).norm(), 1e-13);
}

TEST(Dynamics, LinearDragGivesTheExponentialApproachToTerminalVelocity) {
  VehicleParams p = preset_params("crazyflie");
  p.linear_drag = Vector3d(0.01, 0.01, 0.02);
  const Vehicle v(p);
  State s;
  s.rotor_speeds = RotorVector::Zero(4);
  const Integrator integrator(v, 1e-3);
  for (int k = 0; k < 1000; ++k) s = integrator.step(s, zero_rotors(v));
  // m v' = -m g - D v  =>  v(t) = -(m g / D) (1 - exp(-D t / m))
  const double m = v.mass(), D = 0.02, g = v.gravity(), t = 1.0;
  EXPECT_NEAR(s.velocity.z(), -(m * g / D) * (1.0 - std::exp(-D * t / m)), 1e-10);
}

TEST(Dynamics, MotorLagIsIntegratedExactlyAndStableAtAnyStep) {
  const Vehicle v = preset("crazyflie");  // tau = 0.072 s
  for (const double dt : {1e-4, 1e-2, 0.5}) {
    State s = hover_state(v, Vector3d(0, 0, 100));
    const double w0 = s.rotor_speeds[0];
    const RotorSpeedCommand cmd{RotorVector::Constant(4, 2200.0)};
    const Integrator integrator(v, dt);
    double t = 0.0;
    for (int k = 0; k < 5; ++k) {
      s = integrator.step(s, cmd);
      t += dt;
    }
    const double expected = 2200.0 + (w0 - 2200.0) * std::exp(-t / 0.072);
    EXPECT_NEAR(s.rotor_speeds[0], expected, 1e-9 * 2200.0) << "dt = " << dt;
  }
}

TEST(Dynamics, StableWithTheCrazyflieMotorLagAtOneHundredHertz) {
  // rotorpy diverges here with its explicit integration of the lag at 100 Hz; this step
  // stays bounded for a commanded oscillation between rotor-speed extremes.
  const Vehicle v = preset("crazyflie");
  State s = hover_state(v, Vector3d(0, 0, 0));
  const Integrator integrator(v, 0.01);
  for (int k = 0; k < 1000; ++k) {
    const RotorSpeedCommand cmd{RotorVector::Constant(4, k % 2 ? 2500.0 : 0.0)};
    s = integrator.step(s, cmd);
    ASSERT_TRUE(s.rotor_speeds.allFinite());
    ASSERT_LE(s.rotor_speeds.maxCoeff(), 2500.0);
    ASSERT_GE(s.rotor_speeds.minCoeff(), 0.0);
  }
}

TEST(Dynamics, ConvergesWithFourthOrder) {
  const Vehicle v = tumbling_vehicle(0.03);
  State s0 = hover_state(v);
  s0.omega_B = Vector3d(3.0, -2.0, 1.0);
  s0.velocity = Vector3d(1.0, 0.0, -1.0);
  RotorVector w = v.hover_rotor_speeds();
  w[0] *= 1.2;
  w[1] *= 0.9;
  const RotorSpeedCommand cmd{w};
  auto run = [&](double dt) {
    const Integrator integrator(v, dt);
    State s = s0;
    const int n = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 0; k < n; ++k) s = integrator.step(s, cmd);
    return s;
  };
  const State reference = run(1.0 / 6400.0);
  auto error = [&](double dt) {
    const State s = run(dt);
    return (s.position - reference.position).norm() + (s.R_WB - reference.R_WB).norm() +
           (s.omega_B - reference.omega_B).norm();
  };
  const double e1 = error(1.0 / 100.0), e2 = error(1.0 / 200.0), e3 = error(1.0 / 400.0);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GT(order12, 3.7) << e1 << " " << e2;
  EXPECT_LT(order12, 4.3);
  EXPECT_GT(order23, 3.7) << e2 << " " << e3;
  EXPECT_LT(order23, 4.3);
}

TEST(Dynamics, ImpulsesChangeVelocitiesByJOverM) {
  const Vehicle v = preset("crazyflie");
  State s = hover_state(v);
  apply_impulse(v, s, Vector3d(0.06, 0, 0), Vector3d(0, 0, 2.926e-5));
  EXPECT_NEAR(s.velocity.x(), 2.0, 1e-15);
  EXPECT_NEAR(s.omega_B.z(), 1.0, 1e-12);
}

TEST(Dynamics, DisturbanceForceAndTorqueEnterTheEquations) {
  const Vehicle v = preset("crazyflie");
  State s = hover_state(v);
  Disturbance d;
  d.force_W = Vector3d(0.03, 0, 0);   // 1 m/s^2
  d.torque_B = Vector3d(0, 0, 2.926e-5);  // 1 rad/s^2 about z
  const Integrator integrator(v, 1e-3);
  const RotorSpeedCommand hold{s.rotor_speeds};
  for (int k = 0; k < 1000; ++k) s = integrator.step(s, hold, d);
  EXPECT_NEAR(s.position.x(), 0.5, 1e-9);
  EXPECT_NEAR(s.omega_B.z(), 1.0, 1e-9);
}

TEST(Planar, MatchesTheThreeDimensionalModelInTheYzPlane) {
  const Vehicle v = preset("plus");
  const PlanarParams p{v.mass(), v.inertia()(0, 0), v.gravity()};
  // Rotors 2 (+y) and 4 (-y) differ: a pure roll moment; 1 and 3 equal: no pitch. Yaw
  // moment cancels when F1 + F3 = F2 + F4.
  const double F = v.hover_thrust() / 4, dF = 0.02 * F;
  RotorVector forces(4);
  forces << F, F + dF, F, F - dF;
  forces[0] += dF * 0.0;
  // Keep the yaw moment at zero: F1 + F3 = F2 + F4 holds already.
  const RotorSpeedCommand cmd{v.speeds_from_forces(forces)};
  State s3;
  s3.rotor_speeds = cmd.speeds;
  PlanarState s2;
  const Eigen::Vector4d wrench = v.wrench_from_forces(forces);
  const PlanarInput u{wrench[0], wrench[1]};
  const Integrator integrator(v, 1e-3);
  for (int k = 0; k < 500; ++k) {
    s3 = integrator.step(s3, cmd);
    s2 = planar_step_rk4(p, s2, u, 1e-3);
  }
  EXPECT_NEAR(s3.position.y(), s2.y, 1e-12);
  EXPECT_NEAR(s3.position.z(), s2.z, 1e-12);
  EXPECT_NEAR(flatflight::math::euler_zxy_from_rotation(s3.R_WB).roll, s2.phi, 1e-12);
  EXPECT_NEAR(s3.position.x(), 0.0, 1e-15);
  EXPECT_GT(std::abs(s2.phi), 0.1);
}

TEST(Dynamics, RotationStaysOnSo3AtAnyBodyRateStep) {
  // |omega| h = 2 and 3.5 rad per step: far beyond an accurate step, but R must remain a
  // rotation (RK4 alone amplifies the drift there).
  const Vehicle v = preset("crazyflie");
  const Integrator integrator(v, 1e-3);
  for (const double omega_h : {2.0, 3.5}) {
    State s = hover_state(v);
    s.omega_B = Vector3d(0.0, 0.0, omega_h / 1e-3);
    const RotorSpeedCommand hold{s.rotor_speeds};
    for (int k = 0; k < 1000; ++k) s = integrator.step(s, hold);
    ASSERT_TRUE(s.R_WB.allFinite());
    EXPECT_LT((s.R_WB.transpose() * s.R_WB - Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(s.R_WB.determinant(), 1.0, 1e-12);
  }
}

TEST(Dynamics, WithoutMotorLagASetPointActsFromTheStartOfTheStep) {
  // tau = 0: a held command must act over the whole step, so constant thrust from rest
  // gives exactly z = (T/m - g) t^2 / 2 whatever speeds the state carried before.
  VehicleParams p = preset_params("plus");
  const Vehicle v(p);
  State s;
  s.rotor_speeds = RotorVector::Zero(4);  // stale speeds from before the command
  const RotorSpeedCommand cmd{RotorVector::Constant(4, 600.0)};
  const double dt = 0.01;
  const Integrator integrator(v, dt);
  for (int k = 0; k < 100; ++k) s = integrator.step(s, cmd);
  const double a = 4 * v.rotor(0).thrust_coefficient * 600.0 * 600.0 / v.mass() - v.gravity();
  EXPECT_NEAR(s.position.z(), 0.5 * a * 1.0, 1e-12);
}

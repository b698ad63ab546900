// The basin inequalities against hand-computed cases on both sides of each bound, and the
// Lyapunov argument behind them checked along simulated trajectories.
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/basin.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}

TEST(Basin, PsiIsOneMinusCosineOfTheAngle) {
  for (double a : {0.0, 0.3, 1.0, 2.0, 3.14159}) {
    EXPECT_NEAR(attitude_error_function(rot_x(a), Matrix3d::Identity()), 1.0 - std::cos(a), 1e-15);
  }
}

TEST(Basin, JScaledGainsOnBothSidesOfTheBounds) {
  const Matrix3d J = Vector3d(2e-3, 3e-3, 4e-3).asDiagonal();
  GeometricGains g;  // J-scaled, K_R = (400, 400, 150): k_R = 150, lambda = 1
  // 60 degrees: Psi = 0.5, tracking bound 2 * 150 * 0.5 = 150, attitude bound 450.
  const Matrix3d R = rot_x(std::acos(0.5));
  const BasinMargins in =
      basin_margins(R, Matrix3d::Identity(), Vector3d(0, 0, std::sqrt(149.0)), J, g);
  EXPECT_NEAR(in.psi, 0.5, 1e-15);
  EXPECT_NEAR(in.tracking_rate_bound, 150.0, 1e-12);
  EXPECT_NEAR(in.tracking_rate_margin, 1.0, 1e-12);
  EXPECT_TRUE(in.tracking_guaranteed);
  EXPECT_NEAR(in.attitude_rate_bound, 450.0, 1e-12);
  EXPECT_TRUE(in.attitude_guaranteed);
  // Energy form: 1/2 * 149 / 150 + 0.5 = 0.99667 < 1.
  EXPECT_NEAR(in.tracking_energy_margin, 1.0 - (0.5 * 149.0 / 150.0 + 0.5), 1e-13);
  const BasinMargins out =
      basin_margins(R, Matrix3d::Identity(), Vector3d(0, 0, std::sqrt(151.0)), J, g);
  EXPECT_FALSE(out.tracking_guaranteed);
  EXPECT_NEAR(out.tracking_rate_margin, -1.0, 1e-12);
  EXPECT_TRUE(out.attitude_guaranteed);
  // 100 degrees: Psi = 1.17365 > 1, no tracking guarantee even at rest; attitude-only holds.
  const BasinMargins far =
      basin_margins(rot_x(100.0 * M_PI / 180.0), Matrix3d::Identity(), Vector3d::Zero(), J, g);
  EXPECT_FALSE(far.tracking_guaranteed);
  EXPECT_LT(far.tracking_angle_margin, 0.0);
  EXPECT_TRUE(far.attitude_guaranteed);
  EXPECT_NEAR(far.attitude_rate_bound, 300.0 * (1.0 + std::cos(100.0 * M_PI / 180.0)), 1e-10);
}

TEST(Basin, UnscaledGainsUseLambdaMinOfJ) {
  const Matrix3d J = Vector3d(2e-3, 3e-3, 4e-3).asDiagonal();
  GeometricGains g;
  g.scaling = AttitudeGainScaling::kUnscaled;
  g.attitude = Vector3d(1.0, 2.0, 3.0);  // k_R = 1 N m
  // Psi = 0 : bound (2 / 2e-3) * 1 * 1 = 1000 (rad/s)^2.
  const BasinMargins m =
      basin_margins(Matrix3d::Identity(), Matrix3d::Identity(), Vector3d(31.0, 0.0, 0.0), J, g);
  EXPECT_NEAR(m.lambda_min, 2e-3, 1e-15);
  EXPECT_NEAR(m.tracking_rate_bound, 1000.0, 1e-9);
  EXPECT_TRUE(m.tracking_guaranteed);  // 961 < 1000
  EXPECT_FALSE(basin_margins(Matrix3d::Identity(), Matrix3d::Identity(), Vector3d(32.0, 0, 0), J, g)
                   .tracking_guaranteed);
  EXPECT_NEAR(guaranteed_rate_at_zero_attitude_error(J, g), std::sqrt(1000.0), 1e-12);
  // Energy: 1/2 (2e-3 * 961 / 1) = 0.961.
  EXPECT_NEAR(m.tracking_energy_margin, 1.0 - 0.961, 1e-12);
  // About z the lecture's inequality admits 31 rad/s, the energy 1/2 * 4e-3 * 961 / 3 = 0.64.
  const BasinMargins z =
      basin_margins(Matrix3d::Identity(), Matrix3d::Identity(), Vector3d(0, 0, 31.0), J, g);
  EXPECT_NEAR(z.tracking_energy_margin, 1.0 - 0.5 * 4e-3 * 961.0 / 3.0, 1e-12);
}

TEST(Basin, RejectsBadGainsAndInertia) {
  GeometricGains g;
  g.attitude.x() = 0.0;
  EXPECT_THROW(basin_margins(Matrix3d::Identity(), Matrix3d::Identity(), Vector3d::Zero(),
                             Matrix3d::Identity(), g),
               InputError);
  Matrix3d J = Matrix3d::Identity();
  J(0, 1) = 0.5;
  EXPECT_THROW(basin_margins(Matrix3d::Identity(), Matrix3d::Identity(), Vector3d::Zero(), J,
                             GeometricGains{}),
               InputError);
}

// The Lyapunov function W = 1/2 e_w^T K_R^-1 J e_w + Psi (unscaled, diagonal gains) never
// grows along the attitude closed loop without saturation (rotors that cannot saturate).
// And: the lecture's lambda_min inequality is not sufficient for Psi < 2 for ever: a yaw
// spin inside it passes through 180 degrees (Psi = 2) because I_zz > lambda_min.
TEST(Basin, EnergyIsNonIncreasingAndTheSeedsAttitudeBoundIsNotSufficient) {
  model::VehicleParams p = model::preset_params("plus");
  for (auto& r : p.rotors) {
    r.max_speed = 1e5;
    r.min_speed = 0.0;
  }
  const model::Vehicle v(p);
  GeometricGains g;
  g.scaling = AttitudeGainScaling::kUnscaled;
  g.attitude = Vector3d::Constant(0.5);
  g.rate = Vector3d::Constant(0.001);  // light damping: the spin keeps its energy
  const AttitudeController ctl(v, g);
  Reference r = Reference::hover();
  r.has_attitude = true;
  r.thrust = 2.0 * v.hover_thrust();  // keeps every rotor well above zero thrust
  const Matrix3d& J = v.inertia();
  auto energy = [&](const model::State& s) {
    return 0.5 * s.omega_B.dot(J.diagonal().cwiseProduct(s.omega_B).cwiseQuotient(g.attitude)) +
           attitude_error_function(s.R_WB, r.attitude);
  };
  // Inside the lecture's attitude bound, with |w|^2 = 0.99 (2/lambda_min) k_R (2 - 0) about z.
  model::State s = model::hover_state(v);
  const double bound =
      basin_margins(s.R_WB, r.attitude, Vector3d::Zero(), J, g).attitude_rate_bound;
  s.omega_B = Vector3d(0.0, 0.0, std::sqrt(0.99 * bound));
  ASSERT_TRUE(basin_margins(s.R_WB, r.attitude, s.omega_B, J, g).attitude_guaranteed);
  ASSERT_LT(basin_margins(s.R_WB, r.attitude, s.omega_B, J, g).attitude_energy_margin, 0.0);
  const auto run = testing::fly(
      v, s, [&](double) { return r; },
      [&](double, const model::State& x, const Reference& ref) { return ctl.compute(x, ref); }, 3.0,
      2000.0, 5e-4);
  double max_psi = 0.0, w_prev = energy(run.front().state);
  for (const auto& smp : run) {
    const double w = energy(smp.state);
    EXPECT_LE(w, w_prev + 1e-3 * w_prev) << smp.t;  // discrete control: a small tolerance
    w_prev = std::min(w_prev, w);
    max_psi = std::max(max_psi, attitude_error_function(smp.state.R_WB, r.attitude));
  }
  EXPECT_GT(max_psi, 1.999);  // passed 180 degrees
  // The same spin inside the energy bound never gets there.
  s.omega_B = Vector3d(0.0, 0.0, std::sqrt(0.99 * 2.0 * 2.0 * g.attitude.z() / J(2, 2)));
  ASSERT_GT(basin_margins(s.R_WB, r.attitude, s.omega_B, J, g).attitude_energy_margin, 0.0);
  const auto safe = testing::fly(
      v, s, [&](double) { return r; },
      [&](double, const model::State& x, const Reference& ref) { return ctl.compute(x, ref); }, 3.0,
      2000.0, 5e-4);
  double safe_psi = 0.0;
  for (const auto& smp : safe)
    safe_psi = std::max(safe_psi, attitude_error_function(smp.state.R_WB, r.attitude));
  EXPECT_LT(safe_psi, 2.0);
}

}  // namespace
}  // namespace flatflight::control

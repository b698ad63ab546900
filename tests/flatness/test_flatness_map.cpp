// The 3D flatness map against finite differences, and forward/inverse round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "sinusoid_trajectory.hpp"

namespace flatflight::flatness {
namespace {

using testing::central_difference;
using testing::SinusoidTrajectory;
using Vec1 = Eigen::Matrix<double, 1, 1>;

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// Relative error against a scale: |a - b| / max(1, |b|).
double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(FlatnessMap, FiniteDifferencesOverRandomTrajectoriesWithYaw) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> time(0.0, 5.0);
  const double h = 2e-3;
  double worst[9] = {};
  for (int trial = 0; trial < 200; ++trial) {
    const SinusoidTrajectory traj = SinusoidTrajectory::random(gen);
    const auto state = [&](double t) { return flat_state(traj.at(t), vehicle); };
    const double t = time(gen);
    const FlatState s = state(t);
    // omega_hat = R^T R'.
    const Matrix3d R_dot =
        central_difference([&](double tt) -> Matrix3d { return state(tt).R_WB; }, t, h);
    const Matrix3d omega_hat = s.R_WB.transpose() * R_dot;
    const double e_omega = rel(math::vee(omega_hat), s.omega_B);
    // Skew-symmetry of R^T R' itself (an orthonormal R).
    const double e_skew = (omega_hat + omega_hat.transpose()).norm();
    const Vector3d dw =
        central_difference([&](double tt) -> Vector3d { return state(tt).omega_B; }, t, h);
    const Vector3d ddw =
        central_difference([&](double tt) -> Vector3d { return state(tt).omega_dot_B; }, t, h);
    const auto scalar = [&](auto member) {
      return central_difference([&](double tt) -> Vec1 { return Vec1(state(tt).*member); }, t,
                                h)(0);
    };
    const double du1 = scalar(&FlatState::thrust);
    const double ddu1 = scalar(&FlatState::thrust_rate);
    const double dddu1 = scalar(&FlatState::thrust_acceleration);
    // u2 = J omega' + omega x J omega with omega' from the finite difference.
    const Matrix3d& J = vehicle.inertia();
    const Vector3d u2_fd = J * dw + s.omega_B.cross(J * s.omega_B);
    const model::RotorVector dF = central_difference(
        [&](double tt) -> model::RotorVector { return state(tt).rotor_forces; }, t, h);
    const model::RotorVector dw_rotor = central_difference(
        [&](double tt) -> model::RotorVector { return state(tt).rotor_speeds; }, t, h);
    const double e[9] = {e_omega,
                         e_skew,
                         rel(dw, s.omega_dot_B),
                         rel(ddw, s.omega_ddot_B),
                         std::abs(du1 - s.thrust_rate) / std::max(1.0, std::abs(du1)),
                         std::abs(ddu1 - s.thrust_acceleration) / std::max(1.0, std::abs(ddu1)),
                         std::abs(dddu1 - s.thrust_jerk) / std::max(1.0, std::abs(dddu1)),
                         rel(u2_fd, s.moment_B) + rel(dF, s.rotor_force_rates),
                         s.negative_rotor_force ? 0.0 : rel(dw_rotor, s.rotor_speed_rates)};
    for (int k = 0; k < 9; ++k) worst[k] = std::max(worst[k], e[k]);
  }
  // Eighth-order differences with h = 2e-3 s on signals of frequency <= 3 rad/s leave
  // O(1e-12) truncation and O(1e-13 |f|) rounding.
  const char* names[9] = {"omega", "skew(R^T R')", "omega_dot", "omega_ddot", "u1'",
                          "u1''",  "u1'''",        "u2 and F'", "rotor w'"};
  for (int k = 0; k < 9; ++k) {
    std::printf("  worst relative error %-14s %.2e\n", names[k], worst[k]);
    EXPECT_LT(worst[k], 1e-9) << names[k];
  }
}

// The shortcut r ~ psi' (e3 . b3) that docs/math.md warns about is measurably wrong; the exact
// map is not.
TEST(FlatnessMap, YawRateIsNotTheSmallAngleShortcut) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  FlatOutput f;
  f.acceleration = Vector3d(4.0, -3.0, 1.0);
  f.jerk = Vector3d(10.0, 5.0, -2.0);
  f.yaw = 0.7;
  f.yaw_rate = 1.5;
  const FlatState s = flat_state(f, vehicle);
  const double shortcut = f.yaw_rate * s.R_WB(2, 2);
  EXPECT_GT(std::abs(s.omega_B.z() - shortcut), 1e-3);
  // Independent check through the Z-X-Y Euler-rate relation of docs/math.md:
  // r = s_theta phi' + c_phi c_theta psi', the Euler rates by finite differences.
  const auto euler_at = [&](double dt) {
    FlatOutput g = f;
    g.acceleration = f.acceleration + dt * f.jerk;
    g.yaw = f.yaw + dt * f.yaw_rate;
    return flat_state(g, vehicle).euler;
  };
  const double h = 1e-6;
  const math::EulerZXY e = s.euler, ep = euler_at(h), em = euler_at(-h);
  const Vector3d rates((ep.roll - em.roll) / (2 * h), (ep.pitch - em.pitch) / (2 * h),
                       (ep.yaw - em.yaw) / (2 * h));
  const Vector3d omega = math::euler_zxy_rates_to_body_rates(e) * rates;
  EXPECT_NEAR((omega - s.omega_B).norm(), 0.0, 1e-6);
}

TEST(FlatnessMap, ForwardThenInverseIsTheIdentity) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int used = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    FlatOutput f;
    f.time = trial;
    f.position = 10.0 * Vector3d(u(gen), u(gen), u(gen));
    f.velocity = 5.0 * Vector3d(u(gen), u(gen), u(gen));
    f.acceleration = 15.0 * Vector3d(u(gen), u(gen), u(gen));
    f.jerk = 50.0 * Vector3d(u(gen), u(gen), u(gen));
    f.snap = 300.0 * Vector3d(u(gen), u(gen), u(gen));
    f.yaw = std::numbers::pi * u(gen);
    f.yaw_rate = 3.0 * u(gen);
    f.yaw_acceleration = 10.0 * u(gen);
    FlatState s;
    if (flat_state(f, vehicle, s) != Singularity::kNone) continue;
    // Well away from the singular sets, where 1e-9 is a fair demand on doubles.
    const Vector3d b3 = s.R_WB.col(2);
    const Vector3d c(std::cos(f.yaw), std::sin(f.yaw), 0.0);
    if ((f.acceleration + Vector3d(0, 0, 9.81)).norm() < 1.0 || b3.cross(c).norm() < 0.1 ||
        std::abs(b3.z()) < 0.1)
      continue;
    ++used;
    const FlatOutput g = flat_output_from_state(state_and_inputs(s), vehicle);
    const double e =
        std::max({rel(g.position, f.position), rel(g.velocity, f.velocity),
                  rel(g.acceleration, f.acceleration), rel(g.jerk, f.jerk), rel(g.snap, f.snap),
                  std::abs(wrap_angle(g.yaw - f.yaw)), std::abs(g.yaw_rate - f.yaw_rate) / 3.0,
                  std::abs(g.yaw_acceleration - f.yaw_acceleration) / 10.0});
    worst = std::max(worst, e);
  }
  std::printf("  forward then inverse: %d samples, worst %.2e\n", used, worst);
  EXPECT_GT(used, 2000);
  EXPECT_LT(worst, 1e-9);
}

TEST(FlatnessMap, InverseThenForwardIsTheIdentity) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  std::mt19937_64 gen(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int used = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    StateAndInputs x;
    x.position = Vector3d(u(gen), u(gen), u(gen));
    x.velocity = Vector3d(u(gen), u(gen), u(gen));
    x.R_WB = math::random_rotation(gen);
    if (std::abs(x.R_WB(2, 2)) < 0.1) continue;
    x.omega_B = 5.0 * Vector3d(u(gen), u(gen), u(gen));
    x.thrust = 2.0 + 8.0 * (u(gen) + 1.0);
    x.thrust_rate = 20.0 * u(gen);
    x.thrust_acceleration = 100.0 * u(gen);
    x.moment_B = 0.1 * Vector3d(u(gen), u(gen), u(gen));
    FlatOutput f;
    ASSERT_EQ(flat_output_from_state(x, vehicle, f), Singularity::kNone);
    FlatState s;
    if (flat_state(f, vehicle, s) != Singularity::kNone) continue;
    const Vector3d c(std::cos(f.yaw), std::sin(f.yaw), 0.0);
    if (s.R_WB.col(2).cross(c).norm() < 0.1) continue;
    ++used;
    const double e = std::max(
        {rel(s.R_WB, x.R_WB), rel(s.omega_B, x.omega_B), std::abs(s.thrust - x.thrust) / x.thrust,
         std::abs(s.thrust_rate - x.thrust_rate) / std::max(1.0, std::abs(x.thrust_rate)),
         std::abs(s.thrust_acceleration - x.thrust_acceleration) /
             std::max(1.0, std::abs(x.thrust_acceleration)),
         rel(s.moment_B, x.moment_B)});
    worst = std::max(worst, e);
  }
  std::printf("  inverse then forward: %d samples, worst %.2e\n", used, worst);
  EXPECT_GT(used, 2000);
  EXPECT_LT(worst, 1e-9);
}

// Two independent derivations: the generic jet code of flat_state and the closed-form
// body-frame relations of flat_inputs.
TEST(FlatnessMap, LeanMapAgreesWithTheFullMap) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  std::mt19937_64 gen(13);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SinusoidTrajectory traj = SinusoidTrajectory::random(gen, 1.0, 4.0, 3.0);
    const FlatOutput f = traj.at(1.0);
    FlatState s;
    FlatInputs in;
    ASSERT_EQ(flat_state(f, vehicle, s), Singularity::kNone);
    ASSERT_EQ(flat_inputs(f, vehicle, in), Singularity::kNone);
    worst =
        std::max({worst, rel(in.R_WB, s.R_WB), rel(in.omega_B, s.omega_B),
                  rel(in.omega_dot_B, s.omega_dot_B), std::abs(in.thrust - s.thrust) / s.thrust,
                  std::abs(in.thrust_rate - s.thrust_rate) / std::max(1.0, std::abs(s.thrust_rate)),
                  std::abs(in.thrust_acceleration - s.thrust_acceleration) /
                      std::max(1.0, std::abs(s.thrust_acceleration)),
                  rel(in.moment_B, s.moment_B), rel(in.rotor_forces, s.rotor_forces)});
  }
  std::printf("  lean vs full map: worst %.2e\n", worst);
  EXPECT_LT(worst, 1e-11);
}

TEST(FlatnessMap, HoverGivesHoverRotorSpeeds) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  FlatOutput f;
  f.yaw = 0.3;
  const FlatState s = flat_state(f, vehicle);
  EXPECT_NEAR(s.thrust, vehicle.hover_thrust(), 1e-12);
  EXPECT_NEAR((s.rotor_speeds - vehicle.hover_rotor_speeds()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.euler.yaw, 0.3, 1e-15);
  EXPECT_NEAR(s.omega_B.norm() + s.moment_B.norm(), 0.0, 1e-15);
}

TEST(FlatnessMap, SingularPointsAreReportedWithTheirTime) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  FlatOutput free_fall;
  free_fall.time = 1.25;
  free_fall.acceleration = Vector3d(0.0, 0.0, -vehicle.gravity());
  free_fall.jerk = Vector3d(1.0, 2.0, 3.0);
  FlatState s;
  EXPECT_EQ(flat_state(free_fall, vehicle, s), Singularity::kFreeFall);
  try {
    (void)flat_state(free_fall, vehicle);
    FAIL() << "no exception";
  } catch (const SingularityError& e) {
    EXPECT_EQ(e.kind(), Singularity::kFreeFall);
    EXPECT_EQ(e.time(), 1.25);
    EXPECT_NE(std::string(e.what()).find("1.25"), std::string::npos);
  }
  // Thrust along the heading: b3 = [cos psi, sin psi, 0].
  FlatOutput parallel;
  parallel.time = 2.5;
  parallel.yaw = 0.4;
  parallel.acceleration =
      7.0 * Vector3d(std::cos(0.4), std::sin(0.4), 0.0) - Vector3d(0.0, 0.0, vehicle.gravity());
  EXPECT_EQ(flat_state(parallel, vehicle, s), Singularity::kThrustParallelToHeading);
  // Near (not at) the singular points everything is finite.
  FlatOutput near = parallel;
  near.acceleration.z() += 1e-6;
  near.jerk = Vector3d(1.0, 1.0, 1.0);
  ASSERT_EQ(flat_state(near, vehicle, s), Singularity::kNone);
  EXPECT_TRUE(s.omega_B.allFinite() && s.rotor_forces.allFinite() && s.R_WB.allFinite());
  // The inverse map at a horizontal thrust axis.
  StateAndInputs x;
  x.R_WB = math::rotation_from_euler_zxy({std::numbers::pi / 2, 0.0, 0.0});
  x.thrust = 5.0;
  FlatOutput f;
  EXPECT_EQ(flat_output_from_state(x, vehicle, f), Singularity::kYawUnobservable);
}

}  // namespace
}  // namespace flatflight::flatness

// The planar (y-z) flatness map: finite differences, round trips both ways, and agreement
// with the model's planar dynamics and with the 3D map restricted to the plane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/planar.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"
#include "sinusoid_trajectory.hpp"

namespace flatflight::flatness {
namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;

model::PlanarParams hummingbird_planar() {
  const model::Vehicle v = model::preset("hummingbird");
  return {v.mass(), v.inertia()(0, 0), v.gravity()};
}

PlanarFlatOutput planar_at(const testing::SinusoidTrajectory& s, double t) {
  PlanarFlatOutput f;
  f.time = t;
  Vector2d* const v[5] = {&f.position, &f.velocity, &f.acceleration, &f.jerk, &f.snap};
  for (int n = 0; n < 5; ++n) *v[n] = Vector2d(s.derivative(1, n, t), s.derivative(2, n, t));
  return f;
}

TEST(PlanarFlatness, FiniteDifferencesAndTheModelsDynamics) {
  const model::PlanarParams params = hummingbird_planar();
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<double> time(0.0, 5.0);
  const double h = 2e-3;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto traj = testing::SinusoidTrajectory::random(gen, 0.5, 3.0);
    const auto state = [&](double t) { return planar_flat_state(planar_at(traj, t), params); };
    const double t = time(gen);
    const PlanarFlatState s = state(t);
    const auto d = [&](auto get) {
      return testing::central_difference([&](double tt) { return Vec1(get(state(tt))); }, t, h)(0);
    };
    const double dphi = d([](const PlanarFlatState& x) { return x.state.phi; });
    const double ddphi = d([](const PlanarFlatState& x) { return x.state.phi_dot; });
    const double du1 = d([](const PlanarFlatState& x) { return x.u1; });
    const double ddu1 = d([](const PlanarFlatState& x) { return x.u1_dot; });
    // The model's equations of motion at the flat state give back the flat acceleration and
    // phi'' = u2 / Ixx.
    const model::PlanarState rate = model::planar_derivative(params, s.state, s.input());
    const PlanarFlatOutput f = planar_at(traj, t);
    worst = std::max({worst, std::abs(dphi - s.state.phi_dot), std::abs(ddphi - s.phi_ddot) / 10.0,
                      std::abs(du1 - s.u1_dot) / 10.0, std::abs(ddu1 - s.u1_ddot) / 100.0,
                      std::abs(rate.y_dot - f.acceleration.x()),
                      std::abs(rate.z_dot - f.acceleration.y()),
                      std::abs(rate.phi_dot - s.phi_ddot) / 10.0});
  }
  std::printf("  planar: worst scaled error %.2e\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(PlanarFlatness, RoundTripsBothWays) {
  const model::PlanarParams params = hummingbird_planar();
  std::mt19937_64 gen(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double forward_inverse = 0.0, inverse_forward = 0.0;
  for (int trial = 0; trial < 5000; ++trial) {
    PlanarFlatOutput f;
    f.position = Vector2d(u(gen), u(gen));
    f.velocity = 3.0 * Vector2d(u(gen), u(gen));
    f.acceleration = 15.0 * Vector2d(u(gen), u(gen));
    f.jerk = 50.0 * Vector2d(u(gen), u(gen));
    f.snap = 300.0 * Vector2d(u(gen), u(gen));
    if ((f.acceleration + Vector2d(0, params.gravity)).norm() < 1.0) continue;
    const PlanarFlatOutput g = planar_flat_output(planar_flat_state(f, params), params);
    forward_inverse =
        std::max({forward_inverse, (g.position - f.position).norm(),
                  (g.velocity - f.velocity).norm(), (g.acceleration - f.acceleration).norm() / 15.0,
                  (g.jerk - f.jerk).norm() / 50.0, (g.snap - f.snap).norm() / 300.0});
    PlanarFlatState x;
    x.state = {u(gen), u(gen), 3.0 * u(gen), u(gen), u(gen), 5.0 * u(gen)};
    x.u1 = 3.0 + 5.0 * (1.0 + u(gen));
    x.u1_dot = 20.0 * u(gen);
    x.u1_ddot = 100.0 * u(gen);
    x.u2 = 0.1 * u(gen);
    x.phi_ddot = x.u2 / params.inertia_xx;
    const PlanarFlatState y = planar_flat_state(planar_flat_output(x, params), params);
    inverse_forward = std::max(
        {inverse_forward, std::abs(std::remainder(y.state.phi - x.state.phi, 2 * std::numbers::pi)),
         std::abs(y.state.phi_dot - x.state.phi_dot) / 5.0, std::abs(y.u1 - x.u1) / x.u1,
         std::abs(y.u1_dot - x.u1_dot) / 20.0, std::abs(y.u1_ddot - x.u1_ddot) / 100.0,
         std::abs(y.u2 - x.u2) / 0.1, std::abs(y.state.y_dot - x.state.y_dot)});
  }
  std::printf("  planar round trips: %.2e (forward, inverse), %.2e (inverse, forward)\n",
              forward_inverse, inverse_forward);
  EXPECT_LT(forward_inverse, 1e-9);
  EXPECT_LT(inverse_forward, 1e-9);
}

// The planar map is the 3D map in the y-z plane with yaw 0: R = Rx(phi), omega = (phi', 0, 0),
// u2 = (Ixx phi'', 0, 0).
TEST(PlanarFlatness, MatchesTheThreeDimensionalMapInThePlane) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  const model::PlanarParams params = hummingbird_planar();
  std::mt19937_64 gen(23);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto traj = testing::SinusoidTrajectory::random(gen, 0.5, 3.0);
    const PlanarFlatOutput p = planar_at(traj, 1.0);
    FlatOutput f;
    f.position = Vector3d(0.0, p.position.x(), p.position.y());
    f.velocity = Vector3d(0.0, p.velocity.x(), p.velocity.y());
    f.acceleration = Vector3d(0.0, p.acceleration.x(), p.acceleration.y());
    f.jerk = Vector3d(0.0, p.jerk.x(), p.jerk.y());
    f.snap = Vector3d(0.0, p.snap.x(), p.snap.y());
    const FlatState s3 = flat_state(f, vehicle);
    const PlanarFlatState s2 = planar_flat_state(p, params);
    worst = std::max(
        {worst, std::abs(s3.euler.roll - s2.state.phi), std::abs(s3.omega_B.x() - s2.state.phi_dot),
         std::abs(s3.omega_dot_B.x() - s2.phi_ddot) / 10.0, std::abs(s3.thrust - s2.u1),
         std::abs(s3.thrust_rate - s2.u1_dot), std::abs(s3.thrust_acceleration - s2.u1_ddot),
         std::abs(s3.moment_B.x() - s2.u2),
         s3.omega_B.tail<2>().norm() + s3.moment_B.tail<2>().norm()});
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(PlanarFlatness, FreeFallIsSingular) {
  const model::PlanarParams params = hummingbird_planar();
  PlanarFlatOutput f;
  f.time = 0.75;
  f.acceleration = Vector2d(0.0, -params.gravity);
  PlanarFlatState s;
  EXPECT_EQ(planar_flat_state(f, params, s), Singularity::kFreeFall);
  EXPECT_THROW((void)planar_flat_state(f, params), SingularityError);
}

}  // namespace
}  // namespace flatflight::flatness

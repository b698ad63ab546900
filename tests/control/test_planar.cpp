// The planar controllers (control/planar.hpp) in closed loop with the planar model: on a
// flatness reference the geometric law reproduces the flat state (error of the zero-order hold,
// falling linearly with the step), its feed-forward is what makes it so, and from an offset it
// converges at the rate of its linearisation's slowest eigenvalue.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "flatflight/control/planar.hpp"
#include "flatflight/flatness/planar.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"

namespace flatflight::control {
namespace {

using Eigen::Vector2d;

model::PlanarVehicle vehicle() {
  return model::planar_vehicle(model::preset_params("hummingbird"));
}

// y = 1.5 + A sin(w t), z = 1.5 + B sin(2 w t): |y''| up to A w^2 = 13.5 m/s^2 while z'' + g
// falls to 2.6 m/s^2: rolls past 70 degrees.
PlanarReference figure(double t) {
  const double A = 1.5, B = 0.2, w = 3.0;
  PlanarReference r;
  r.flat.time = t;
  Vector2d* d[5] = {&r.flat.position, &r.flat.velocity, &r.flat.acceleration, &r.flat.jerk,
                    &r.flat.snap};
  for (int n = 0; n < 5; ++n) {
    // d^n/dt^n sin(k t) = k^n sin(k t + n pi/2).
    const double sy = std::pow(w, n) * std::sin(w * t + n * std::numbers::pi / 2);
    const double sz = std::pow(2 * w, n) * std::sin(2 * w * t + n * std::numbers::pi / 2);
    *d[n] = Vector2d(A * sy, B * sz);
  }
  r.flat.position.y() += 1.5;
  return r;
}

struct Tracking {
  double max_position_error = 0.0, max_phi_error = 0.0, max_rate_error = 0.0, max_roll = 0.0;
};

// The closed loop from the reference's flat state at t = 0, for 4 s: held, the controller at
// every step with its input held over it (planar_step_rk4); continuous, the controller inside
// the derivative at every RK4 stage (the closed loop's ODE integrated to fourth order).
template <class Controller>
Tracking fly(const Controller& c, double dt, bool continuous = false) {
  const model::PlanarParams& p = vehicle().params;
  model::PlanarState s = flatness::planar_flat_state(figure(0.0).flat, p).state;
  Tracking out;
  for (long k = 0; k <= std::lround(4.0 / dt); ++k) {
    const double t = static_cast<double>(k) * dt;
    const PlanarReference r = figure(t);
    const flatness::PlanarFlatState f = flatness::planar_flat_state(r.flat, p);
    out.max_position_error =
        std::max(out.max_position_error, std::hypot(s.y - f.state.y, s.z - f.state.z));
    out.max_phi_error =
        std::max(out.max_phi_error, std::abs(math::wrap_angle(s.phi - f.state.phi)));
    out.max_rate_error = std::max(out.max_rate_error, std::abs(s.phi_dot - f.state.phi_dot));
    out.max_roll = std::max(out.max_roll, std::abs(s.phi));
    if (!continuous) {
      s = model::planar_step_rk4(p, s, c.compute(s, r), dt);
      continue;
    }
    auto rhs = [&](const model::PlanarState& x, double tx) {
      return model::planar_derivative(p, x, c.compute(x, figure(tx)));
    };
    auto add = [](const model::PlanarState& x, const model::PlanarState& d, double h) {
      return model::PlanarState{x.y + h * d.y,         x.z + h * d.z,
                                x.phi + h * d.phi,     x.y_dot + h * d.y_dot,
                                x.z_dot + h * d.z_dot, x.phi_dot + h * d.phi_dot};
    };
    const model::PlanarState k1 = rhs(s, t), k2 = rhs(add(s, k1, dt / 2), t + dt / 2),
                             k3 = rhs(add(s, k2, dt / 2), t + dt / 2),
                             k4 = rhs(add(s, k3, dt), t + dt);
    s = add(add(add(add(s, k1, dt / 6), k2, dt / 3), k3, dt / 3), k4, dt / 6);
  }
  return out;
}

TEST(PlanarGeometric, OnTheReferenceItCommandsTheFlatInput) {
  const model::PlanarVehicle v = vehicle();
  const PlanarGeometricController c(v, {}, {true, false});
  for (double t = 0.0; t < 2.0; t += 0.137) {
    const PlanarReference r = figure(t);
    const flatness::PlanarFlatState f = flatness::planar_flat_state(r.flat, v.params);
    const model::PlanarInput u = c.compute(f.state, r);
    EXPECT_NEAR(u.u1, f.u1, 1e-12 * f.u1);
    EXPECT_NEAR(u.u2, f.u2, 1e-12 * (1.0 + std::abs(f.u2)));
  }
}

TEST(PlanarGeometric, TracksAFlatnessReferenceToTheIntegrationError) {
  const model::PlanarVehicle v = vehicle();
  const PlanarGeometricController with(v, {}, {true, false});
  const PlanarGeometricController without(v, {}, {false, false});
  const PlanarHoverController hover(v);
  const Tracking c1 = fly(with, 2e-3, true), c2 = fly(with, 1e-3, true);
  const Tracking h1 = fly(with, 1e-3), h2 = fly(with, 5e-4);
  const Tracking no_ff = fly(without, 5e-4), lin = fly(hover, 5e-4);
  std::printf(
      "position error: continuous %.3g m (dt 2e-3), %.3g m (1e-3); held %.3g m "
      "(1e-3), %.3g m (5e-4); no feed-forward %.3g m; hover law %.3g m; roll %.1f deg\n",
      c1.max_position_error, c2.max_position_error, h1.max_position_error, h2.max_position_error,
      no_ff.max_position_error, lin.max_position_error, c2.max_roll * 180 / std::numbers::pi);
  EXPECT_GT(c2.max_roll, 70.0 * std::numbers::pi / 180.0);
  // The state is the flat state along the way, to the integrator's error (fourth order:
  // about 16 times smaller when the step halves) ...
  EXPECT_LT(c2.max_position_error, 1e-8);
  EXPECT_LT(c2.max_phi_error, 1e-7);
  EXPECT_LT(c2.max_rate_error, 1e-6);
  EXPECT_GT(c1.max_position_error / c2.max_position_error, 10.0);
  // ... and, the input held over each step, to the hold's (first order).
  EXPECT_NEAR(h1.max_position_error / h2.max_position_error, 2.0, 0.3);
  // Without the phi'_T, phi''_T terms the error is that of a lagging attitude loop.
  EXPECT_GT(no_ff.max_position_error, 100.0 * h2.max_position_error);
  EXPECT_GT(no_ff.max_position_error, 1e5 * c2.max_position_error);
  // The small-angle law loses the reference.
  EXPECT_GT(lin.max_position_error, 10.0 * no_ff.max_position_error);
}

// From 0.5 m and 20 degrees off a hover point: convergence, and the decay rate of the error
// against the slowest eigenvalue of the law linearised about hover,
//   y'' = -g phi,  phi'' = -K_R (phi - (K_p y + K_v y') / g) - K_w phi'.
TEST(PlanarGeometric, ConvergesAtTheLinearisedRate) {
  const model::PlanarVehicle v = vehicle();
  const PlanarGains g;
  const PlanarGeometricController c(v, g);
  const double grav = v.params.gravity;
  Eigen::Matrix4d A;
  A << 0, 1, 0, 0, 0, 0, -grav, 0, 0, 0, 0, 1, g.attitude * g.position.x() / grav,
      g.attitude * g.velocity.x() / grav, -g.attitude, -g.rate;
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(A);
  std::complex<double> slow = eig.eigenvalues()[0];
  for (int i = 1; i < 4; ++i)
    if (eig.eigenvalues()[i].real() > slow.real()) slow = eig.eigenvalues()[i];
  const double sigma = slow.real(), omega = std::abs(slow.imag());
  ASSERT_LT(sigma, 0.0);
  ASSERT_GT(omega, 0.0);

  model::PlanarState s;
  s.y = 0.5;
  s.z = 1.2;
  s.phi = 0.35;
  const PlanarReference r = PlanarReference::hover(0.0, 1.0);
  const double dt = 5e-4;
  // For one complex mode y = a e^(sigma t) cos(omega t + c): sqrt(y^2 + ((y' - sigma y) /
  // omega)^2) = |a| e^(sigma t) exactly.
  auto amplitude = [&](const model::PlanarState& x) {
    return std::hypot(x.y, (x.y_dot - sigma * x.y) / omega);
  };
  double q2 = 0.0, q4 = 0.0;
  for (long k = 0; k <= std::lround(6.0 / dt); ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k == std::lround(2.0 / dt)) q2 = amplitude(s);
    if (k == std::lround(4.0 / dt)) q4 = amplitude(s);
    s = model::planar_step_rk4(v.params, s, c.compute(s, r), dt);
    (void)t;
  }
  const double measured = std::log(q4 / q2) / 2.0;
  std::printf("decay rate %.4f 1/s, linearisation %.4f 1/s\n", measured, sigma);
  EXPECT_NEAR(measured, sigma, 0.02 * std::abs(sigma));
  EXPECT_LT(std::hypot(s.y, s.z - 1.0), 1e-5);
  EXPECT_LT(std::abs(s.phi), 1e-5);
}

TEST(PlanarGeometric, WrapsTheAttitudeError) {
  const model::PlanarVehicle v = vehicle();
  const PlanarGeometricController c(v, {}, {true, false});
  model::PlanarState s;
  s.phi = 2.0 * std::numbers::pi + 0.1;  // one turn and 0.1 rad
  const PlanarGeometricOutput o = c.evaluate(s, PlanarReference::hover(0.0, 0.0));
  EXPECT_NEAR(o.attitude_error, 0.1, 1e-12);
  EXPECT_NEAR(math::wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-15);
}

// Attitude priority: at full thrust the moment still fits.
TEST(PlanarGeometric, AttitudePriorityLeavesRoomForTheMoment) {
  const model::PlanarVehicle v = vehicle();
  const PlanarGeometricController c(v);
  model::PlanarState s;
  s.phi = 0.5;
  PlanarReference r = PlanarReference::hover(0.0, 0.0);
  r.flat.acceleration = Vector2d(0.0, 40.0);  // far beyond the rotors
  const model::PlanarInput u = c.compute(s, r);
  const model::PlanarMix m = model::planar_mix(v, u);
  EXPECT_NEAR(m.achieved.u2, u.u2, 1e-12);
  EXPECT_NEAR(m.forces.maxCoeff(), v.force_max(), 1e-12);
}

}  // namespace
}  // namespace flatflight::control

// The planar vehicle (model/planar.hpp) against the 3D model restricted to the y-z plane, and
// its mixer against a brute-force search over the rotors' force box.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "flatflight/error.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"

namespace flatflight::model {
namespace {

struct Pair {
  PlanarVehicleState planar;
  State full;
};

// The crazyflie's X layout: the two rotors on +y (r1, r4) at one speed and the two on -y at
// another give thrust and a pure roll moment (their pitch and yaw moments cancel pairwise).
// Time-varying set-points, held over 2 ms control periods, with the preset's 72 ms motor lag,
// over 4 s. Returns the largest difference of y, z, phi (and their rates) over the run.
double largest_difference(const Vehicle& v3, const PlanarVehicle& v2, double dt) {
  Pair s;
  s.planar = planar_hover_state(v2, 0.3, 1.0);
  s.planar.body.phi = 0.2;
  s.planar.body.phi_dot = -0.5;
  s.planar.body.y_dot = 0.7;
  s.full = hover_state(v3, Vector3d(0.0, 0.3, 1.0));
  s.full.R_WB = Eigen::AngleAxisd(0.2, Vector3d::UnitX()).toRotationMatrix();
  s.full.omega_B = Vector3d(-0.5, 0.0, 0.0);
  s.full.velocity = Vector3d(0.0, 0.7, 0.0);
  const Integrator integrator(v3, dt);
  const double w_h = s.planar.rotor_speeds[0];
  const long per_control = std::lround(2e-3 / dt);
  double worst = 0.0;
  Eigen::Vector2d w_cmd;
  RotorSpeedCommand cmd;
  cmd.speeds.resize(4);
  for (long k = 0; k < std::lround(4.0 / dt); ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k % per_control == 0) {
      w_cmd = Eigen::Vector2d(w_h * (1.0 + 0.1 * std::sin(3.0 * t) + 0.01 * std::sin(5.0 * t)),
                              w_h * (1.0 + 0.1 * std::sin(3.0 * t) - 0.01 * std::cos(4.0 * t)));
      for (int r = 0; r < 4; ++r)
        cmd.speeds[r] = v3.rotor(r).position_B.y() > 0 ? w_cmd[0] : w_cmd[1];
    }
    s.planar = planar_vehicle_step(v2, s.planar, w_cmd, dt);
    s.full = integrator.step(s.full, cmd);
    const PlanarState& p = s.planar.body;
    const double phi = std::atan2(s.full.R_WB(2, 1), s.full.R_WB(1, 1));
    for (const double d : {p.y - s.full.position.y(), p.z - s.full.position.z(), p.phi - phi,
                           p.y_dot - s.full.velocity.y(), p.z_dot - s.full.velocity.z(),
                           p.phi_dot - s.full.omega_B.x()}) {
      worst = std::max(worst, std::abs(d));
    }
    // Nothing leaves the plane.
    EXPECT_LT(
        std::abs(s.full.position.x()) + std::abs(s.full.omega_B.y()) + std::abs(s.full.omega_B.z()),
        1e-12);
  }
  EXPECT_GT(std::abs(s.planar.body.phi - 0.2) + std::abs(s.planar.body.y - 0.3), 0.5)
      << "the run should move";
  return worst;
}

TEST(PlanarVehicle, EqualsTheThreeDimensionalModelInThePlane) {
  VehicleParams p = preset_params("crazyflie");
  const Vehicle v3(p);
  const PlanarVehicle v2 = planar_vehicle(p);
  const double coarse = largest_difference(v3, v2, 5e-4);
  const double fine = largest_difference(v3, v2, 2.5e-4);
  // Two discretisations of one system (phi against R carried as a matrix): in the plane
  // RK4's stages agree, so they differ by rounding only (measured 2.5e-12 and 1.8e-12: not
  // falling with the step).
  EXPECT_LT(coarse, 1e-11);
  EXPECT_LT(fine, 1e-11);
  std::printf("planar vs 3D over 4 s: %.3g (dt 5e-4), %.3g (dt 2.5e-4)\n", coarse, fine);
}

TEST(PlanarVehicle, DerivedFromThePresetsLimits) {
  for (const char* name : {"crazyflie", "hummingbird"}) {
    SCOPED_TRACE(name);
    const Vehicle v3 = preset(name);
    const PlanarVehicle v2 = planar_vehicle(v3.params());
    EXPECT_EQ(v2.params.mass, v3.mass());
    EXPECT_EQ(v2.params.inertia_xx, v3.inertia()(0, 0));
    // The total thrust range is the 3D one.
    EXPECT_NEAR(2.0 * v2.force_max(), v3.force_max().sum(), 1e-12);
    EXPECT_NEAR(2.0 * v2.force_min(), v3.force_min().sum(), 1e-12);
    // The largest roll moment (all thrust on one side) is the 3D mixer's.
    const double roll_3d = v3.allocation().row(1).cwiseMax(0.0).dot(v3.force_max()) +
                           v3.allocation().row(1).cwiseMin(0.0).dot(v3.force_min());
    EXPECT_NEAR(v2.arm_length * (v2.force_max() - v2.force_min()), roll_3d, 1e-12 * roll_3d);
    EXPECT_EQ(v2.rotor.motor_time_constant, v3.rotor(0).motor_time_constant);
  }
  VehicleParams odd = preset_params("crazyflie");
  odd.rotors[2].max_speed *= 1.1;
  EXPECT_THROW(planar_vehicle(odd), InputError);
}

// The mixer against an independent search: the best (u1 first, then |u2|) achievable input
// on a fine grid of the request's direction.
TEST(PlanarVehicle, MixerClampsAtTheLimits) {
  const PlanarVehicle v = planar_vehicle(preset_params("hummingbird"));
  const double lo = v.force_min(), hi = v.force_max(), L = v.arm_length;
  // Inside: exact, not saturated.
  const PlanarInput inside{v.params.mass * v.params.gravity, 0.05};
  const PlanarMix a = planar_mix(v, inside);
  EXPECT_FALSE(a.saturated);
  EXPECT_NEAR(a.achieved.u1, inside.u1, 1e-12);
  EXPECT_NEAR(a.achieved.u2, inside.u2, 1e-12);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> draw_u1(-2.0, 4.0 * hi),
      draw_u2(-3.0 * L * hi, 3.0 * L * hi);
  for (int trial = 0; trial < 2000; ++trial) {
    const PlanarInput r{draw_u1(gen), draw_u2(gen)};
    const PlanarMix m = planar_mix(v, r);
    ASSERT_GE(m.forces.minCoeff(), lo - 1e-12);
    ASSERT_LE(m.forces.maxCoeff(), hi + 1e-12);
    // Thrust first: the closest producible collective thrust.
    const double u1_best = std::clamp(r.u1, 2.0 * lo, 2.0 * hi);
    ASSERT_NEAR(m.achieved.u1, u1_best, 1e-9);
    // Then the largest fraction of u2 at that thrust, found by bisection on the box.
    double s_lo = 0.0, s_hi = 1.0;
    auto fits = [&](double s) {
      const double d = 0.5 * s * r.u2 / L;
      return 0.5 * u1_best + std::abs(d) <= hi + 1e-12 && 0.5 * u1_best - std::abs(d) >= lo - 1e-12;
    };
    if (fits(1.0)) {
      s_lo = 1.0;
    } else {
      for (int it = 0; it < 60; ++it)
        (fits(0.5 * (s_lo + s_hi)) ? s_lo : s_hi) = 0.5 * (s_lo + s_hi);
    }
    ASSERT_NEAR(m.achieved.u2, s_lo * r.u2, 1e-9 * (1.0 + std::abs(r.u2)));
    ASSERT_EQ(m.saturated, u1_best != r.u1 || s_lo < 1.0 - 1e-12) << trial;
  }
  // Attitude priority: the thrust moves so the whole moment fits.
  const double u2 = 0.8 * L * (hi - lo);
  const double u1_shaped = planar_thrust_for_moment(v, 2.0 * hi, u2);
  const PlanarMix m = planar_mix(v, {u1_shaped, u2});
  EXPECT_NEAR(m.achieved.u2, u2, 1e-12);
  EXPECT_NEAR(m.forces.maxCoeff(), hi, 1e-12);
}

TEST(PlanarVehicle, LagAndLimitsOfTheStep) {
  PlanarVehicle v = planar_vehicle(preset_params("hummingbird"));
  const double tau = v.rotor.motor_time_constant;
  ASSERT_GT(tau, 0.0);
  PlanarVehicleState s = planar_hover_state(v, 0.0, 1.0);
  const Eigen::Vector2d w0 = s.rotor_speeds;
  // A set-point above the maximum is clamped; the speed approaches it as exp(-t/tau).
  const double dt = 1e-3;
  for (int k = 0; k < 50; ++k) s = planar_vehicle_step(v, s, Eigen::Vector2d(1e9, 0.0), dt);
  const double decay = std::exp(-0.05 / tau);
  EXPECT_NEAR(s.rotor_speeds[0], v.rotor.max_speed + (w0[0] - v.rotor.max_speed) * decay, 1e-9);
  EXPECT_NEAR(s.rotor_speeds[1], v.rotor.min_speed + (w0[1] - v.rotor.min_speed) * decay, 1e-9);
  v.arm_length = 0.0;
  EXPECT_THROW(validate(v), InputError);
}

}  // namespace
}  // namespace flatflight::model

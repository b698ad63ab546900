// The flatness map against the dynamics: an open-loop replay of its rotor speeds through the
// simulator's integrator, the control module's independent derivation of the reference body
// rates, and the geometric controller with and without the flatness feed-forward.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"
#include "sinusoid_trajectory.hpp"

namespace flatflight::flatness {
namespace {

model::State state_from(const FlatState& s) {
  model::State x;
  x.position = s.flat.position;
  x.velocity = s.flat.velocity;
  x.R_WB = s.R_WB;
  x.omega_B = s.omega_B;
  x.rotor_speeds = s.rotor_speeds;
  return x;
}

// A figure eight twice as fast as the built-in one (period 3 s), on the Hummingbird.
SinusoidalReference fast_figure8() {
  SinusoidalReference r = builtin_reference("figure8");
  for (auto& axis : r.terms) {
    for (SinusoidTerm& t : axis) t.frequency *= 2.0;
  }
  r.period /= 2.0;
  return r;
}

TEST(FlatnessDynamics, OpenLoopReplayOfRotorSpeedsFollowsTheTrajectory) {
  // No motor lag: the rotors spin at what they are commanded.
  const model::Vehicle vehicle = model::preset("plus");
  const SinusoidalReference ref = fast_figure8();
  const double dt = 1e-4, horizon = 1.0;
  const model::Integrator integrator(vehicle, dt);
  model::State x = state_from(flat_state(ref.at(0.0), vehicle));
  double worst_position = 0.0, worst_angle = 0.0;
  const int steps = static_cast<int>(std::lround(horizon / dt));
  for (int k = 0; k < steps; ++k) {
    // Speeds at the step's midpoint, held over it (second order in dt).
    const FlatState mid = flat_state(ref.at((k + 0.5) * dt), vehicle);
    // Without motor lag a rotor is at its set-point at once; model::Integrator's first RK
    // stage uses the state's previous speeds even then (an O(dt) lag; reported), so set them.
    x.rotor_speeds = mid.rotor_speeds;
    x = integrator.step(x, {mid.rotor_speeds});
    const FlatState s = flat_state(ref.at((k + 1) * dt), vehicle);
    worst_position = std::max(worst_position, (x.position - s.flat.position).norm());
    worst_angle = std::max(worst_angle, math::rotation_angle(x.R_WB.transpose() * s.R_WB));
  }
  std::printf("  open loop over %.1f s: position error %.3g m, attitude error %.3g rad\n", horizon,
              worst_position, worst_angle);
  // Open loop is unstable (an attitude error integrates twice into position), yet with the
  // exact inputs the drift is only the integrator's and the hold's error, second order in dt
  // (measured: 2.0e-6, 5.0e-7, 1.3e-7 m at dt = 2e-4, 1e-4, 5e-5 s). The small-angle
  // shortcut for r, or a wrong sign in any moment, gives centimetres or more.
  EXPECT_LT(worst_position, 2e-6);
  EXPECT_LT(worst_angle, 1e-6);
}

// Without body rates in the reference the controller takes its feed-forward from the lean
// closed form (flatness::attitude_from_flat via control::feed_forward_rates); the full map
// derives the same quantities by differentiating the normalisations (src/flatness/core.hpp).
TEST(FlatnessDynamics, ControllerFeedForwardAgreesWithTheFullMap) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  std::mt19937_64 gen(3);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const testing::SinusoidTrajectory traj = testing::SinusoidTrajectory::random(gen, 1.0, 4.0);
    const FlatOutput f = traj.at(2.0);
    const FlatState s = flat_state(f, vehicle);
    control::Reference r = control::reference_from_flat_state(s);
    r.has_body_rates = false;  // the controller's own derivation from the flat outputs
    const control::FeedForwardRates a = control::feed_forward_rates(r, vehicle.gravity());
    ASSERT_EQ(a.singularity, Singularity::kNone);
    Matrix3d R;
    ASSERT_EQ(body_frame(f.acceleration + Vector3d(0, 0, vehicle.gravity()), Heading(f.yaw), R),
              Singularity::kNone);
    worst = std::max({worst, (R - s.R_WB).norm(),
                      (a.omega - s.omega_B).norm() / std::max(1.0, s.omega_B.norm()),
                      (a.omega_dot - s.omega_dot_B).norm() / std::max(1.0, s.omega_dot_B.norm())});
  }
  std::printf("  largest difference of the controller feed-forward from the full map: %.3g\n",
              worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(FlatnessDynamics, ClosedLoopFeedForwardCutsTheTrackingError) {
  const model::Vehicle vehicle = model::preset("plus");
  const SinusoidalReference ref = fast_figure8();
  const double physics_dt = 5e-4, control_dt = 2e-3, duration = ref.period;
  const model::Integrator integrator(vehicle, physics_dt);
  const auto fly = [&](bool feed_forward) {
    control::GeometricOptions options;
    options.feed_forward = feed_forward;
    const control::GeometricController controller(vehicle, {}, options);
    model::State x = state_from(flat_state(ref.at(0.0), vehicle));
    double worst = 0.0;
    const int control_steps = static_cast<int>(std::lround(duration / control_dt));
    const int substeps = static_cast<int>(std::lround(control_dt / physics_dt));
    for (int k = 0; k < control_steps; ++k) {
      const FlatState s = flat_state(ref.at(k * control_dt), vehicle);
      const control::Reference r = control::reference_from_flat_state(s);
      worst = std::max(worst, (x.position - s.flat.position).norm());
      const model::RotorSpeedCommand w{
          model::rotor_speed_setpoints(vehicle, controller.compute(x, r))};
      for (int i = 0; i < substeps; ++i) x = integrator.step(x, w);
    }
    return worst;
  };
  const double with = fly(true), without = fly(false);
  std::printf(
      "  figure eight, period %.1f s: max position error %.3g m with the flatness "
      "feed-forward, %.3g m without\n",
      ref.period, with, without);
  // Measured: 0.88 mm with, 40 mm without (plus preset: no motor lag, default gains).
  EXPECT_LT(with, 2e-3);
  EXPECT_LT(with, 0.1 * without);
}

}  // namespace
}  // namespace flatflight::flatness

// Closed-loop behaviour: exponential convergence at the gains' rates, recovery from large
// attitude errors, tracking far from hover, and motor-lag compensation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "closed_loop.hpp"
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/sim/monte_carlo.hpp"

namespace flatflight::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kDeg = std::numbers::pi / 180.0;

// Least-squares slope of log(y) against t over [t0, t1].
double log_slope(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    const double ly = std::log(y[i]);
    n += 1;
    st += t[i];
    sy += ly;
    stt += t[i] * t[i];
    sty += t[i] * ly;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

TEST(ClosedLoop, PositionErrorDecaysAtTheRateOfTheOuterLoop) {
  // K_p = 16, K_v = 10: e'' + 10 e' + 16 e = 0 has roots -2 and -8; the slow one rules.
  const model::Vehicle v = model::preset("plus");
  GeometricGains g;
  g.velocity = Vector3d::Constant(10.0);
  const GeometricController ctl(v, g);
  model::State s = model::hover_state(v);
  s.position = Vector3d(0.6, -0.4, 0.3);
  const auto run = testing::fly(
      v, s, [](double) { return Reference::hover(); },
      [&](double, const model::State& x, const Reference& r) { return ctl.compute(x, r); }, 4.0);
  std::vector<double> t, e;
  for (const auto& smp : run) {
    t.push_back(smp.t);
    e.push_back(smp.state.position.norm());
  }
  EXPECT_NEAR(log_slope(t, e, 1.5, 3.5), -2.0, 0.1);
}

TEST(ClosedLoop, AttitudeErrorDecaysAtTheRateOfTheInnerLoop) {
  // J-scaled K_R = 400, K_w = 50: w' = -400 e_R - 50 w near the target, roots -10 and -40.
  const model::Vehicle v = model::preset("plus");
  GeometricGains g;
  g.attitude = Vector3d(400.0, 400.0, 400.0);
  g.rate = Vector3d(50.0, 50.0, 50.0);
  const AttitudeController ctl(v, g);
  Reference r = Reference::hover();
  r.has_attitude = true;
  r.attitude = math::rotation_from_euler_zxy({0.3, -0.2, 0.5});
  r.thrust = v.hover_thrust();
  model::State s = model::hover_state(v);
  s.R_WB = r.attitude * math::exp_so3(Vector3d(0.5, 0.2, -0.3));
  const auto run = testing::fly(
      v, s, [&](double) { return r; },
      [&](double, const model::State& x, const Reference& ref) { return ctl.compute(x, ref); },
      1.2);
  std::vector<double> t, e;
  for (const auto& smp : run) {
    t.push_back(smp.t);
    e.push_back(attitude_error(smp.state.R_WB, r.attitude, AttitudeErrorForm::kVee).norm());
  }
  EXPECT_NEAR(log_slope(t, e, 0.4, 1.0), -10.0, 0.5);
}

sim::TrialOutcome hover_trial(const model::Vehicle& v, const AnyController& c, double angle) {
  sim::TrialInitial in;
  in.R_WB = math::exp_so3(angle * Vector3d(1.0, 0.3, 0.0).normalized());
  sim::MonteCarloOptions o;
  return sim::run_trial(v, c, in, Reference::hover(), GeometricGains{}, o);
}

TEST(ClosedLoop, GeometricRecoversFrom170DegreesWhereTheHoverControllerFails) {
  const model::Vehicle v = model::preset("hummingbird");  // saturation and motor lag included
  const GeometricController geo(v);
  const HoverController hov(v);
  const AnyController g = geo;
  const AnyController h = hov;
  GeometricOptions rodrigues;
  rodrigues.error_form = AttitudeErrorForm::kRodrigues;
  const GeometricController geo_rod(v, GeometricGains{}, rodrigues);
  const AnyController gr = geo_rod;
  for (double deg : {20.0, 80.0, 120.0, 170.0}) {
    EXPECT_TRUE(hover_trial(v, g, deg * kDeg).converged) << deg;
    EXPECT_TRUE(hover_trial(v, gr, deg * kDeg).converged) << deg;
  }
  // The hover controller converges up to 80 degrees about this axis and no further.
  EXPECT_TRUE(hover_trial(v, h, 20.0 * kDeg).converged);
  EXPECT_TRUE(hover_trial(v, h, 80.0 * kDeg).converged);
  EXPECT_FALSE(hover_trial(v, h, 90.0 * kDeg).converged);
  EXPECT_FALSE(hover_trial(v, h, 170.0 * kDeg).converged);
}

TEST(ClosedLoop, TracksAFastCircleFarFromHover) {
  // 1 m radius at 5 m/s: 25 m/s^2 centripetal, 68.6 degrees of tilt. The plus vehicle's
  // rotors get 1.3x the top speed (thrust-to-weight 5.1) so that the circle is feasible.
  model::VehicleParams p = model::preset_params("plus");
  for (auto& rotor : p.rotors) rotor.max_speed *= 1.3;
  const model::Vehicle v(p);
  const GeometricController geo(v);
  const HoverController hov(v);
  const auto reference = [](double t) { return testing::circle(t, 1.0, 5.0); };
  const Reference r0 = reference(0.0);
  const flatness::FlatAttitude ra = testing::attitude_of(r0, v.gravity());
  EXPECT_GT(math::rotation_angle(ra.R_WB), 60.0 * kDeg);
  model::State s = model::hover_state(v);
  s.position = r0.flat.position;
  s.velocity = r0.flat.velocity;
  s.R_WB = ra.R_WB;
  s.omega_B = ra.omega_B;
  const auto a = testing::fly(
      v, s, reference,
      [&](double, const model::State& x, const Reference& r) { return geo.compute(x, r); }, 2.5);
  const auto b = testing::fly(
      v, s, reference,
      [&](double, const model::State& x, const Reference& r) { return hov.compute(x, r); }, 2.5);
  const double rms_geo = testing::rms_position_error(a, 0.0);
  const double rms_hover = testing::rms_position_error(b, 0.0);
  EXPECT_LT(rms_geo, 0.05);  // measured 0.039 m (attitude priority near full thrust)
  EXPECT_GT(rms_hover, 10.0 * rms_geo);
}

TEST(MotorLag, CompensationRemovesTheLagError) {
  // Hummingbird, tau = 50 ms; a 1 m circle at 3 m/s. w'_des by central differences of the
  // reference's feed-forward rotor speeds (the flatness map will provide it exactly).
  const model::Vehicle v = model::preset("hummingbird");
  const GeometricController geo(v);
  const auto reference = [&](double t) {
    Reference r = testing::circle(t, 1.0, 3.0);
    const double h = 1e-4;
    r.rotor_speeds = feedforward_rotor_speeds(v, r);
    r.rotor_speed_rates = (feedforward_rotor_speeds(v, testing::circle(t + h, 1.0, 3.0)) -
                           feedforward_rotor_speeds(v, testing::circle(t - h, 1.0, 3.0))) /
                          (2.0 * h);
    r.has_rotor_rates = true;
    return r;
  };
  const Reference r0 = reference(0.0);
  const flatness::FlatAttitude ra = testing::attitude_of(r0, v.gravity());
  model::State s = model::hover_state(v);
  s.position = r0.flat.position;
  s.velocity = r0.flat.velocity;
  s.R_WB = ra.R_WB;
  s.omega_B = ra.omega_B;
  s.rotor_speeds = r0.rotor_speeds;
  const auto plain = testing::fly(
      v, s, reference,
      [&](double, const model::State& x, const Reference& r) { return geo.compute(x, r); }, 3.0);
  const MotorLagCompensated<GeometricController> comp(v, geo);
  const auto compensated = testing::fly(
      v, s, reference,
      [&](double, const model::State& x, const Reference& r) { return comp.compute(x, r); }, 3.0);
  const double e_plain = testing::rms_position_error(plain, 1.0);
  const double e_comp = testing::rms_position_error(compensated, 1.0);
  EXPECT_GT(e_plain, 1e-3);          // measured 2.5 mm
  EXPECT_LT(e_comp, 0.1 * e_plain);  // measured 0.055 mm
}

}  // namespace
}  // namespace flatflight::control

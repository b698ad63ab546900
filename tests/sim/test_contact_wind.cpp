// Wind and gusts, checked against the analytic solutions of a drifting vehicle and the
// geometric controller's steady-state offset.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flatflight/control/geometric.hpp"
#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"

using namespace flatflight;
using Eigen::Vector3d;

namespace {

// Level, rotors at hover speed: thrust cancels gravity, so only the air moves it sideways.
std::vector<sim::Agent> open_loop_hover(const model::Vehicle& v) {
  const model::State s = model::hover_state(v, Vector3d(0, 0, 1));
  return {sim::open_loop_agent(v, s, s.rotor_speeds)};
}

sim::Options still_air(double duration) {
  sim::Options o;
  o.duration = duration;
  o.physics_dt = 5e-4;
  o.log_rate = 0.0;
  return o;
}

}  // namespace

TEST(Wind, LinearDragDriftMatchesTheAnalyticSolution) {
  // m v' = -k (v - w): v = w (1 - exp(-t/tau)), x = w (t - tau (1 - exp(-t/tau))), tau = m/k.
  const double k = 0.01, T = 2.0;
  const Vector3d w(2.0, -1.0, 0.0);
  for (bool through_params : {false, true}) {
    model::VehicleParams p = model::preset_params("crazyflie");
    sim::Options o = still_air(T);
    o.wind.velocity_W = w;
    if (through_params) {
      p.linear_drag = Vector3d(k, k, k);  // the vehicle's own drag, body axes
    } else {
      o.wind.drag.linear = k;  // the wind's drag for a vehicle without coefficients
    }
    const model::Vehicle v(p);
    std::vector<sim::Agent> agents = open_loop_hover(v);
    const sim::Result r = sim::simulate(agents, o);
    const double tau = v.mass() / k, decay = std::exp(-T / tau);
    const model::State& s = r.final_states[0];
    EXPECT_LT((s.velocity - w * (1 - decay)).norm(), 1e-10) << through_params;
    EXPECT_LT((s.position - Vector3d(0, 0, 1) - w * (T - tau * (1 - decay))).norm(), 1e-10)
        << through_params;
    EXPECT_LT((s.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-12);  // drag has no moment
  }
}

TEST(Wind, QuadraticDragDriftMatchesTheAnalyticSolution) {
  // Along the wind u = w - v obeys u' = -(c/m) u^2: v = w - w/(1 + c w t/m),
  // x = w t - (m/c) ln(1 + c w t / m).
  const model::Vehicle v = model::preset("crazyflie");
  const double c = 0.004, w = 3.0, T = 1.5;
  sim::Options o = still_air(T);
  o.wind.velocity_W = Vector3d(w, 0, 0);
  o.wind.vehicle_drag = {{0.0, c}};
  std::vector<sim::Agent> agents = open_loop_hover(v);
  const model::State s = sim::simulate(agents, o).final_states[0];
  const double m = v.mass(), a = 1 + c * w * T / m;
  EXPECT_NEAR(s.velocity.x(), w - w / a, 1e-10);
  EXPECT_NEAR(s.position.x(), w * T - m / c * std::log(a), 1e-10);
  EXPECT_NEAR(s.position.y(), 0.0, 1e-15);
}

TEST(Wind, TheGeometricControllerHoldsItsAnalyticOffsetInASteadyWind) {
  // At rest the wind pushes with k w; the PD position loop balances it at
  // r - r_T = k w / (m K_p), and the thrust tilts into the wind.
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController geometric(v);
  const Vector3d target(0, 0, 1), w(3.0, 1.0, 0.0);
  const double k = 0.02;
  model::State s0 = model::hover_state(v, target);
  std::vector<sim::Agent> agents{
      sim::Agent{v,
                 s0,
                 geometric,
                 [&](double) { return control::Reference::hover(target); },
                 500.0,
                 {},
                 {},
                 {},
                 {}}};
  sim::Options o = still_air(14.0);
  o.wind.velocity_W = w;
  o.wind.drag.linear = k;
  const model::State s = sim::simulate(agents, o).final_states[0];
  const Vector3d offset = k * w.cwiseQuotient(v.mass() * geometric.gains().position);
  EXPECT_LT((s.position - target - offset).norm(), 1e-6);
  EXPECT_LT(s.velocity.norm(), 1e-6);
  // The tilt that turns part of the thrust against the wind: tan(tilt) = k |w| / (m g).
  EXPECT_NEAR(std::acos(s.R_WB(2, 2)), std::atan(k * w.norm() / (v.mass() * v.gravity())), 1e-6);
}

TEST(Wind, OneMinusCosineGustsHaveTheirShape) {
  sim::Wind wind;
  wind.velocity_W = Vector3d(1, 0, 0);
  wind.gusts = {{1.0, 2.0, Vector3d(0, 4, 0), false}, {5.0, 1.0, Vector3d(0, 0, -2), true}};
  auto at = [&](double t) { return sim::wind_velocity(wind, t); };
  EXPECT_EQ(at(0.5), Vector3d(1, 0, 0));
  EXPECT_LT((at(1.5) - Vector3d(1, 2, 0)).norm(), 1e-12);  // half way up
  EXPECT_LT((at(2.0) - Vector3d(1, 4, 0)).norm(), 1e-12);  // the peak at the middle
  EXPECT_LT((at(3.0) - Vector3d(1, 0, 0)).norm(), 1e-12);  // and back
  // Smooth at its ends: the slope vanishes there.
  EXPECT_LT((at(1.0 + 1e-4) - at(1.0)).norm() / 1e-4, 1e-3);
  EXPECT_LT((at(3.0) - at(3.0 - 1e-4)).norm() / 1e-4, 1e-3);
  // MIL-F-8785C's form builds up over its length and stays.
  EXPECT_LT((at(5.5) - Vector3d(1, 0, -1)).norm(), 1e-12);
  EXPECT_LT((at(6.0) - Vector3d(1, 0, -2)).norm(), 1e-12);
  EXPECT_LT((at(60.0) - Vector3d(1, 0, -2)).norm(), 1e-12);
}

TEST(Wind, AGustPushesAsTheConvolutionOfItsShapeWithTheDragPredicts) {
  // v' = a (w(t) - v), a = k/m, w = V/2 (1 - cos(W tau)) over the gust:
  // v = V/2 [1 - a (a cos W tau + W sin W tau)/(a^2 + W^2) - W^2 exp(-a tau)/(a^2 + W^2)].
  const model::Vehicle v = model::preset("crazyflie");
  const double k = 0.03, start = 0.2, length = 0.5, V = 1.0;
  sim::Options o = still_air(start + length);
  o.wind.gusts = {{start, length, Vector3d(V, 0, 0), false}};
  o.wind.drag.linear = k;
  std::vector<sim::Agent> agents = open_loop_hover(v);
  const double vx = sim::simulate(agents, o).final_states[0].velocity.x();
  const double a = k / v.mass(), W = 2 * std::numbers::pi / length, tau = length;
  const double exact = V / 2 *
                       (1 - a * (a * std::cos(W * tau) + W * std::sin(W * tau)) / (a * a + W * W) -
                        W * W * std::exp(-a * tau) / (a * a + W * W));
  // The air is held over each step at its value in the middle of the step: second order.
  EXPECT_NEAR(vx, exact, 1e-6 * V);
  EXPECT_GT(vx, 0.1 * V);
}

TEST(Wind, RejectsBadWindNamingTheField) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents = open_loop_hover(v);
  auto field = [&](const sim::Options& o) {
    try {
      sim::simulate(agents, o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  sim::Options o = still_air(0.1);
  o.wind.gusts = {{0.0, 0.0, Vector3d(1, 0, 0), false}};
  EXPECT_EQ(field(o), "wind.gusts[0].duration");
  o.wind.gusts.clear();
  o.wind.vehicle_drag = {{0.1, 0.0}, {0.1, 0.0}};
  EXPECT_EQ(field(o), "wind.vehicle_drag");
  o.wind.vehicle_drag.clear();
  o.wind.drag.linear = -1;
  EXPECT_EQ(field(o), "wind.drag.linear");
  o.wind.drag.linear = 0;
  o.wind.velocity_W.x() = NAN;
  EXPECT_EQ(field(o), "wind.velocity");
}

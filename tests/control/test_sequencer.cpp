// The sequencer: switching on time and on conditions, the switch log, and a window-like
// manoeuvre pieced from trajectory, attitude and hover control.
#include <gtest/gtest.h>

#include <cstring>

#include "closed_loop.hpp"
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/sequencer.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(Sequencer, FliesTrajectoryThenAttitudeThenHoverAndLogsEverySwitch) {
  const model::Vehicle v = model::preset("plus");
  const GeometricController geo(v);
  const AttitudeController att(v);
  const AnyController g = geo;
  const AnyController a = att;
  // 1: accelerate along x at 2 m/s^2 until 2 m/s; 2: roll 60 degrees; 3: hover where we are.
  const Matrix3d rolled = math::rotation_from_euler_zxy({1.0471975511965976, 0.0, 0.0});
  std::vector<Phase> phases;
  phases.push_back({"accelerate", g,
                    [](double t) {
                      Reference r;
                      r.flat.position = Vector3d(t * t, 0.0, 0.0);
                      r.flat.velocity = Vector3d(2.0 * t, 0.0, 0.0);
                      r.flat.acceleration = Vector3d(2.0, 0.0, 0.0);
                      return r;
                    },
                    SwitchCondition::speed_above(2.0)});
  phases.push_back({"roll", a,
                    [&](double) {
                      Reference r;
                      r.has_attitude = true;
                      r.attitude = rolled;
                      r.thrust = v.hover_thrust();
                      return r;
                    },
                    SwitchCondition::attitude_reached(rolled, 0.02)});
  phases.push_back({"brake", g, [](double) { return Reference::hover(Vector3d(3.0, 0.0, 0.0)); },
                    SwitchCondition::position_reached(Vector3d(3.0, 0.0, 0.0), 0.05)});
  phases.push_back({"hold", g, [](double) { return Reference::hover(Vector3d(3.0, 0.0, 0.0)); },
                    SwitchCondition{}});
  Sequencer seq(std::move(phases));
  const auto run = testing::fly(
      v, model::hover_state(v), [](double) { return Reference::hover(); },
      [&](double t, const model::State& s, const Reference&) { return seq.compute(t, s); }, 8.0);
  ASSERT_EQ(seq.switches().size(), 3u);
  EXPECT_STREQ(seq.switches()[0].reason, "speed above");
  EXPECT_STREQ(seq.switches()[1].reason, "attitude reached");
  EXPECT_STREQ(seq.switches()[2].reason, "position reached");
  // Speed 2 m/s at 2 m/s^2 is reached after about 1 s (the loop lags a little).
  EXPECT_NEAR(seq.switches()[0].time, 1.0, 0.15);
  EXPECT_LT(seq.switches()[1].time - seq.switches()[0].time, 0.5);
  EXPECT_EQ(seq.current_phase(), 3);
  EXPECT_LT((run.back().state.position - Vector3d(3.0, 0.0, 0.0)).norm(), 0.01);
}

TEST(Sequencer, SwitchesOnTimeAndTimeout) {
  const model::Vehicle v = model::preset("plus");
  const GeometricController geo(v);
  const AnyController g = geo;
  const ReferenceFunction h = [](double) { return Reference::hover(); };
  SwitchCondition never_reached = SwitchCondition::position_reached(Vector3d(100, 0, 0), 0.1);
  never_reached.timeout = 0.3;
  Sequencer seq(
      {{"a", g, h, SwitchCondition::after(0.5)}, {"b", g, h, never_reached}, {"c", g, h, {}}});
  const model::State s = model::hover_state(v);
  for (int k = 0; k <= 500; ++k) seq.compute(k * 0.002, s);
  ASSERT_EQ(seq.switches().size(), 2u);
  EXPECT_NEAR(seq.switches()[0].time, 0.5, 1e-12);
  EXPECT_STREQ(seq.switches()[0].reason, "duration");
  EXPECT_NEAR(seq.switches()[1].time, 0.8, 1e-12);
  EXPECT_STREQ(seq.switches()[1].reason, "timeout");
  EXPECT_THROW(Sequencer({}), InputError);
}

}  // namespace
}  // namespace flatflight::control

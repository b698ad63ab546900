// The scenario runner (sim/scenario.hpp): metrics against analytic values, phase switches at
// the times and planes they are set for, the window-box and obstacle monitors against
// closed-form distances, criteria and their failure reasons.
#include <gtest/gtest.h>

#include <cmath>

#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/scenario.hpp"

namespace {

using namespace flatflight;
using Eigen::Vector3d;

sim::VehicleSpec hovering(const std::string& name, const Vector3d& at,
                          const std::string& preset = "crazyflie") {
  sim::VehicleSpec v;
  v.name = name;
  v.preset = preset;
  v.params = model::preset_params(preset);
  v.start = model::hover_state(model::Vehicle(v.params), at);
  v.reference.kind = sim::ReferenceSpec::Kind::kHover;
  v.reference.position = at;
  return v;
}

sim::Scenario one(const sim::VehicleSpec& v, double duration = 1.0) {
  sim::Scenario s;
  s.name = "test";
  s.settings.duration = duration;
  s.vehicles = {v};
  return s;
}

TEST(Scenario, HoverAtItsReferenceMeasuresNothing) {
  const sim::ScenarioResult r = sim::run_scenario(one(hovering("a", Vector3d(0, 0, 1))));
  ASSERT_EQ(r.vehicles.size(), 1u);
  const sim::VehicleMetrics& m = r.vehicles[0].metrics;
  EXPECT_LT(m.max_position_error, 1e-9);
  EXPECT_LT(m.max_tilt, 1e-9);
  EXPECT_TRUE(m.recovered);
  EXPECT_EQ(m.recovery_time, 0.0);
  EXPECT_EQ(m.saturation_time, 0.0);
  EXPECT_DOUBLE_EQ(m.basin_guaranteed_fraction, 1.0);
  EXPECT_TRUE(r.passed);
}

// A vehicle started 0.5 m from its hover point: the position error at t = 0 is 0.5 m exactly,
// and the maximum over the run is where it starts.
TEST(Scenario, OffsetStartErrorAndRecovery) {
  sim::VehicleSpec v = hovering("a", Vector3d(0, 0, 1));
  v.start.position = Vector3d(0.5, 0, 1);
  const sim::ScenarioResult r = sim::run_scenario(one(v, 4.0));
  const sim::VehicleMetrics& m = r.vehicles[0].metrics;
  EXPECT_NEAR(m.max_position_error, 0.5, 1e-12);
  EXPECT_EQ(m.max_position_error_time, 0.0);
  EXPECT_TRUE(m.recovered);
  EXPECT_GT(m.recovery_time, 0.1);
  EXPECT_LT(m.recovery_time, 4.0);
  EXPECT_LT(m.final_position_error, 0.1);
}

TEST(Scenario, PhasesSwitchOnTimeAndOnAPlane) {
  sim::Scenario s = one(hovering("a", Vector3d(0, 0, 1)), 4.0);
  sim::ScenarioWindow w;
  w.name = "gate";
  w.window.centre = Vector3d(1, 0, 1);
  w.window.long_side = 0.5;
  w.window.short_side = 0.3;
  w.window.thickness = 0.02;
  w.window.frame_width = 0.05;
  s.world.windows = {w};
  sim::VehicleSpec& v = s.vehicles[0];
  sim::PhaseSpec wait{"wait", {}, v.reference, {}};
  wait.until.condition = control::SwitchCondition::after(0.5);
  sim::PhaseSpec go{"go", {}, {}, {}};
  go.target.kind = sim::ReferenceSpec::Kind::kHover;
  go.target.position = Vector3d(2, 0, 1);
  go.until.window = 0;
  go.until.window_offset = 0.25;  // the plane x = 1.25
  sim::PhaseSpec stay{"stay", {}, go.target, {}};
  v.phases = {wait, go, stay};
  const sim::ScenarioResult r = sim::run_scenario(s);
  const auto& phases = r.vehicles[0].phases;
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_NEAR(phases[0].end, 0.5, 1e-12);
  EXPECT_EQ(phases[0].reason, "duration");
  EXPECT_EQ(phases[1].reason, "plane crossed");
  // At the switch the vehicle is just past x = 1.25 (one control period at most).
  const sim::Log& log = r.simulation.logs[0];
  for (const sim::LogSample& sm : log.samples) {
    if (sm.t < phases[1].end - 0.011) {
      EXPECT_LT(sm.state.position.x(), 1.25);
    }
  }
  EXPECT_GT(phases[1].end, 0.6);
}

// A level crazyflie hovering at the centre of a window whose short side is vertical: its box
// (half height h/2 along z) keeps S/2 - h/2 from the bars above and below it, exactly.
TEST(Scenario, WindowBoxClearanceIsTheClosedFormGap) {
  sim::Scenario s = one(hovering("a", Vector3d(0, 0, 1)), 0.2);
  sim::ScenarioWindow w;
  w.window.centre = Vector3d(0, 0, 1);
  w.window.normal = Vector3d::UnitX();
  w.window.long_axis = Vector3d::UnitY();
  w.window.long_side = 0.6;
  w.window.short_side = 0.1;
  w.window.thickness = 0.02;
  w.window.frame_width = 0.05;
  s.world.windows = {w};
  const sim::ScenarioResult r = sim::run_scenario(s);
  const double h = model::preset_params("crazyflie").body_height;
  ASSERT_TRUE(r.vehicles[0].metrics.min_window_clearance.has_value());
  EXPECT_NEAR(*r.vehicles[0].metrics.min_window_clearance, 0.05 - h / 2, 1e-9);
}

TEST(Scenario, ObstacleClearanceIsTheSphereDistance) {
  sim::Scenario s = one(hovering("a", Vector3d(0, 0, 1)), 0.2);
  planning::World world;
  world.bounds = {Vector3d(-3, -3, 0), Vector3d(3, 3, 3)};
  world.obstacles.emplace_back(planning::AlignedBox{Vector3d(0.5, -1, 0), Vector3d(1, 1, 2)});
  s.world.obstacles = world;
  const sim::ScenarioResult r = sim::run_scenario(s);
  const double radius = model::preset_params("crazyflie").radius;
  ASSERT_TRUE(r.vehicles[0].metrics.min_obstacle_clearance.has_value());
  EXPECT_NEAR(*r.vehicles[0].metrics.min_obstacle_clearance, 0.5 - radius, 1e-9);
}

TEST(Scenario, CriteriaPassFailAndRatio) {
  sim::VehicleSpec a = hovering("a", Vector3d(0, 0, 1));
  a.start.position = Vector3d(0.2, 0, 1);
  sim::VehicleSpec b = hovering("b", Vector3d(0, 3, 1));
  b.start.position = Vector3d(0.4, 3, 1);
  sim::Scenario s = one(a, 2.0);
  s.vehicles.push_back(b);
  sim::Criterion c1{0, sim::Metric::kMaxPositionError, 0.3, {}, -1, ""};
  sim::Criterion c2{1, sim::Metric::kMaxPositionError, 0.3, {}, -1, ""};
  sim::Criterion ratio{1, sim::Metric::kMaxPositionError, {}, 1.9, 0, ""};
  s.criteria = {c1, c2, ratio};
  const sim::ScenarioResult r = sim::run_scenario(s);
  ASSERT_EQ(r.criteria.size(), 3u);
  EXPECT_TRUE(r.criteria[0].passed);
  EXPECT_FALSE(r.criteria[1].passed);
  EXPECT_NEAR(r.criteria[2].value, 2.0, 1e-9);  // 0.4 / 0.2 at t = 0
  EXPECT_TRUE(r.criteria[2].passed);
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.failure.find("b max_position_error = 0.4 m, above the maximum 0.3 m"),
            std::string::npos)
      << r.failure;
}

TEST(Scenario, BadScenariosNameTheField) {
  sim::Scenario s = one(hovering("a", Vector3d(0, 0, 1)));
  s.settings.duration = -1;
  try {
    sim::run_scenario(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "settings.duration");
  }
  s = one(hovering("a", Vector3d(0, 0, 1)));
  s.criteria.push_back({3, sim::Metric::kMaxTilt, 1.0, {}, -1, ""});
  EXPECT_THROW(sim::run_scenario(s), InputError);
  s = one(hovering("a", Vector3d(0, 0, 1)));
  s.settings.physics_dt = 1e-9;
  s.settings.duration = 1000;
  EXPECT_THROW(sim::run_scenario(s), InputError);  // bounded before starting
}

// A mean wind through two kinds of drag: vehicle a's own (VehicleSpec::drag), vehicle b's the
// scenario's wind.drag. Each settles downwind at the geometric PD law's offset F / (m K_p)
// (no integral term), F = (linear + quadratic |w|) |w|.
TEST(Scenario, MeanWindHoldsEachVehicleAtItsDragsAnalyticOffset) {
  sim::Scenario s = one(hovering("a", Vector3d(0, 0, 1)), 4.0);
  s.vehicles.push_back(hovering("b", Vector3d(0, 2, 1)));
  s.vehicles[0].drag = sim::AirDrag{0.01, 0.005};
  s.wind.velocity_W = Vector3d(0, 1.2, 0);
  s.wind.drag = sim::AirDrag{0.04, 0.0};
  const sim::ScenarioResult r = sim::run_scenario(s);
  ASSERT_FALSE(r.simulation.diverged);
  const double m = 0.03, kp = 16.0, w = 1.2;
  const double expected[2] = {(0.01 + 0.005 * w) * w / (m * kp), 0.04 * w / (m * kp)};
  for (int i = 0; i < 2; ++i) {
    const sim::Log& log = r.simulation.logs[static_cast<std::size_t>(i)];
    const Vector3d p = log.samples.back().state.position;
    EXPECT_NEAR(p.y() - (i == 0 ? 0.0 : 2.0), expected[i], 1e-5) << i;
    EXPECT_NEAR(p.x(), 0.0, 1e-9);
  }
  EXPECT_GT(expected[1], 1.5 * expected[0]);  // the two drags differ measurably

  sim::Scenario bad = s;
  bad.vehicles[1].drag = sim::AirDrag{-1.0, 0.0};
  try {
    sim::run_scenario(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vehicles[1].drag.linear");
  }
  bad = s;
  bad.wind.gusts.push_back({1.0, 0.0, Vector3d(1, 0, 0), false});
  try {
    sim::run_scenario(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "disturbances.wind.gusts[0].duration");
  }
}

}  // namespace

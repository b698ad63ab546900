// The narrow window: the frame's geometry, the rolled passage, the box kept clear of the four
// bars along the whole planned trajectory (independent separating-axis test, densely
// sampled, and the certified bound), and impassable openings reported with the numbers.
#include <gtest/gtest.h>

#include <numbers>

#include "flatflight/error.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/example_worlds.hpp"
#include "flatflight/planning/planner.hpp"
#include "independent.hpp"
#include "scenes.hpp"

namespace flatflight::planning {
namespace {

// The example slot (example_worlds.hpp), its short side `extra` more than the vehicle's
// body height.
Window slot(const model::Vehicle& v, double extra, double long_side = 0.8) {
  return *slot_window_problem(v.params().body_height + extra, long_side).window;
}

PlanningProblem through(const Window& w, bool wall) {
  PlanningProblem p = slot_window_problem(w.short_side, w.long_side, wall);
  p.window = w;
  return p;
}

TEST(Window, FrameSurroundsTheOpening) {
  Window w = slot(model::preset("hummingbird"), 0.04);
  const WindowFrame f = window_frame(w);
  EXPECT_LT((f.s - Vector3d(0, -1, 1).normalized()).norm(), 1e-15);
  // Points of the opening at depth 0: distance to the bars = distance to the opening's edge.
  for (double u : {-0.9, -0.5, 0.0, 0.3, 0.99}) {
    for (double v : {-0.9, 0.0, 0.7, 1.0}) {
      const Vector3d p = w.centre + u * 0.5 * w.long_side * f.l + v * 0.5 * w.short_side * f.s;
      double nearest = 1e300;
      for (const OrientedBox& bar : f.bars) {
        const Vector3d local = bar.axes.transpose() * (p - bar.centre);
        nearest =
            std::min(nearest, test::clamp_distance(local, -bar.half_extents, bar.half_extents));
      }
      const double edge =
          std::min(0.5 * w.long_side * (1 - std::abs(u)), 0.5 * w.short_side * (1 - std::abs(v)));
      EXPECT_NEAR(nearest, edge, 1e-12) << u << " " << v;
    }
  }
}

// Outside the passage any attitude must clear the frame: the bars are kept at the box's
// circumradius + gap from the centre (more than the hummingbird's clearance).
TEST(Window, BarsAreKeptAtTheBoxCircumradius) {
  const model::Vehicle v = model::preset("hummingbird");
  const std::vector<ConvexObstacle> bars = window_obstacles(slot(v, 0.04), v, 0.32);
  ASSERT_EQ(bars.size(), 4u);
  const Vector3d e(0.17 + 0.1016, 0.17 + 0.1016, 0.0425);
  for (const ConvexObstacle& b : bars) EXPECT_NEAR(b.inflation, e.norm() + 0.005, 1e-12);
  EXPECT_EQ(bars[2].name, "window.bars[2]");
  EXPECT_NEAR(window_obstacles(slot(v, 0.04), v, 0.6)[0].inflation, 0.6, 1e-15);
}

TEST(Window, RollAlignsTheThinAxisWithTheShortSide) {
  const model::Vehicle v = model::preset("hummingbird");
  const Window w = slot(v, 0.04);
  const WindowPassage p = design_window_passage(w, v, 3.0, 0.32, 0.1);
  const WindowFrame f = window_frame(w);
  EXPECT_NEAR(std::abs(p.roll), std::numbers::pi / 4, 1e-6);
  EXPECT_LT(std::abs(std::abs(p.thrust_direction.dot(f.s)) - 1.0), 1e-12);
  EXPECT_NEAR(p.acceleration.dot(f.s), 0.0, 1e-9);  // no drift towards the long bars
  EXPECT_NEAR(p.short_clearance, 0.02, 1e-9);       // (S - h) / 2
  EXPECT_NEAR(p.thrust, v.mass() * v.gravity() * std::cos(std::numbers::pi / 4), 1e-6);
  EXPECT_LT((p.attitude.col(0) - f.n).norm(), 1e-9);  // heading along the passage
  // The parabola joins the fixed states.
  EXPECT_LT((p.position(p.entry_time) - p.entry).norm(), 1e-15);
  EXPECT_GT(p.exit_time, 0.0);
  EXPECT_LT(p.entry_time, 0.0);
}

double sampled_box_gap(const Plan& plan, const Window& w, const model::Vehicle& vehicle,
                       double spacing, double& at_time) {
  const WindowFrame f = window_frame(w);
  const VehicleShape shape = vehicle_shape(vehicle);
  const auto& traj = plan.trajectory;
  double vmax = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    const Eigen::VectorXd vel = traj.evaluate(traj.total_duration() * k / 10000.0, 1);
    vmax = std::max(vmax, vel.head<3>().norm());
  }
  const double dt = spacing / (1.2 * vmax);
  double best = 1e300;
  for (double t = 0.0; t <= traj.total_duration(); t += dt) {
    const flatness::FlatState s =
        flatness::flat_state(flatness::sample_flat_output(traj, t), vehicle);
    for (const OrientedBox& bar : f.bars) {
      const double gap = test::separating_gap(s.flat.position, s.R_WB, shape.box_half_extents,
                                              bar.centre, bar.axes, bar.half_extents);
      if (gap < best) {
        best = gap;
        at_time = t;
      }
    }
  }
  return best;
}

TEST(Window, PassageKeepsTheBoxClearOfTheFrame) {
  for (const char* name : {"hummingbird", "crazyflie"}) {
    for (bool wall : {false, true}) {
      SCOPED_TRACE(std::string(name) + (wall ? " with a wall" : ""));
      const model::Vehicle v = model::preset(name);
      const Window w = slot(v, 0.04);
      const PlanningProblem problem = through(w, wall);
      const PlannerOptions options;
      const Plan plan = planning::plan(problem, v, options);
      ASSERT_TRUE(plan.window.has_value());
      EXPECT_TRUE(plan.feasible) << plan.feasibility.describe();
      double at = 0.0;
      const double gap = sampled_box_gap(plan, w, v, 5e-4, at);
      // Face to face across the short side: the separating axis gives the distance itself.
      EXPECT_GE(gap, options.window.gap);
      EXPECT_GE(plan.window_clearance.lower, options.window.gap);
      EXPECT_LE(plan.window_clearance.lower, gap + 1e-9);
      EXPECT_NEAR(gap, 0.5 * (w.short_side - v.params().body_height), 1e-3);
      // The thrust direction at the crossing is the passage's, to 1e-9.
      const Eigen::VectorXd a = plan.trajectory.evaluate(plan.window_time, 2);
      const Vector3d thrust = a.head<3>() + v.gravity() * Vector3d::UnitZ();
      EXPECT_LT((thrust.normalized() - plan.window->thrust_direction).norm(), 1e-9);
      // It goes through the opening.
      const Vector3d x = plan.trajectory.evaluate(plan.window_time).head<3>();
      const WindowFrame f = window_frame(w);
      EXPECT_NEAR((x - w.centre).dot(f.n), 0.0, 1e-9);
      EXPECT_LT(std::abs((x - w.centre).dot(f.s)), 0.5 * w.short_side);
      EXPECT_LT(std::abs((x - w.centre).dot(f.l)), 0.5 * w.long_side);
      if (wall) {
        EXPECT_GE(plan.clearance.lower, plan.clearance_required);
      }
    }
  }
}

// Windows facing other ways: normal at a heading and elevation, the long side rolled from
// the horizontal; flown through by the crazyflie, checked as above.
TEST(Window, OtherOrientationsArePassedClear) {
  const model::Vehicle v = model::preset("crazyflie");
  struct Case {
    double heading, elevation, roll;  // degrees
  };
  for (const Case c : {Case{30, 0, 45}, Case{-45, -10, 20}, Case{180, 10, 0}, Case{90, 0, 60}}) {
    SCOPED_TRACE(std::to_string(c.heading) + " " + std::to_string(c.elevation) + " " +
                 std::to_string(c.roll));
    const double h = c.heading * std::numbers::pi / 180, e = c.elevation * std::numbers::pi / 180,
                 r = c.roll * std::numbers::pi / 180;
    const Vector3d n(std::cos(e) * std::cos(h), std::cos(e) * std::sin(h), std::sin(e));
    const Vector3d up = (Vector3d::UnitZ() - n.z() * n).normalized();
    Window w;
    w.centre = Vector3d(0, 0, 2);
    w.normal = n;
    w.long_axis = std::cos(r) * n.cross(up) + std::sin(r) * up;
    w.short_side = v.params().body_height + 0.03;
    w.long_side = 0.3;
    w.thickness = 0.04;
    PlanningProblem problem;
    problem.world.bounds = {Vector3d(-5, -5, 0), Vector3d(5, 5, 4)};
    PlanningWaypoint a, b;
    a.position = w.centre - 3.0 * n + Vector3d(0, 0, -0.5);
    b.position = w.centre + 3.0 * n + Vector3d(0, 0, 0.5);
    problem.waypoints = {a, b};
    problem.window = w;
    const Plan plan = planning::plan(problem, v);
    EXPECT_TRUE(plan.feasible) << plan.feasibility.describe();
    double at = 0.0;
    const double gap = sampled_box_gap(plan, w, v, 1e-3, at);
    EXPECT_GE(gap, 0.005);
    EXPECT_GE(plan.window_clearance.lower, 0.005);
    const Eigen::VectorXd acc = plan.trajectory.evaluate(plan.window_time, 2);
    const Vector3d thrust = acc.head<3>() + v.gravity() * Vector3d::UnitZ();
    EXPECT_LT((thrust.normalized() - plan.window->thrust_direction).norm(), 1e-9);
  }
}

std::pair<std::string, std::string> error_of(const Window& w, const model::Vehicle& v) {
  const test::Thrown e = test::input_error([&] { plan(through(w, false), v); });
  return {e.field, e.what};
}

TEST(Window, ImpassableOpeningsAreReportedWithTheNumbers) {
  const model::Vehicle v = model::preset("hummingbird");
  auto [field, what] = error_of(slot(v, -0.001), v);
  EXPECT_EQ(field, "window.short_side");
  EXPECT_NE(what.find("84.0 mm"), std::string::npos) << what;
  EXPECT_NE(what.find("85.0 mm"), std::string::npos) << what;
  EXPECT_NE(what.find("impassable"), std::string::npos) << what;
  // Wide enough for the body height, but the span does not fit along the long side.
  std::tie(field, what) = error_of(slot(v, 0.04, 0.5), v);
  EXPECT_EQ(field, "window.long_side") << what;
  // Only 2 mm per side: less than the 5 mm gap.
  std::tie(field, what) = error_of(slot(v, 0.004), v);
  EXPECT_EQ(field, "window.short_side") << what;
  // A vertical slot needs a 90-degree roll, beyond the 75-degree limit.
  Window upright = slot(v, 0.04);
  upright.long_axis = Vector3d::UnitZ();
  std::tie(field, what) = error_of(upright, v);
  EXPECT_EQ(field, "window.short_side") << what;
  Window bad = slot(v, 0.04);
  bad.long_axis = Vector3d(1, 1, 0);
  EXPECT_EQ(error_of(bad, v).first, "window.long_axis");
  bad = slot(v, 0.04);
  bad.after_waypoint = 1;
  EXPECT_EQ(error_of(bad, v).first, "window.after_waypoint");
}

}  // namespace
}  // namespace flatflight::planning

// Waypoint files with a world (bounds, obstacles, a window, a clearance, thrust directions):
// what is read, the planning problem it becomes (the same plan as the problem written in
// code), the trajectory checked against independent distances, and every refusal naming the
// file, the line and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "../planning/independent.hpp"
#include "../support/input_error.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/thrust_direction.hpp"
#include "flatflight/planning/waypoint_problem.hpp"

using flatflight::InputError;
using flatflight::testing::expect_input_error;
namespace io = flatflight::io;
namespace model = flatflight::model;
namespace planning = flatflight::planning;
using Eigen::Vector3d;

namespace {

const char* const kCourse =
    "bounds: {min: [0, 0, 0], max: [8, 4, 3]}\n"                                   // 1
    "clearance: 0.12\n"                                                            // 2
    "time_allocation: {max_speed: 1.5, max_acceleration: 2.0}\n"                   // 3
    "obstacles:\n"                                                                 // 4
    "  - box: {min: [2, 0, 0], max: [2.4, 2.6, 3]}\n"                              // 5
    "  - box: {min: [4.5, 1.4, 0], max: [4.9, 4, 3]}\n"                            // 6
    "  - polytope:\n"                                                              // 7
    "      normals: [[0, 0, -1], [1, 0, 1], [-1, 0, 0], [0, 1, 0], [0, -1, 0]]\n"  // 8
    "      offsets: [0, 7.2, -6.4, 1.5, -0.5]\n"                                   // 9
    "waypoints:\n"                                                                 // 10
    "  - [0.5, 1.0, 1.0]\n"                                                        // 11
    "  - position: [3.4, 3.0, 1.5]\n"                                              // 12
    "    thrust_direction: [0, -0.3, 1]\n"                                         // 13
    "  - position: [7.4, 1.0, 1.2]\n";                                             // 14

io::WaypointFile course() {
  return io::parse_waypoints_yaml(kCourse, "c.yaml");
}

// The same problem written in code.
planning::PlanningProblem course_in_code() {
  planning::PlanningProblem p;
  p.world.bounds = {Vector3d(0, 0, 0), Vector3d(8, 4, 3)};
  p.world.obstacles.push_back(planning::AlignedBox{Vector3d(2, 0, 0), Vector3d(2.4, 2.6, 3)});
  p.world.obstacles.push_back(planning::AlignedBox{Vector3d(4.5, 1.4, 0), Vector3d(4.9, 4, 3)});
  planning::Polytope wedge;
  wedge.faces = {{Vector3d(0, 0, -1), 0.0},
                 {Vector3d(1, 0, 1), 7.2},
                 {Vector3d(-1, 0, 0), -6.4},
                 {Vector3d(0, 1, 0), 1.5},
                 {Vector3d(0, -1, 0), -0.5}};
  p.world.obstacles.push_back(wedge);
  planning::PlanningWaypoint a, b, c;
  a.position = Vector3d(0.5, 1.0, 1.0);
  b.position = Vector3d(3.4, 3.0, 1.5);
  b.thrust_direction = Vector3d(0, -0.3, 1);
  c.position = Vector3d(7.4, 1.0, 1.2);
  p.waypoints = {a, b, c};
  p.clearance = 0.12;
  return p;
}

InputError plan_error(const std::string& text, const std::string& vehicle = "crazyflie") {
  return expect_input_error([&] {
    planning::plan_waypoint_file(io::parse_waypoints_yaml(text, "c.yaml"), model::preset(vehicle));
  });
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

}  // namespace

TEST(WaypointWorld, KeysAreReadWithTheirLines) {
  const io::WaypointFile f = course();
  ASSERT_TRUE(f.bounds);
  EXPECT_EQ(f.bounds->max, Vector3d(8, 4, 3));
  EXPECT_EQ(f.clearance, 0.12);
  ASSERT_EQ(f.obstacles.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<planning::Polytope>(f.obstacles[2]));
  EXPECT_EQ(f.waypoints[1].thrust_direction, Vector3d(0, -0.3, 1));
  EXPECT_FALSE(f.waypoints[1].thrust);
  EXPECT_TRUE(f.has_world());
  EXPECT_TRUE(f.needs_planner());
  EXPECT_EQ(f.line_of("obstacles[1]"), 6);
  EXPECT_EQ(f.line_of("obstacles[2].faces[3]"), 7);
  EXPECT_EQ(f.line_of("obstacles"), 4);
  EXPECT_EQ(f.line_of("clearance"), 2);
  EXPECT_EQ(f.line_of("waypoints[1].thrust_direction"), 13);
  EXPECT_EQ(f.line_of("waypoints[2]"), 14);
  EXPECT_EQ(f.line_of("route"), 0);
  // A thrust direction alone sends the file to the planner too; plain files do not.
  EXPECT_TRUE(io::parse_waypoints_yaml("waypoints:\n  - [0, 0, 1]\n"
                                       "  - {position: [1, 0, 1], thrust_direction: [0, 0, 1]}\n"
                                       "  - [2, 0, 1]\n")
                  .needs_planner());
  EXPECT_FALSE(io::parse_waypoints_yaml("waypoints: [[0, 0, 1], [1, 0, 1]]\n").needs_planner());
}

TEST(WaypointWorld, TheFileGivesTheSamePlanAsTheProblemInCode) {
  const model::Vehicle v = model::preset("crazyflie");
  const planning::Plan from_file = planning::plan_waypoint_file(course(), v);
  planning::PlannerOptions options;
  options.trajectory.max_speed = 1.5;
  options.trajectory.max_acceleration = 2.0;
  const planning::Plan in_code = planning::plan(course_in_code(), v, options);
  const auto& a = from_file.trajectory;
  const auto& b = in_code.trajectory;
  ASSERT_EQ(a.piece_count(), b.piece_count());
  ASSERT_EQ(a.dimension(), b.dimension());
  EXPECT_EQ(a.durations(), b.durations());
  const auto ca = a.coefficients(), cb = b.coefficients();
  EXPECT_TRUE(std::equal(ca.begin(), ca.end(), cb.begin(), cb.end()));
  EXPECT_EQ(from_file.clearance.lower, in_code.clearance.lower);
  EXPECT_EQ(from_file.clearance_required, 0.12);
  // Different limits give a different plan: the file's time_allocation was read.
  const planning::Plan default_limits = planning::plan(course_in_code(), v);
  EXPECT_NE(default_limits.trajectory.total_duration(), a.total_duration());
}

TEST(WaypointWorld, ThePlannedCourseKeepsItsClearanceAt1mmAndMeetsTheThrustDirection) {
  const model::Vehicle v = model::preset("crazyflie");
  const io::WaypointFile f = course();
  const planning::Plan p = planning::plan_waypoint_file(f, v);
  ASSERT_TRUE(p.feasible) << p.feasibility.describe();
  const auto& t = p.trajectory;
  // Independent distances: boxes by clamping; the wedge by its faces' largest signed
  // distance, a lower bound of the distance to it.
  const auto& wedge = std::get<planning::Polytope>(f.obstacles[2]);
  double closest = 1e300, closest_box = 1e300, length = 0.0;
  Vector3d previous = t.evaluate(0.0).head<3>();
  const double T = t.total_duration();
  double time = 0.0;
  while (time <= T) {
    const Vector3d x = t.evaluate(time).head<3>();
    for (int k = 0; k < 2; ++k) {
      const auto& box = std::get<planning::AlignedBox>(f.obstacles[k]);
      closest_box = std::min(closest_box, planning::test::clamp_distance(x, box.min, box.max));
    }
    double face = -1e300;
    for (const auto& h : wedge.faces)
      face = std::max(face, (h.normal.dot(x) - h.offset) / h.normal.norm());
    closest = std::min({closest, closest_box, face});
    ASSERT_TRUE(f.bounds->contains(x)) << x.transpose();
    // The next sample 1 mm further along the path.
    const double speed = t.evaluate(time, 1).head<3>().norm();
    time += std::min(1e-3 / std::max(speed, 1e-3), 0.01);
    length += (x - previous).norm();
    previous = x;
  }
  EXPECT_GT(length, 7.0);
  std::printf("course: %.3f m sampled at 1 mm, closest %.4f m (boxes %.4f m), certified %.4f m\n",
              length, closest, closest_box, p.clearance.lower);
  EXPECT_GE(closest, 0.12 - 1e-9);
  // The certified bound is below every exact distance (the boxes'; the wedge's bound is
  // weaker than its distance).
  EXPECT_GE(closest_box, p.clearance.lower - 1e-9);
  EXPECT_LT(closest_box,
            p.clearance.upper + 2e-3);  // attained (by a box here) within 1 mm sampling
  // The waypoint's thrust direction, b3 = (a + g e3) / |a + g e3|, to 1e-9.
  const double tw = p.waypoint_times[1];
  const Vector3d acc = t.evaluate(tw, 2).head<3>();
  const Vector3d b3 = (acc + v.params().gravity * Vector3d::UnitZ()).normalized();
  EXPECT_LT((b3 - Vector3d(0, -0.3, 1).normalized()).norm(), 1e-9);
  EXPECT_LT((t.evaluate(tw).head<3>() - Vector3d(3.4, 3.0, 1.5)).norm(), 1e-9);
}

TEST(WaypointWorld, DefaultBoundsHoldTheWaypointsWindowAndBoxes) {
  const io::WaypointFile f = io::parse_waypoints_yaml(
      "obstacles:\n  - box: {min: [1, -2, 0], max: [1.2, 0.5, 0.3]}\n"
      "waypoints: [[0, 0, 1], [3, 1, 2]]\n",
      "d.yaml");
  const auto p = planning::make_planning_problem(f);
  EXPECT_TRUE(p.bounds_defaulted);
  EXPECT_EQ(p.problem.world.bounds.min, Vector3d(-1, -3, -1));
  EXPECT_EQ(p.problem.world.bounds.max, Vector3d(4, 2, 3));
}

TEST(WaypointWorld, WithoutAVehicleAWorldFileNamesItsFirstPlanningKey) {
  const InputError e =
      expect_input_error([] { planning::plan_waypoints(course(), planning::kDefaultOrder); });
  EXPECT_EQ(e.field(), "bounds");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.file(), "c.yaml");
  EXPECT_NE(e.message().find("--vehicle"), std::string::npos) << e.what();
  // With one it plans, snap only.
  const auto planned =
      planning::plan_waypoints(course(), planning::kDefaultOrder, model::preset("crazyflie"));
  ASSERT_TRUE(planned.plan);
  EXPECT_GT(planned.cost, 0.0);
  EXPECT_EQ(expect_input_error([] {
              planning::plan_waypoints(course(), 3, model::preset("crazyflie"));
            }).field(),
            "order");
}

TEST(WaypointWorld, RefusalsNameTheFileTheLineAndTheKey) {
  struct Case {
    std::string text, field;
    int line;
  };
  const std::string c = kCourse;
  const Case cases[] = {
      // What the reader refuses.
      {replaced(c, "clearance: 0.12", "clearance: -1"), "clearance", 2},
      {replaced(c, "  - box: {min: [2, 0, 0], max: [2.4, 2.6, 3]}",
                "  - box: {min: [2, 0, 0], max: [2.4, 2.6, 3], name: wall}"),
       "obstacles[0].box.name", 5},
      {replaced(c, "  - box: {min: [4.5, 1.4, 0], max: [4.9, 4, 3]}",
                "  - box: {min: [14.5, 1.4, 0], max: [14.9, 4, 3]}"),
       "obstacles[1]", 6},
      {replaced(c, "    thrust_direction: [0, -0.3, 1]", "    thrust: 0.3"), "waypoints[1].thrust",
       13},
      {replaced(c, "    thrust_direction: [0, -0.3, 1]", "    thrust_direction: [0, 0, 0]"),
       "waypoints[1].thrust_direction", 13},
      {replaced(c, "    thrust_direction: [0, -0.3, 1]", "    thrust_direction: [0, 1]"),
       "waypoints[1].thrust_direction", 13},
      // What the planner chooses itself.
      {replaced(replaced(replaced(c, "  - [0.5, 1.0, 1.0]\n",
                                  "  - {position: [0.5, 1.0, 1.0], time: 0}\n"),
                         "    thrust_direction: [0, -0.3, 1]\n", "    time: 3\n"),
                "  - position: [7.4, 1.0, 1.2]\n", "  - {position: [7.4, 1.0, 1.2], time: 6}\n"),
       "waypoints[0].time", 11},
      {replaced(c, "    thrust_direction: [0, -0.3, 1]", "    velocity: [1, ~, 0]"),
       "waypoints[1].velocity", 13},
      {replaced(c, "    thrust_direction: [0, -0.3, 1]", "    acceleration: [0, 0, 0]"),
       "waypoints[1].acceleration", 13},
      {replaced(c, "clearance: 0.12\n", "clearance: 0.12\norder: jerk\n"), "order", 3},
      {replaced(c, "clearance: 0.12\n", "clearance: 0.12\nboundary: {end: free}\n"), "boundary", 3},
      {replaced(c, "clearance: 0.12\n", "clearance: 0.12\nyaw: {mode: face_travel}\n"), "yaw", 3},
      // What the planner refuses, at the key's line.
      {replaced(c, "  - [0.5, 1.0, 1.0]", "  - [2.2, 1.0, 1.0]"), "obstacles[0]", 5},
      {replaced(c, "  - position: [7.4, 1.0, 1.2]", "  - position: [9.4, 1.0, 1.2]"),
       "waypoints[2]", 14},
      {replaced(c, "clearance: 0.12", "clearance: 0.01"), "clearance", 2},
      {replaced(c, "  - position: [7.4, 1.0, 1.2]", "  - position: [6.8, 1.0, 0.3]"),
       "obstacles[2]", 7},
  };
  for (const Case& k : cases) {
    const InputError e = plan_error(k.text);
    EXPECT_EQ(e.field(), k.field) << k.text << "\n" << e.what();
    EXPECT_EQ(e.line(), k.line) << k.text << "\n" << e.what();
    EXPECT_EQ(e.file(), "c.yaml") << e.what();
  }
}

TEST(WaypointWorld, AnUnreachableGoalAndAnImpassableWindowAreClearErrors) {
  // A wall across the hall from floor to ceiling: the goal behind it cannot be reached.
  const std::string walled = replaced(kCourse, "max: [2.4, 2.6, 3]}", "max: [2.4, 4, 3]}");
  const InputError unreachable = plan_error(walled);
  EXPECT_EQ(unreachable.field(), "waypoints[1]") << unreachable.what();
  EXPECT_EQ(unreachable.line(), 12);
  EXPECT_NE(unreachable.message().find("cannot be reached"), std::string::npos)
      << unreachable.what();

  const std::string window =
      "window:\n"                                   // 1
      "  centre: [2, 0, 1.5]\n"                     // 2
      "  normal: [1, 0, 0]\n"                       // 3
      "  long_axis: [0, 0.70710678, 0.70710678]\n"  // 4
      "  long_side: 0.3\n"                          // 5
      "  short_side: 0.08\n"                        // 6
      "waypoints: [[0, 0, 1], [4, 0, 1]]\n";        // 7
  // The Hummingbird is 8.5 cm high: an 8 cm slot passes at no attitude.
  const InputError impassable = plan_error(window, "hummingbird");
  EXPECT_EQ(impassable.field(), "window.short_side") << impassable.what();
  EXPECT_EQ(impassable.line(), 6);
  EXPECT_NE(impassable.message().find("impassable"), std::string::npos) << impassable.what();
  // The window passed by the Crazyflie (29 mm), its box certified clear of the frame.
  const planning::Plan p =
      planning::plan_waypoint_file(io::parse_waypoints_yaml(window), model::preset("crazyflie"));
  ASSERT_TRUE(p.window);
  EXPECT_GT(p.window_clearance.lower, 0.0);
  EXPECT_NEAR(std::abs(p.window->roll), M_PI / 4, 0.2);
  const InputError after = expect_input_error([&] {
    io::parse_waypoints_yaml(
        replaced(window, "  short_side: 0.08\n", "  short_side: 0.08\n  after_waypoint: 1\n"),
        "c.yaml");
  });
  EXPECT_EQ(after.field(), "window.after_waypoint");
  EXPECT_EQ(after.line(), 7);
}

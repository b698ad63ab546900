// Waypoint files: what is read, what the planning problem becomes, and every kind of bad
// input refused with its field, file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/input_error.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

using flatflight::InputError;
using flatflight::testing::expect_input_error;
namespace io = flatflight::io;
namespace planning = flatflight::planning;

namespace {

InputError yaml_error(const std::string& text) {
  return expect_input_error([&] { io::parse_waypoints_yaml(text, "w.yaml"); });
}

InputError csv_error(const std::string& text) {
  return expect_input_error([&] { io::parse_waypoints_csv(text, "w.csv"); });
}

InputError problem_error(const std::string& text, int order) {
  const auto f = io::parse_waypoints_yaml(text, "w.yaml");
  return expect_input_error([&] { planning::make_waypoint_problem(f, order); });
}

const char* const kGood =
    "# a window manoeuvre\n"                              // 1
    "order: snap\n"                                       // 2
    "boundary:\n"                                         // 3
    "  start: rest\n"                                     // 4
    "  end: free\n"                                       // 5
    "waypoints:\n"                                        // 6
    "  - position: [0, 0, 1]\n"                           // 7
    "    time: 0\n"                                       // 8
    "    yaw: 0\n"                                        // 9
    "  - position: [1, 0.5, 1.5]\n"                       // 10
    "    time: 1.5\n"                                     // 11
    "    velocity: [1.0, ~, 0]\n"                         // 12
    "    acceleration: [0, -9.81, 0]\n"                   // 13
    "  - {position: [2, 1, 1], time: 3.25, yaw: 3.0}\n";  // 14

}  // namespace

TEST(Waypoints, YamlIsReadWithValuesAndLines) {
  const auto f = io::parse_waypoints_yaml(kGood, "w.yaml");
  ASSERT_EQ(f.waypoints.size(), 3u);
  EXPECT_EQ(f.order, 4);
  EXPECT_TRUE(f.has_times());
  EXPECT_EQ(f.start.kind, io::BoundaryKind::kRest);
  EXPECT_TRUE(f.start.given);
  EXPECT_EQ(f.end.kind, io::BoundaryKind::kFree);
  EXPECT_EQ(f.yaw_mode, io::YawMode::kWaypoints);
  EXPECT_EQ(f.waypoints[1].position, Eigen::Vector3d(1, 0.5, 1.5));
  EXPECT_EQ(*f.waypoints[2].time, 3.25);
  EXPECT_EQ(f.waypoints[1].line, 10);
  EXPECT_EQ(f.waypoints[1].time_line, 11);
  const auto& v = *f.waypoints[1].derivatives[0];
  EXPECT_EQ(v.line, 12);
  EXPECT_EQ(*v.axes[0], 1.0);
  EXPECT_FALSE(v.axes[1].has_value());
  EXPECT_EQ(*f.waypoints[1].derivatives[1]->axes[1], -9.81);
  EXPECT_FALSE(f.waypoints[1].yaw.has_value());
  EXPECT_EQ(*f.waypoints[2].yaw, 3.0);
}

TEST(Waypoints, ProblemFixesWhatTheFileSaysAndRestsByDefault) {
  const auto f = io::parse_waypoints_yaml(kGood, "w.yaml");
  const auto p = planning::make_waypoint_problem(f, 4);
  const auto& q = p.position;
  EXPECT_EQ(q.order(), 4);
  EXPECT_EQ(q.durations(), (std::vector<double>{1.5, 1.75}));
  EXPECT_FALSE(p.durations_allocated);
  for (int d = 0; d < 3; ++d) {
    for (int r = 1; r < 4; ++r) {
      EXPECT_TRUE(q.is_fixed(0, r, d));  // start: rest
      EXPECT_EQ(q.value(0, r, d), 0.0);
      EXPECT_FALSE(q.is_fixed(2, r, d));  // end: free
    }
    EXPECT_TRUE(q.is_fixed(1, 0, d));
    EXPECT_EQ(q.value(1, 0, d), f.waypoints[1].position[d]);
  }
  EXPECT_TRUE(q.is_fixed(1, 1, 0));
  EXPECT_FALSE(q.is_fixed(1, 1, 1));  // "~": free on y
  EXPECT_TRUE(q.is_fixed(1, 2, 1));
  EXPECT_EQ(q.value(1, 2, 1), -9.81);
  EXPECT_FALSE(q.is_fixed(1, 3, 0));
  EXPECT_EQ(p.yaw_mode, io::YawMode::kWaypoints);
  ASSERT_EQ(p.yaw.yaw.size(), 3u);
  EXPECT_FALSE(p.yaw.yaw[1].has_value());
  EXPECT_EQ(*p.yaw.yaw[2], 3.0);
  EXPECT_EQ(p.yaw.durations, q.durations());
}

TEST(Waypoints, SolvedPlanPassesTheWaypointsAndHonoursTheFixedAcceleration) {
  const auto f = io::parse_waypoints_yaml(kGood, "w.yaml");
  const auto p = planning::make_waypoint_problem(f, 4);
  const auto s = flatflight::trajectory::solve_minimum_derivative(p.position);
  const auto& traj = s.trajectory;
  ASSERT_EQ(traj.piece_count(), 2);
  for (int j = 0; j < 3; ++j) {
    const double t = *f.waypoints[j].time;
    EXPECT_LT((traj.evaluate(t) - f.waypoints[j].position).norm(), 1e-12);
  }
  EXPECT_LT(traj.evaluate(0.0, 1).norm(), 1e-12);
  EXPECT_LT(traj.evaluate(0.0, 2).norm(), 1e-12);
  EXPECT_NEAR(traj.evaluate(1.5, 2)[1], -9.81, 1e-10);
  EXPECT_NEAR(traj.evaluate(1.5, 1)[0], 1.0, 1e-12);
}

TEST(Waypoints, CsvWithAndWithoutTimes) {
  const auto timed =
      io::parse_waypoints_csv("t, x, y, z, yaw\n0,0,0,1,0\n2,1,0,1,1.5\r\n4,1,1,1,3\n", "w.csv");
  ASSERT_EQ(timed.waypoints.size(), 3u);
  EXPECT_TRUE(timed.has_times());
  EXPECT_EQ(timed.yaw_mode, io::YawMode::kWaypoints);
  EXPECT_EQ(timed.waypoints[2].line, 4);
  EXPECT_EQ(*timed.waypoints[1].yaw, 1.5);
  EXPECT_EQ(planning::make_waypoint_problem(timed, 4).position.durations(),
            (std::vector<double>{2.0, 2.0}));

  const auto untimed = io::parse_waypoints_csv("z,y,x\n1,0,0\n1,0,3\n# done\n", "w.csv");
  EXPECT_FALSE(untimed.has_times());
  EXPECT_EQ(untimed.waypoints[1].position, Eigen::Vector3d(3, 0, 1));
  EXPECT_EQ(untimed.yaw_mode, io::YawMode::kNone);
}

TEST(Waypoints, BadYamlNamesFieldAndLine) {
  struct Case {
    std::string text, field;
    int line;
  };
  const Case cases[] = {
      {"", "file", 0},
      {"   \n\n", "file", 0},
      {"waypoints:\n  - [0, 0, 1]\n", "waypoints", 2},
      {"waypoints: []\n", "waypoints", 0},
      {"order: snap\n", "waypoints", 0},
      {"waypoints:\n  - [0, 0, 1]\n  - [0, .nan, 2]\n", "waypoints[1][1]", 3},
      {"waypoints:\n  - [0, 0, 1]\n  - [0, .inf, 2]\n", "waypoints[1][1]", 3},
      {"waypoints:\n  - [0, 0, 1]\n  - position: [1, 1e999, 2]\n", "waypoints[1].position[1]", 3},
      {"waypoints:\n  - {position: [0, 0, 1], time: 1}\n  - {position: [1, 0, 1], time: 1}\n",
       "waypoints[1].time", 3},
      {"waypoints:\n  - {position: [0, 0, 1], time: 2}\n  - {position: [1, 0, 1], time: 1}\n",
       "waypoints[1].time", 3},
      {"waypoints:\n  - {position: [0, 0, 1], time: 0}\n  - {position: [1, 0, 1]}\n",
       "waypoints[1].time", 3},
      {"waypoints:\n  - [0, 0, 1]\n  - {position: [1, 0, 1], time: 3}\n", "waypoints[1].time", 3},
      {"waypoints:\n  - [0, 0, 1]\n  - [0, 0, 1]\n", "waypoints[1]", 3},
      {"waypoint:\n  - [0, 0, 1]\n", "waypoint", 1},
      {"waypoints:\n  - position: [0, 0, 1]\n    velocty: [0, 0, 0]\n  - [1, 1, 1]\n",
       "waypoints[0].velocty", 3},
      {"waypoints:\n  - position: 3\n  - [1, 1, 1]\n", "waypoints[0].position", 2},
      {"waypoints:\n  - position: [1, 2]\n  - [1, 1, 1]\n", "waypoints[0].position", 2},
      {"waypoints:\n  - {position: [0, 0, 1], time: soon}\n  - [1, 1, 1]\n", "waypoints[0].time",
       2},
      {"waypoints:\n  - {time: 1}\n  - [1, 1, 1]\n", "waypoints[0].position", 2},
      {"waypoints: 7\n", "waypoints", 1},
      {"- [0, 0, 1]\n- [1, 1, 1]\n", "document", 1},
      {"# nothing but a comment\n", "file", 0},
      {"order: crackle\nwaypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\n", "order", 1},
      {"boundary: sometimes\nwaypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\n", "boundary", 1},
      {"boundary: {start: rest, middle: free}\nwaypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\n",
       "boundary.middle", 1},
      {"waypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\nwaypoints:\n  - [0, 0, 1]\n", "waypoints", 4},
      {"waypoints:\n  - [0, 0, 1]\n  - [1, 1, 1\n", "yaml", 0},
      {"waypoints: [[0, 0, 1], [1, 0", "yaml", 0},
      {"waypoints:\n  - [0, 0, 1]\n  - [1, 1, 1] # caf\xc3\n", "file", 3},
      {"waypoints:\n  - [0, 0, 1]\n  - [1, 1, \xff]\n", "file", 3},
      {"time_allocation: {max_speed: -1}\nwaypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\n",
       "time_allocation.max_speed", 1},
      {"yaw: {mode: face_travel}\nwaypoints:\n  - [0, 0, 1]\n  - {position: [1, 1, 1], yaw: 1}\n",
       "waypoints[1].yaw", 4},
      {"yaw: {mode: none}\nwaypoints:\n  - [0, 0, 1]\n  - {position: [1, 1, 1], yaw: 1}\n",
       "yaw.mode", 1},
      {"format: other\nwaypoints:\n  - [0, 0, 1]\n  - [1, 1, 1]\n", "format", 1},
  };
  for (const auto& c : cases) {
    const auto e = yaml_error(c.text);
    EXPECT_EQ(e.field(), c.field) << c.text << "\n-> " << e.what();
    EXPECT_EQ(e.file(), "w.yaml") << e.what();
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << c.text << "\n-> " << e.what();
    } else if (c.field == "yaml") {
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

TEST(Waypoints, ContradictingConstraintsNameFieldAndLine) {
  // Jerk cannot be fixed in a minimum-jerk trajectory (only derivatives below k are).
  const std::string jerk =
      "waypoints:\n  - [0, 0, 1]\n  - position: [1, 0, 1]\n    jerk: [0, 0, 1]\n  - [2, 0, 1]\n";
  EXPECT_NO_THROW(planning::make_waypoint_problem(io::parse_waypoints_yaml(jerk, "w.yaml"), 4));
  const auto e3 = problem_error(jerk, 3);
  EXPECT_EQ(e3.field(), "waypoints[1].jerk");
  EXPECT_EQ(e3.line(), 4);
  EXPECT_NE(e3.message().find("minimum-jerk"), std::string::npos) << e3.what();
  const std::string acc =
      "waypoints:\n  - [0, 0, 1]\n  - position: [1, 0, 1]\n    acceleration: [0, 0, 1]\n"
      "  - [2, 0, 1]\n";
  EXPECT_EQ(problem_error(acc, 2).field(), "waypoints[1].acceleration");

  // A boundary written as rest contradicts a non-zero velocity at that end.
  const std::string rest =
      "boundary: {start: rest}\nwaypoints:\n  - position: [0, 0, 1]\n    velocity: [1, 0, 0]\n"
      "  - [2, 0, 1]\n";
  const auto er = problem_error(rest, 4);
  EXPECT_EQ(er.field(), "waypoints[0].velocity");
  EXPECT_EQ(er.line(), 4);
  // Not written: the waypoint's value replaces the default rest.
  const std::string implicit =
      "waypoints:\n  - position: [0, 0, 1]\n    velocity: [1, 0, 0]\n  - [2, 0, 1]\n";
  const auto p = planning::make_waypoint_problem(io::parse_waypoints_yaml(implicit, "w.yaml"), 4);
  EXPECT_EQ(p.position.value(0, 1, 0), 1.0);
  EXPECT_TRUE(p.position.is_fixed(0, 2, 0));
  EXPECT_EQ(p.position.value(0, 2, 0), 0.0);
}

TEST(Waypoints, UntimedFilesGetAllocatedDurations) {
  const auto f = io::parse_waypoints_yaml(
      "time_allocation: {max_speed: 1.0, max_acceleration: 1.0}\n"
      "waypoints:\n  - [0, 0, 1]\n  - [4, 0, 1]\n  - [4, 0.5, 1]\n",
      "w.yaml");
  const auto p = planning::make_waypoint_problem(f, 4);
  EXPECT_TRUE(p.durations_allocated);
  ASSERT_EQ(p.position.durations().size(), 2u);
  // Trapezoid over 4 m at 1 m/s, 1 m/s^2: 1 s up, 3 s cruise, 1 s down = 5 s; triangular
  // over 0.5 m: 2 sqrt(0.5) s.
  EXPECT_NEAR(p.position.durations()[0], 5.0, 1e-12);
  EXPECT_NEAR(p.position.durations()[1], 2.0 * std::sqrt(0.5), 1e-12);
}

TEST(Waypoints, BadCsvNamesFieldAndLine) {
  struct Case {
    std::string text, field;
    int line;
  };
  const Case cases[] = {
      {"", "file", 0},
      {"# only a comment\n", "file", 0},
      {"t,x,y,z\n", "waypoints", 1},
      {"t,x,y,z\n0,0,0,1\n", "waypoints", 2},
      {"t,x,y\n0,0,0\n1,1,1\n", "header", 1},
      {"t,x,y,z,w\n0,0,0,1,1\n1,1,1,1,1\n", "header", 1},
      {"t,x,x,z\n0,0,0,1\n1,1,1,1\n", "header", 1},
      {"t,x,y,z\n0,0,0,1\n1,1,1\n", "row", 3},
      {"t,x,y,z\n0,0,0,1\n1,1,1,", "z", 3},
      {"t,x,y,z\n0,0,0,1\n1,inf,1,1\n", "x", 3},
      {"t,x,y,z\n0,0,0,1\n1,nan,1,1\n", "x", 3},
      {"t,x,y,z\n0,0,0,1\n1,1.0.0,1,1\n", "x", 3},
      {"t,x,y,z\n0,0,0,1\n0,1,1,1\n", "waypoints[1].time", 3},
      {"t,x,y,z\n1,0,0,1\n2,1,1,1\n1.5,2,2,2\n", "waypoints[2].time", 4},
      {"x,y,z\n0,0,1\n0,0,1\n", "waypoints[1]", 3},
      {"t,x,y,z\n0,0,0,1\n1,1,\xc0\xaf,1\n", "file", 3},
  };
  for (const auto& c : cases) {
    const auto e = csv_error(c.text);
    EXPECT_EQ(e.field(), c.field) << c.text << "\n-> " << e.what();
    EXPECT_EQ(e.file(), "w.csv") << e.what();
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << c.text << "\n-> " << e.what();
    }
  }
}

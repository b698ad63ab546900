#pragma once
// Planning in flat space, end to end: a world, waypoints and an optional narrow window ->
// a minimum-snap trajectory that is certified collision-free, within the vehicle's limits,
// with its minimum clearance.
//
//   1. Obstacles kept at the clearance (world.hpp); the window's bars at the box's
//      circumradius + gap (window.hpp).
//   2. A path per leg (path.hpp): waypoint to waypoint, or to the window's approach point
//      and from its recovery point.
//   3. A corridor per path segment (corridor.hpp); the window's passage is a fixed
//      constant-attitude parabola with its own check.
//   4. The minimum-snap trajectory split until every piece is inside its corridor
//      (safe_trajectory.hpp); a waypoint's thrust direction is a fixed acceleration
//      (thrust_direction.hpp).
//   5. The flatness map's feasibility check; while it fails, every allocated duration is
//      stretched (the window's passage keeps its own) and 4 is redone.
//   6. Certified clearances: the centre to the world's obstacles over the whole flight, the
//      box to the window's frame (the passage's box at its constant attitude, and the
//      centre's distance to the bars minus the box's circumradius elsewhere).
// Errors are InputError naming the field: "waypoints[i]", "obstacles[k]" (containing a
// waypoint, or too close to it), "window.short_side" (impassable), "clearance", ...
#include <optional>
#include <string>
#include <vector>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/planning/path.hpp"
#include "flatflight/planning/safe_trajectory.hpp"
#include "flatflight/planning/window.hpp"
#include "flatflight/planning/world.hpp"

namespace flatflight::planning {

struct PlanningWaypoint {
  Vector3d position = Vector3d::Zero();
  std::optional<Vector3d> velocity;          // fixed (all axes); else free (rest at the ends)
  std::optional<Vector3d> thrust_direction;  // fixed acceleration (thrust_direction.hpp)
  std::optional<double> thrust;              // N, with thrust_direction
};

struct PlanningProblem {
  World world;
  std::vector<PlanningWaypoint> waypoints;  // >= 2, visited in order; rest at the first and last
  std::optional<Window> window;
  // Distance the vehicle's centre keeps from every obstacle (m); default radius + 0.05.
  std::optional<double> clearance;
};

inline constexpr double kDefaultClearanceMargin = 0.05;  // m, added to the vehicle's radius

struct PlannerOptions {
  PathOptions path;
  SafeTrajectoryOptions trajectory;  // max_speed, max_acceleration: the allocation
  WindowPassageOptions window;
  bool check_feasibility = true;
  flatness::FeasibilityOptions feasibility;
  int max_stretches = 10;             // feasibility: allocated durations x stretch_factor, at most
  double stretch_factor = 1.3;        // this many times
  double yaw = 0.0;                   // rad, constant; a window sets it to its heading
  double clearance_tolerance = 1e-4;  // m, upper - lower of the clearance bounds
};

struct PlanStatistics {
  PathStatistics path;
  int rounds = 0;           // minimum-snap solves, all attempts
  int pieces = 0;           // of the result
  int stretches = 0;        // feasibility stretches of the result
  int window_attempts = 0;  // passage speeds tried
  // Why each passage speed before the chosen one was rejected ("2 m/s: ...").
  std::vector<std::string> window_rejections;
  // Wall clock (s): path (grid, search, shortening), corridors and minimum snap,
  // feasibility checks, clearances, and the whole call.
  double seconds_path = 0.0, seconds_trajectory = 0.0, seconds_feasibility = 0.0,
         seconds_clearance = 0.0, seconds_total = 0.0;
};

struct Plan {
  trajectory::PiecewisePolynomial trajectory;  // 4 axes: x, y, z, yaw (constant)
  Route route;                                 // the path's vertices, segments, corridors
  std::vector<int> piece_segment;              // route segment of each piece
  std::vector<double> waypoint_times;          // s, when each waypoint is reached
  double window_time = 0.0;                    // s, when the window's plane is crossed
  double clearance_required = 0.0;             // m, the centre's distance kept
  // Centre to the world's obstacles (window bars excluded), m; 1000 when there are none.
  ClearanceBound clearance;
  double radius = 0.0;  // the vehicle's planning sphere (m)
  std::optional<WindowPassage> window;
  ClearanceBound window_clearance;  // the box to the frame, whole flight (when a window)
  bool feasible = true;             // the feasibility report says so (or not checked)
  flatness::FeasibilityReport feasibility;
  PlanStatistics statistics;
};

// Throws InputError (fields above); a trajectory that cannot be certified is an error, a
// trajectory that the vehicle cannot fly after max_stretches is returned with feasible =
// false and its report.
Plan plan(const PlanningProblem& problem, const model::Vehicle& vehicle,
          const PlannerOptions& options = {});

}  // namespace flatflight::planning

#pragma once
// From waypoints to a planned trajectory: a waypoint file (io/waypoints.hpp) becomes the
// minimum-derivative problem of trajectory/min_derivative.hpp, plus the yaw problem the file
// asks for, and is solved into one piecewise polynomial (x, y, z and, with a yaw mode, yaw).
// This is the first stage of the main job (plan -> check -> fly; flatflight.hpp).
//
// A file with planning keys (bounds, obstacles, window, clearance, a waypoint's
// thrust_direction; WaypointFile::needs_planner) is a PlanningProblem instead, planned
// around its obstacles by planning::plan for a vehicle (planner.hpp).
#include <optional>

#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/vehicle.hpp"
#include "flatflight/planning/planner.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/yaw.hpp"

namespace flatflight::planning {

// Time allocation when the file gives no times and no limits of its own.
inline constexpr double kDefaultMaxSpeed = 2.0;         // m/s
inline constexpr double kDefaultMaxAcceleration = 2.0;  // m/s^2
inline constexpr int kDefaultOrder = 4;                 // minimum snap

struct WaypointProblem {
  trajectory::MinimumDerivativeProblem position;  // 3 axes
  io::YawMode yaw_mode = io::YawMode::kNone;
  trajectory::YawProblem yaw;  // when yaw_mode == kWaypoints (durations filled in)
  int yaw_order = 3;
  bool durations_allocated = false;  // true: from trapezoidal_durations, not the file
};

// The problem for `order` (2, 3, 4): durations from the times, or else from the trapezoidal
// heuristic (the file's max_speed / max_acceleration, else the defaults above); positions
// fixed at every waypoint; boundary derivatives 1..k-1 zero at a rest end; waypoint
// derivatives fixed per axis. Throws InputError with the file and line on contradictions: a
// derivative at or above the order fixed (a minimum-acceleration trajectory can fix position
// and velocity only), a value at an end that disagrees with a boundary written as rest.
WaypointProblem make_waypoint_problem(const io::WaypointFile& file, int order);

struct PlannedTrajectory {
  trajectory::PiecewisePolynomial trajectory;  // 3 dimensions, or 4 with a yaw mode
  double cost = 0.0;                           // the position cost J, all axes
  int order = kDefaultOrder;
  bool durations_allocated = false;  // true: trapezoidal profile, not the file's times
  // From planning::plan (a file that needs_planner()): its clearances, window passage and
  // feasibility; `trajectory` is then its 4-axis trajectory (yaw constant).
  std::optional<Plan> plan;
};

// Bounds of a file that gives none: the smallest box holding its waypoints, its window's
// frame and its box obstacles, grown by this much on every side.
inline constexpr double kDefaultBoundsMargin = 1.0;  // m

struct WaypointPlanningProblem {
  PlanningProblem problem;
  PlannerOptions options;  // the given ones with the file's time_allocation limits
  bool bounds_defaulted = false;
};

// The planning problem of a file. Throws InputError naming the file, line and key for what
// the planner chooses itself or cannot honour: times (it allocates them), a velocity with a
// free axis (~), an acceleration or jerk (use thrust_direction), a yaw or yaw mode (the yaw
// is constant), order other than snap, a free boundary (it starts and ends at rest); and
// for a world that planning::validate refuses.
WaypointPlanningProblem make_planning_problem(const io::WaypointFile& file,
                                              const PlannerOptions& options = {});

// planning::plan on the file's problem; its InputErrors re-raised naming the file and the
// line of the key (WaypointFile::line_of).
Plan plan_waypoint_file(const io::WaypointFile& file, const model::Vehicle& vehicle,
                        const PlannerOptions& options = {});

// Solves the file's problem at `order`; InputErrors from the solver are re-raised naming the
// file. The order defaults to the file's own (WaypointFile::order), else minimum snap.
// Without a vehicle a file that needs_planner() is an InputError naming its first planning
// key; with one, such a file goes to plan_waypoint_file (order snap only: InputError
// "order" otherwise) and the cost is the snap cost of the planned trajectory.
PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order);
PlannedTrajectory plan_waypoints(const io::WaypointFile& file);
PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order,
                                 const model::Vehicle& vehicle, const PlannerOptions& options = {});

// A position-only problem (3 axes, yaw 0): the solver's trajectory and cost.
PlannedTrajectory plan_minimum_derivative(const trajectory::MinimumDerivativeProblem& problem);

}  // namespace flatflight::planning

#pragma once
// From waypoints to a planned trajectory: a waypoint file (io/waypoints.hpp) becomes the
// minimum-derivative problem of trajectory/min_derivative.hpp, plus the yaw problem the file
// asks for, and is solved into one piecewise polynomial (x, y, z and, with a yaw mode, yaw).
// This is the first stage of the main job (plan -> check -> fly; flatflight.hpp).
#include "flatflight/io/waypoints.hpp"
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
};

// Solves the file's problem at `order`; InputErrors from the solver are re-raised naming the
// file. The order defaults to the file's own (WaypointFile::order), else minimum snap.
PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order);
PlannedTrajectory plan_waypoints(const io::WaypointFile& file);

// A position-only problem (3 axes, yaw 0): the solver's trajectory and cost.
PlannedTrajectory plan_minimum_derivative(const trajectory::MinimumDerivativeProblem& problem);

}  // namespace flatflight::planning

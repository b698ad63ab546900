#pragma once
// Waypoint file -> minimum-derivative trajectory (x, y, z and, when the file asks for it,
// yaw): the glue shared by `flatflight plan` and `flatflight fly`.
#include <string>

#include "flatflight/io/waypoints.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::cli {

struct PlannedTrajectory {
  trajectory::PiecewisePolynomial trajectory;  // 3 or 4 dimensions
  double cost = 0.0;                           // position cost, all axes
  int order = 4;
  bool durations_allocated = false;            // true: trapezoidal profile, not the file
};

// Errors from the solver are re-raised naming the file.
PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order);

const char* order_words(int order);

}  // namespace flatflight::cli

#pragma once
// Waypoint files for planning (schema in docs/formats.md), YAML or CSV, read into a
// WaypointFile that keeps every value's line for error messages, and turned into the
// minimum-derivative problem (trajectory/min_derivative.hpp) by make_waypoint_problem.
//
// CSV: a header naming the columns t (optional), x, y, z and yaw (optional), in any order,
// then one waypoint per row; t is the time the waypoint is reached (s), yaw in radians.
// YAML:
//   order: snap                 # acc | jerk | snap (a command-line --order overrides it)
//   boundary: {start: rest, end: rest}   # or "boundary: rest"; rest | free (default rest)
//   time_allocation: {max_speed: 2.0, max_acceleration: 2.0}   # when no times are given
//   yaw: {mode: waypoints, order: jerk}  # waypoints | face_travel | none; acc | jerk
//   waypoints:
//     - position: [0, 0, 1]
//       time: 0                 # all waypoints or none
//       velocity: [1, 0, ~]     # also acceleration, jerk; ~ leaves that axis free
//       yaw: 0.5
//     - [1, 0, 1]               # a bare position
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/yaw.hpp"

namespace flatflight::io {

// A fixed derivative at a waypoint: per axis a value, or nullopt to leave that axis free.
struct FixedDerivative {
  std::array<std::optional<double>, 3> axes;
  int line = 0;
};

struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<double> time;  // arrival time (s)
  // derivatives[r - 1]: r = 1 velocity, 2 acceleration, 3 jerk.
  std::array<std::optional<FixedDerivative>, 3> derivatives;
  std::optional<double> yaw;  // rad
  int line = 0;               // where the waypoint is written
  int time_line = 0;
  int yaw_line = 0;
};

enum class BoundaryKind {
  rest,  // derivatives 1..k-1 zero
  free,  // left to the optimiser (unless a waypoint fixes them)
};

struct Boundary {
  BoundaryKind kind = BoundaryKind::rest;
  bool given = false;  // written in the file (then waypoint values must agree with it)
  int line = 0;
};

enum class YawMode {
  none,         // position only (3-dimensional trajectory)
  waypoints,    // yaw fixed where a waypoint gives one, free elsewhere
  face_travel,  // yaw along the direction of horizontal travel
};

struct WaypointFile {
  std::string source;  // file name for messages
  std::vector<Waypoint> waypoints;
  std::optional<int> order;  // 2, 3, 4
  int order_line = 0;
  Boundary start, end;
  std::optional<double> max_speed, max_acceleration;  // for time allocation
  YawMode yaw_mode = YawMode::none;
  std::optional<int> yaw_order;  // 2 or 3
  int yaw_line = 0;

  bool has_times() const { return !waypoints.empty() && waypoints.front().time.has_value(); }
};

// "acc" (2), "jerk" (3), "snap" (4); InputError(field) otherwise.
int parse_order_name(const std::string& name, const std::string& field = "order");
std::string order_name(int order);

// Both throw InputError naming the field, the source and the line: empty or non-UTF-8 text,
// syntax errors, unknown keys or columns, wrong types, NaN/inf, fewer than 2 waypoints,
// times on some waypoints only, non-increasing times, duplicate consecutive waypoints
// without times, yaw given with yaw mode face_travel.
WaypointFile parse_waypoints_yaml(std::string_view text, const std::string& source = {});
WaypointFile parse_waypoints_csv(std::string_view text, const std::string& source = {});
// ".csv" is CSV, anything else YAML.
WaypointFile read_waypoints(const std::filesystem::path& path);

inline constexpr double kDefaultMaxSpeed = 2.0;         // m/s, time allocation
inline constexpr double kDefaultMaxAcceleration = 2.0;  // m/s^2, time allocation

struct WaypointProblem {
  trajectory::MinimumDerivativeProblem position;  // 3 axes
  YawMode yaw_mode = YawMode::none;
  trajectory::YawProblem yaw;  // when yaw_mode == waypoints (durations filled in)
  int yaw_order = 3;
  bool durations_allocated = false;  // true: from trapezoidal_durations, not the file
};

// The problem for `order` (2, 3, 4): durations from the times, or else from the trapezoidal
// heuristic; positions fixed at every waypoint; boundary derivatives 1..k-1 zero at a rest
// end; waypoint derivatives fixed per axis. Throws InputError with the file and line on
// contradictions: a derivative at or above the order fixed (a minimum-acceleration
// trajectory can fix position and velocity only), a value at an end that disagrees with a
// boundary written as rest.
WaypointProblem make_waypoint_problem(const WaypointFile& file, int order);

}  // namespace flatflight::io

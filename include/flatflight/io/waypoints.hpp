#pragma once
// Waypoint files for planning (schema in docs/formats.md), YAML or CSV, read into a
// WaypointFile that keeps every value's line for error messages. The planner turns one into
// a minimum-derivative problem (planning/waypoint_problem.hpp).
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
  kRest,  // derivatives 1..k-1 zero
  kFree,  // left to the optimiser (unless a waypoint fixes them)
};

struct Boundary {
  BoundaryKind kind = BoundaryKind::kRest;
  bool given = false;  // written in the file (then waypoint values must agree with it)
  int line = 0;
};

enum class YawMode {
  kNone,        // position only (3-dimensional trajectory)
  kWaypoints,   // yaw fixed where a waypoint gives one, free elsewhere
  kFaceTravel,  // yaw along the direction of horizontal travel
};

struct WaypointFile {
  std::string source;  // file name for messages
  std::vector<Waypoint> waypoints;
  std::optional<int> order;  // 2, 3, 4
  int order_line = 0;
  Boundary start, end;
  std::optional<double> max_speed, max_acceleration;  // for time allocation
  YawMode yaw_mode = YawMode::kNone;
  std::optional<int> yaw_order;  // 2 or 3
  int yaw_line = 0;

  bool has_times() const { return !waypoints.empty() && waypoints.front().time.has_value(); }
};

// Both throw InputError naming the field, the source and the line: empty or non-UTF-8 text,
// syntax errors, unknown keys or columns, wrong types, NaN/inf, fewer than 2 waypoints,
// times on some waypoints only, non-increasing times, duplicate consecutive waypoints
// without times, yaw given with yaw mode face_travel.
WaypointFile parse_waypoints_yaml(std::string_view text, const std::string& source = {});
WaypointFile parse_waypoints_csv(std::string_view text, const std::string& source = {});
// ".csv" is CSV, anything else YAML.
WaypointFile read_waypoints(const std::filesystem::path& path);

// The file's key for derivative r of a waypoint: "position", "velocity", "acceleration",
// "jerk" (r = 0..3), for field names in messages.
const char* derivative_key(int derivative);

// The checks both readers apply (at least 2 waypoints, times on all or none and
// increasing, no repeated waypoint without times, no yaw with yaw mode face_travel), for a
// WaypointFile built in code; InputError naming the field, the source and the line.
void validate(const WaypointFile& file);

}  // namespace flatflight::io

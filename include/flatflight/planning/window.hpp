#pragma once
// The narrow window: a rectangular opening whose short side is only a little more than the
// vehicle's body height, so that it can only be passed rolled.
//
// Geometry. The window has a centre C, a normal n (the direction of passage), the
// direction l of its long side (in its plane) and s = n x l along its short side; inner
// sides L (along l) and S (along s); the frame's thickness w along n, and its bars are
// frame_width wide in the plane. The four bars are oriented boxes around the opening.
//
// The passage. Through the frame the vehicle flies a constant-attitude parabola,
//   x(t) = X + v n t + a t^2 / 2,  a = (u1 / m) b3 - g e3 constant,
// exactly: the trajectory's full state (position, velocity, acceleration, jerk = 0) is
// fixed at the entry point, the crossing and the exit point, and the minimum-snap piece
// between two such states is the parabola itself (its snap and its cost are zero). So the
// attitude R_WB (from b3 and the yaw, the flatness construction) is constant while the box
// is in the frame, and the box's footprint only translates.
//   - b3 = cos(phi) u + sin(phi) (n x u), u the upright direction in the window's plane,
//     phi the roll about n. The yaw points b1 along n (n's heading).
//   - The thrust: by default the one that cancels the acceleration across the short side,
//     u1 = m g (e3 . s) / (b3 . s), so the box does not drift towards the short bars;
//     level flight (u1 = m g / (b3 . e3)) when that is worse or undefined. The acceleration
//     left over points along the long side: a drift that the crossing point X (moved along
//     l by half of it) centres in the opening.
//   - The box's half widths across the opening are its support radii along s and l; the
//     clearances are S/2 and L/2 minus them, minus half the drift over the time the box
//     overlaps the frame's thickness (|x(t) - C| . n <= w/2 + the box's support along n).
//   - The roll maximises the smallest of those clearances over |tilt| <= max_tilt (scan
//     and golden-section refinement); the speed is the slowest whose drift costs at most a
//     fifth of the static clearance (window_speeds orders the candidates).
//   - Entry and exit are where the centre is a handover distance beyond the frame's faces,
//     at least the box's circumradius + gap: beyond them, any attitude keeps the box clear
//     of the frame, which the corridors around the approach and the recovery enforce (the
//     bars are obstacles inflated by that much). Approach and recovery are straight run-ups
//     along the entry and exit velocity, long enough to reach the speed at
//     approach_acceleration.
//   - Impassable: the short side not more than the body height (no attitude passes), or no
//     roll within the tilt limit that keeps the gap: InputError("window.short_side" or
//     "window.long_side", with the numbers).
// Certification of the box against the bars along the planned trajectory is in planner.cpp
// (certified_clearance on the box's vertices).
#include <array>
#include <vector>

#include "flatflight/model/vehicle.hpp"
#include "flatflight/planning/world.hpp"

namespace flatflight::planning {

struct Window {
  Vector3d centre = Vector3d::Zero();
  Vector3d normal = Vector3d::UnitX();     // direction of passage (any length)
  Vector3d long_axis = Vector3d::UnitY();  // direction of the long side, perpendicular to normal
  double long_side = 0.0;                  // inner length along long_axis (m)
  double short_side = 0.0;                 // inner length across it (m)
  double thickness = 0.0;                  // frame depth along the normal (m), >= 0
  double frame_width = 0.1;                // width of each bar in the window's plane (m), > 0
  int after_waypoint = 0;  // passed between waypoints[after_waypoint] and the next one
};

struct WindowFrame {
  Vector3d n = Vector3d::UnitX(), l = Vector3d::UnitY(), s = Vector3d::UnitZ();  // s = n x l
  // 0, 1: the long bars at +s and -s; 2, 3: the short bars at +l and -l.
  std::array<OrientedBox, 4> bars;
};
// Validates: InputError("window.centre" / ".normal" / ".long_axis" (zero, or not
// perpendicular to the normal within 1e-6 rad) / ".long_side" / ".short_side" (long_side <
// short_side, non-positive) / ".thickness" / ".frame_width").
WindowFrame window_frame(const Window& window);

struct WindowPassageOptions {
  double gap = 0.005;  // m: the certified distance the vehicle's box keeps from the frame
  double max_tilt = 1.3089969389957472;  // rad (75 degrees), also capped by the vehicle's
  double speed = 0.0;                    // m/s: the passage speed; 0: chosen (window_speeds)
  double max_speed = 6.0;                // m/s: the fastest candidate (and the vehicle's max_speed)
  double approach_acceleration = 4.0;    // m/s^2: sets the run-up length v^2 / (2 a)
  double min_approach = 0.3;             // m
};

struct WindowPassage {
  double speed = 0.0;                             // m/s along n at the crossing
  double roll = 0.0;                              // rad, about n from the upright
  double tilt = 0.0;                              // rad, angle(b3, e3)
  double yaw = 0.0;                               // rad
  double thrust = 0.0;                            // u1, N
  Vector3d thrust_direction = Vector3d::UnitZ();  // b3
  Vector3d acceleration = Vector3d::Zero();       // m/s^2, constant through the passage
  Matrix3d attitude = Matrix3d::Identity();       // R_WB through the passage
  bool level_thrust = false;                 // true: level flight; false: no acceleration across s
  Vector3d crossing = Vector3d::Zero();      // X: where the centre crosses the window's plane
  double entry_time = 0.0, exit_time = 0.0;  // s, relative to the crossing (entry < 0 < exit)
  Vector3d entry = Vector3d::Zero(), exit = Vector3d::Zero();
  Vector3d entry_velocity = Vector3d::Zero(), exit_velocity = Vector3d::Zero();
  Vector3d approach = Vector3d::Zero(), recovery = Vector3d::Zero();  // run-up ends
  double approach_duration = 0.0, recovery_duration = 0.0;            // s
  double short_clearance = 0.0;                // m per side across s, attitude only (no drift)
  double long_clearance = 0.0;                 // m per side along l, attitude only
  double drift_short = 0.0, drift_long = 0.0;  // m, travel while the box is in the frame
  double predicted_clearance = 0.0;  // min(short - drift_short / 2, long - drift_long / 2)
  double handover = 0.0;             // m: centre distance from the frame's faces at entry and exit
  Vector3d crossing_velocity = Vector3d::Zero();  // speed * n
  // The centre at time t from the crossing: crossing + crossing_velocity t + a t^2 / 2.
  Vector3d position(double t) const {
    return crossing + crossing_velocity * t + 0.5 * acceleration * t * t;
  }
};

// The passage at `speed` (m/s, > 0), with entry and exit `handover_extra` (m, >= 0) beyond
// the box's circumradius + gap (or the clearance, whichever is larger) from the frame's faces.
// Throws InputError naming the window's field when no roll passes.
WindowPassage design_window_passage(const Window& window, const model::Vehicle& vehicle,
                                    double speed, double clearance, double handover_extra,
                                    const WindowPassageOptions& options = {});

// The passage speeds to try, best first (each a valid design; InputError as above when no
// roll passes at any speed).
std::vector<double> window_speeds(const Window& window, const model::Vehicle& vehicle,
                                  const WindowPassageOptions& options = {});

// The frame's bars as obstacles, inflated by max(clearance, box circumradius + gap), named
// "window.bars[i]".
std::vector<ConvexObstacle> window_obstacles(const Window& window, const model::Vehicle& vehicle,
                                             double clearance,
                                             const WindowPassageOptions& options = {});

}  // namespace flatflight::planning

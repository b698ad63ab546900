#pragma once
// Minimum-snap trajectories that are provably collision-free over their whole duration, and
// the certified minimum clearance of a trajectory.
//
// The trajectory goes through the vertices of a route (a path whose segments each have a
// safe flight corridor, corridor.hpp). Piece i lies on segment s(i) of the route: its two
// waypoints are points of that segment, so they lie in the segment's corridor. After each
// minimum-snap solve, every piece's Bernstein control points are tested against its
// corridor: all inside means the whole piece is inside (the convex hull property), hence
// keeps every obstacle at its inflation. A piece with a control point outside is split at
// the midpoint of its two waypoints (a point of the same segment, in the same corridor) into
// two pieces of half its duration, and the trajectory is solved again. As pieces shorten,
// a minimum-snap piece approaches its chord, which the corridor holds with the path's slack
// to spare, so the splitting ends; it is bounded by max_pieces and max_rounds.
//
// Segments marked as passages (no corridor: the window's constant-attitude parabola) are
// never split; what keeps them clear is certified separately (window.hpp).
//
// The clearance is computed by branch and bound over the pieces, on the same two facts: a
// (sub)piece's control polygon bounds it (de Casteljau halves it), GJK's lower bound bounds
// the distance from that polygon's hull to an obstacle, and the exact distance at the
// subpiece's midpoint time is attained. It stops when the smallest lower bound is within
// `tolerance` of the smallest attained distance, so the true minimum lies in [lower, upper].
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "flatflight/planning/corridor.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::planning {

struct RouteVertex {
  Vector3d position = Vector3d::Zero();
  // Derivatives 1..3 (velocity, acceleration, jerk) fixed at this vertex (all axes); free
  // at interior vertices and rest (zero) at the first and the last unless fixed.
  std::array<std::optional<Vector3d>, 3> fixed;
};

struct RouteSegment {
  int corridor = -1;      // index in Route::corridors; -1: a passage (never split)
  double duration = 0.0;  // s; 0: allocated (trapezoidal, from max_speed, max_acceleration)
  bool scaled = true;     // SafeTrajectoryOptions::allocated_scale applies to it
};

struct Route {
  std::vector<RouteVertex> vertices;   // >= 2
  std::vector<RouteSegment> segments;  // vertices.size() - 1
  std::vector<Corridor> corridors;
};

struct SafeTrajectoryOptions {
  double max_speed = 2.0;         // m/s, trapezoidal allocation of a segment's duration
  double max_acceleration = 2.0;  // m/s^2
  double allocated_scale = 1.0;   // multiplies the duration of every `scaled` segment
  int max_pieces = 4000;
  int max_rounds = 40;
};

struct SafeTrajectory {
  trajectory::PiecewisePolynomial position;  // 3 axes, degree 7 (minimum snap)
  std::vector<int> piece_segment;            // route segment of each piece
  // Certified corridor margin of each piece (min over faces of offset - n.b over its
  // control points, m; >= 0 when inside); 0 for passage pieces.
  std::vector<double> piece_margin;
  std::vector<int> vertex_waypoint;  // the trajectory waypoint of each route vertex
  bool certified = false;            // every corridor piece inside its corridor
  int rounds = 0;                    // solves (one per round)
  double min_margin = 0.0;           // smallest piece_margin over corridor pieces
};

// Throws InputError("route", ...) on a malformed route (sizes, a corridor index, a
// non-positive fixed duration); InputError("constraints") from the solver.
SafeTrajectory plan_safe_trajectory(const Route& route, const SafeTrajectoryOptions& options = {});

struct ClearanceBound {
  double lower = 0.0;  // certified: the distance never falls below it (m)
  double upper = 0.0;  // attained at `time` (m)
  double time = 0.0;   // s
  int obstacle = -1;   // the obstacle that attains `upper` (-1: none within range)
  long nodes = 0;      // subpieces examined
};

// min over the listed pieces' times and the listed obstacles of the distance between the
// body and the obstacle. The body is the point p(t) itself (body_offsets empty) or the
// convex hull of p(t) + body_offsets[j] (a box of fixed attitude: its 8 vertices relative to
// the centre). Distances beyond `cap` are reported as cap (nothing closer than cap).
ClearanceBound certified_clearance(const trajectory::PiecewisePolynomial& position,
                                   std::span<const int> pieces, const ObstacleSet& obstacles,
                                   std::span<const int> obstacle_ids,
                                   std::span<const Vector3d> body_offsets = {},
                                   double tolerance = 1e-4, double cap = 1e3,
                                   long max_nodes = 100'000);

}  // namespace flatflight::planning

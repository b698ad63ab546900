#pragma once
// The world a flight is planned in: its bounds, convex obstacles (axis-aligned boxes and
// polytopes given by half-spaces), and the vehicle's collision shapes.
//
// Planning is for a point in flat space (the lecture: obstacles mapped onto the flat
// outputs' space): the vehicle's centre keeps a distance `inflation` from each obstacle,
// the clearance (at least the vehicle's radius), so the sphere of the vehicle's radius keeps
// clearance - radius from it. Each obstacle is kept exactly (a box as a box, a polytope as
// its vertices), not as an inflated shape: every query measures the true Euclidean distance
// to the obstacle and compares it with the inflation. The bounds hold the vehicle: its
// centre stays in the bounds shrunk by its radius.
#include <string>
#include <variant>
#include <vector>

#include "flatflight/model/vehicle.hpp"
#include "flatflight/planning/geometry.hpp"

namespace flatflight::planning {

// {x : faces[i].normal . x <= faces[i].offset for every i}; normals need not be unit.
// Unbounded polytopes (a single half-space: a slanted floor) are allowed: only their part
// near the bounds matters.
struct Polytope {
  std::vector<HalfSpace> faces;
};

using Obstacle = std::variant<AlignedBox, Polytope>;

struct World {
  AlignedBox bounds;
  std::vector<Obstacle> obstacles;
};

// Throws InputError naming "bounds" or "obstacles[i]" (".faces[j]" for a bad face): bounds
// not finite or with min >= max on an axis, a box with min > max, a face with a zero or
// non-finite normal, an empty polytope, an obstacle with no point in the bounds.
void validate(const World& world);

// The vehicle's collision shapes, body frame, centred on the centre of mass.
struct VehicleShape {
  double radius = 0.0;  // the planning sphere: VehicleParams::radius
  // The oriented box for windows: along b1 and b2 the arm span, the extent of the rotor
  // discs (max_i |r_i . b_k| + rotor_radius), along b3 half the body height.
  Vector3d box_half_extents = Vector3d::Zero();
  double box_circumradius() const { return box_half_extents.norm(); }
};
// Throws InputError("vehicle.radius" / "vehicle.body_height") when the vehicle has none.
VehicleShape vehicle_shape(const model::Vehicle& vehicle);

// A convex obstacle prepared for distance queries.
struct ConvexObstacle {
  std::string name;                // "obstacles[3]", "window.bars[1]": for messages
  int source = -1;                 // index in World::obstacles, -1 for others (window bars)
  std::vector<Vector3d> vertices;  // the shape (a polytope clipped to a box around the bounds)
  std::vector<HalfSpace> faces;    // unit normals (a polytope's own faces, unclipped)
  AlignedBox aabb;                 // of the vertices
  double inflation = 0.0;          // the distance the vehicle's centre keeps from it (m)
  bool is_box = false;             // an AlignedBox (== aabb): closed-form distances
};

// Axis-aligned box obstacles and oriented-box obstacles as ConvexObstacle.
ConvexObstacle make_obstacle(const AlignedBox& box, double inflation, std::string name);
ConvexObstacle make_obstacle(const OrientedBox& box, double inflation, std::string name);

// The validated world's obstacles, each to be kept at `clearance`, and the region the
// vehicle's centre may use (the bounds shrunk by the vehicle's radius).
class ObstacleSet {
 public:
  ObstacleSet() = default;
  // Throws as validate() does; "clearance" when clearance < vehicle_radius or not finite;
  // "bounds" when the bounds shrunk by the vehicle's radius are empty.
  ObstacleSet(const World& world, double clearance, double vehicle_radius);

  void add(ConvexObstacle obstacle) { obstacles_.push_back(std::move(obstacle)); }
  const std::vector<ConvexObstacle>& obstacles() const { return obstacles_; }
  int size() const { return static_cast<int>(obstacles_.size()); }
  const AlignedBox& region() const { return region_; }  // where the centre may be
  const AlignedBox& bounds() const { return bounds_; }  // the world's bounds
  double clearance() const { return clearance_; }

  // Exact Euclidean distance from p to obstacle k (0 inside).
  double distance(const Vector3d& p, int k) const;
  // A lower bound of the distance from p to obstacle k, cheap (face separations).
  double distance_lower_bound(const Vector3d& p, int k) const;

  struct Nearest {
    int obstacle = -1;        // -1: no obstacle
    double margin = 1e300;    // distance - inflation of that obstacle (< 0: too close)
    double distance = 1e300;  // to that obstacle
  };
  // The obstacle with the smallest distance - inflation from p.
  Nearest nearest(const Vector3d& p) const;
  // True when every point of the segment a b keeps inflation + extra from every obstacle
  // (certified: GJK lower bounds) and lies in region().
  bool segment_clear(const Vector3d& a, const Vector3d& b, double extra) const;

 private:
  std::vector<ConvexObstacle> obstacles_;
  AlignedBox bounds_, region_;
  double clearance_ = 0.0;
};

}  // namespace flatflight::planning

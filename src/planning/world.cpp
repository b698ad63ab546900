#include "flatflight/planning/world.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::planning {
namespace {

std::string obstacle_field(std::size_t i) {
  return "obstacles[" + std::to_string(i) + "]";
}

bool finite(const Vector3d& v) {
  return v.allFinite();
}

// Obstacles only matter up to this far outside the bounds: a polytope is clipped to the
// bounds grown by it, which changes no distance below it for points inside the bounds.
double clip_margin(const AlignedBox& bounds, double clearance) {
  return std::max({1.0, 4.0 * clearance, 0.1 * bounds.size().maxCoeff()});
}

// Unit faces of a polytope; throws on a zero or non-finite normal or offset.
std::vector<HalfSpace> unit_faces(const Polytope& polytope, const std::string& field) {
  if (polytope.faces.empty()) throw InputError(field, "a polytope needs at least one face");
  std::vector<HalfSpace> faces;
  for (std::size_t j = 0; j < polytope.faces.size(); ++j) {
    const HalfSpace& f = polytope.faces[j];
    const std::string face_field = field + ".faces[" + std::to_string(j) + "]";
    if (!finite(f.normal) || !std::isfinite(f.offset)) {
      throw InputError(face_field, "normal and offset must be finite numbers");
    }
    const double norm = f.normal.norm();
    if (!(norm > 1e-12 * std::max(1.0, std::abs(f.offset)))) {
      throw InputError(face_field, "the normal is zero");
    }
    faces.push_back({f.normal / norm, f.offset / norm});
  }
  return faces;
}

// Vertices of {faces} intersected with the box `clip`: every feasible intersection of three
// planes (the polytopes here have a handful of faces).
std::vector<Vector3d> polytope_vertices(const std::vector<HalfSpace>& faces,
                                        const AlignedBox& clip) {
  std::vector<HalfSpace> all = faces;
  for (int d = 0; d < 3; ++d) {
    all.push_back({Vector3d::Unit(d), clip.max[d]});
    all.push_back({-Vector3d::Unit(d), -clip.min[d]});
  }
  const double scale = std::max(clip.min.cwiseAbs().maxCoeff(), clip.max.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * std::max(1.0, scale);
  std::vector<Vector3d> vertices;
  const std::size_t m = all.size();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        Matrix3d A;
        A.row(0) = all[i].normal.transpose();
        A.row(1) = all[j].normal.transpose();
        A.row(2) = all[k].normal.transpose();
        const double det = A.determinant();
        if (std::abs(det) < 1e-10) continue;
        const Vector3d x =
            A.partialPivLu().solve(Vector3d(all[i].offset, all[j].offset, all[k].offset));
        bool inside = x.allFinite();
        for (std::size_t f = 0; f < m && inside; ++f) {
          inside = all[f].normal.dot(x) <= all[f].offset + tol;
        }
        if (!inside) continue;
        bool duplicate = false;
        for (const Vector3d& v : vertices) duplicate = duplicate || (v - x).norm() <= tol;
        if (!duplicate) vertices.push_back(x);
      }
    }
  }
  return vertices;
}

double box_distance_to(const ConvexObstacle& o, const Vector3d& p) {
  return point_box_distance(p, o.aabb);
}

}  // namespace

void validate(const World& world) {
  const AlignedBox& b = world.bounds;
  if (!finite(b.min) || !finite(b.max)) throw InputError("bounds", "must be finite numbers");
  for (int d = 0; d < 3; ++d) {
    if (!(b.min[d] < b.max[d])) {
      throw InputError("bounds", "min must be below max on every axis (axis " + std::to_string(d) +
                                     ": " + format_number(b.min[d]) +
                                     " >= " + format_number(b.max[d]) + ")");
    }
  }
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const std::string field = obstacle_field(i);
    if (const auto* box = std::get_if<AlignedBox>(&world.obstacles[i])) {
      if (!finite(box->min) || !finite(box->max)) {
        throw InputError(field, "min and max must be finite numbers");
      }
      if ((box->min.array() > box->max.array()).any()) {
        throw InputError(field, "min must not exceed max on any axis");
      }
      if (box_box_distance(*box, b) > 0.0) {
        throw InputError(field, "the box lies entirely outside the bounds");
      }
    } else {
      const auto faces = unit_faces(std::get<Polytope>(world.obstacles[i]), field);
      if (polytope_vertices(faces, b).empty()) {
        throw InputError(field, "the polytope has no point inside the bounds (empty, or outside)");
      }
    }
  }
}

VehicleShape vehicle_shape(const model::Vehicle& vehicle) {
  const model::VehicleParams& p = vehicle.params();
  if (!(p.radius > 0.0)) throw InputError("vehicle.radius", "planning needs the vehicle's radius");
  if (!(p.body_height > 0.0)) {
    throw InputError("vehicle.body_height", "planning needs the vehicle's body height");
  }
  VehicleShape s;
  s.radius = p.radius;
  double ex = 0.0, ey = 0.0;
  for (const model::Rotor& r : p.rotors) {
    ex = std::max(ex, std::abs(r.position_B.x()));
    ey = std::max(ey, std::abs(r.position_B.y()));
  }
  s.box_half_extents = Vector3d(ex + p.rotor_radius, ey + p.rotor_radius, 0.5 * p.body_height);
  return s;
}

ConvexObstacle make_obstacle(const OrientedBox& box, double inflation, std::string name) {
  ConvexObstacle o;
  o.name = std::move(name);
  const auto v = box.vertices();
  o.vertices.assign(v.begin(), v.end());
  for (int d = 0; d < 3; ++d) {
    const Vector3d n = box.axes.col(d);
    o.faces.push_back({n, n.dot(box.centre) + box.half_extents[d]});
    o.faces.push_back({-n, -n.dot(box.centre) + box.half_extents[d]});
  }
  o.aabb = bounding_box(o.vertices);
  o.inflation = inflation;
  return o;
}

ConvexObstacle make_obstacle(const AlignedBox& box, double inflation, std::string name) {
  ConvexObstacle o =
      make_obstacle(OrientedBox{box.centre(), Matrix3d::Identity(), 0.5 * box.size()}, inflation,
                    std::move(name));
  // The box's own corners and faces, not the centre +- half size (which can differ by ulps).
  const auto v = box.vertices();
  o.vertices.assign(v.begin(), v.end());
  for (int d = 0; d < 3; ++d) {
    o.faces[static_cast<std::size_t>(2 * d)].offset = box.max[d];
    o.faces[static_cast<std::size_t>(2 * d + 1)].offset = -box.min[d];
  }
  o.aabb = box;
  o.is_box = true;
  return o;
}

ObstacleSet::ObstacleSet(const World& world, double clearance, double vehicle_radius) {
  validate(world);
  if (!std::isfinite(clearance) || !(clearance >= vehicle_radius)) {
    throw InputError("clearance", "must be at least the vehicle's radius " +
                                      format_number(vehicle_radius) + " m (got " +
                                      format_number(clearance) + ")");
  }
  clearance_ = clearance;
  bounds_ = world.bounds;
  region_ = {world.bounds.min.array() + vehicle_radius, world.bounds.max.array() - vehicle_radius};
  if ((region_.min.array() >= region_.max.array()).any()) {
    throw InputError("bounds",
                     "too small for the vehicle's radius " + format_number(vehicle_radius) + " m");
  }
  const double margin = clip_margin(world.bounds, clearance);
  const AlignedBox clip{world.bounds.min.array() - margin, world.bounds.max.array() + margin};
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const std::string name = obstacle_field(i);
    if (const auto* box = std::get_if<AlignedBox>(&world.obstacles[i])) {
      obstacles_.push_back(make_obstacle(*box, clearance, name));
    } else {
      ConvexObstacle o;
      o.name = name;
      o.faces = unit_faces(std::get<Polytope>(world.obstacles[i]), name);
      o.vertices = polytope_vertices(o.faces, clip);
      o.aabb = bounding_box(o.vertices);
      o.inflation = clearance;
      obstacles_.push_back(std::move(o));
    }
    obstacles_.back().source = static_cast<int>(i);
  }
}

double ObstacleSet::distance(const Vector3d& p, int k) const {
  const ConvexObstacle& o = obstacles_[static_cast<std::size_t>(k)];
  if (o.is_box) return box_distance_to(o, p);
  return hull_distance(std::span<const Vector3d>(&p, 1), o.vertices).distance;
}

double ObstacleSet::distance_lower_bound(const Vector3d& p, int k) const {
  const ConvexObstacle& o = obstacles_[static_cast<std::size_t>(k)];
  if (o.is_box) return box_distance_to(o, p);
  // Every point y of the obstacle has n.y <= d, so |p - y| >= n.p - d for each unit face.
  double lower = point_box_distance(p, o.aabb);
  for (const HalfSpace& f : o.faces) lower = std::max(lower, f.normal.dot(p) - f.offset);
  return lower;
}

ObstacleSet::Nearest ObstacleSet::nearest(const Vector3d& p) const {
  Nearest best;
  for (int k = 0; k < size(); ++k) {
    const ConvexObstacle& o = obstacles_[static_cast<std::size_t>(k)];
    // The box distance is a lower bound: skip what cannot beat the best margin.
    if (point_box_distance(p, o.aabb) - o.inflation >= best.margin) continue;
    const double d = distance(p, k);
    if (d - o.inflation < best.margin) best = {k, d - o.inflation, d};
  }
  return best;
}

bool ObstacleSet::segment_clear(const Vector3d& a, const Vector3d& b, double extra) const {
  if (!region_.contains(a) || !region_.contains(b)) return false;
  const Vector3d ends[2] = {a, b};
  const AlignedBox box{a.cwiseMin(b), a.cwiseMax(b)};
  for (const ConvexObstacle& o : obstacles_) {
    const double need = o.inflation + extra;
    if (box_box_distance(box, o.aabb) >= need) continue;
    if (hull_distance(ends, o.vertices).lower_bound < need) return false;
  }
  return true;
}

}  // namespace flatflight::planning

#pragma once
// Convex geometry for planning in flat space: half-spaces, axis-aligned and oriented boxes,
// the distance between the convex hulls of two point sets with a certified lower bound
// (GJK [Gil88], closest points on a simplex after [Eri05] ch. 5), and the Bernstein control
// points of a polynomial piece, whose convex hull contains the piece [Far12].
//
// Everything that certifies (a corridor, a clearance, the window check) rests on two facts:
// a polynomial piece lies in the convex hull of its Bernstein control points, and GJK's
// lower bound w.v/|v| holds for every pair of points of the two hulls (w minimises z.v over
// the Minkowski difference). Rounding is to nearest: bounds can be off by ulps of the
// coordinates, far below the millimetres that matter here.
#include <Eigen/Core>
#include <array>
#include <span>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::planning {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// {x : normal . x <= offset}; planning keeps normals of unit length.
struct HalfSpace {
  Vector3d normal = Vector3d::UnitZ();
  double offset = 0.0;
};

struct AlignedBox {
  Vector3d min = Vector3d::Zero();
  Vector3d max = Vector3d::Zero();
  Vector3d centre() const { return 0.5 * (min + max); }
  Vector3d size() const { return max - min; }
  bool contains(const Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  std::array<Vector3d, 8> vertices() const;
};

// centre + axes * u for |u_i| <= half_extents_i; axes orthonormal (columns).
struct OrientedBox {
  Vector3d centre = Vector3d::Zero();
  Matrix3d axes = Matrix3d::Identity();
  Vector3d half_extents = Vector3d::Zero();
  std::array<Vector3d, 8> vertices() const;
  // Half the box's width along a unit direction: sum_i e_i |axis_i . direction|.
  double support_radius(const Vector3d& direction) const;
};

// Exact Euclidean distances (0 when touching or overlapping).
double point_box_distance(const Vector3d& p, const AlignedBox& box);
double box_box_distance(const AlignedBox& a, const AlignedBox& b);
// The smallest axis-aligned box holding the points (non-empty span).
AlignedBox bounding_box(std::span<const Vector3d> points);

struct HullDistance {
  double distance = 0.0;                // |point_a - point_b|: attained, so an upper bound
  double lower_bound = 0.0;             // certified: no two points of the hulls are closer
  Vector3d point_a = Vector3d::Zero();  // in hull(a)
  Vector3d point_b = Vector3d::Zero();  // in hull(b)
  int iterations = 0;
};

// Distance between conv(a) and conv(b) (both non-empty), converged until distance and
// lower bound agree to 1e-12 relative or stop improving; 0 for overlapping hulls.
HullDistance hull_distance(std::span<const Vector3d> a, std::span<const Vector3d> b);

// Bernstein control points of a 3-axis polynomial piece on its whole duration; piece
// degrees up to kMaxBernsteinDegree.
inline constexpr int kMaxBernsteinDegree = 11;
struct ControlPolygon {
  int count = 0;  // degree + 1
  std::array<Vector3d, kMaxBernsteinDegree + 1> points;
  std::span<const Vector3d> span() const {
    return {points.data(), static_cast<std::size_t>(count)};
  }
};
// Axes first_axis .. first_axis + 2 of the trajectory's piece.
ControlPolygon control_polygon(const trajectory::PiecewisePolynomial& trajectory, int piece,
                               int first_axis = 0);
// de Casteljau at u = 1/2: the control polygons of the two halves (same curve).
void split_control_polygon(const ControlPolygon& whole, ControlPolygon& left,
                           ControlPolygon& right);

}  // namespace flatflight::planning

#pragma once
// Safe flight corridors [Liu17]: a convex polytope around each path segment that keeps
// every obstacle at its inflation.
//
// The faces, for a segment a b: the region's six faces, then, for the obstacles nearest
// first, one face per obstacle that no earlier face already keeps away: the plane through
// the obstacle's point closest to the segment (GJK), normal to the closest-point direction,
// moved towards the segment by the obstacle's inflation. The plane supports the obstacle
// (its offset is the obstacle's exact support in that direction, taken over its vertices),
// so for every x in the corridor and y in the obstacle, |x - y| >= n.(y - x) >= inflation.
// An obstacle counts as kept away by a face when all of it lies at least its inflation
// beyond that face. Every obstacle is thus either given a face or kept away by one: the
// corridor keeps every obstacle at its inflation, exactly. The segment lies in the corridor
// with the margin its path had (distance - inflation, at least the path's slack).
#include <vector>

#include "flatflight/planning/world.hpp"

namespace flatflight::planning {

struct Corridor {
  std::vector<HalfSpace> faces;  // unit normals
  std::vector<int> obstacle;     // per face: the obstacle it keeps away, -1 for the region
  Vector3d a = Vector3d::Zero(), b = Vector3d::Zero();  // the segment it was grown around

  // max over faces of n.p - offset: <= 0 inside.
  double violation(const Vector3d& p) const;
  // min over faces of offset - max over the points of n.p: >= 0 when conv(points) is inside.
  double margin(std::span<const Vector3d> points) const;
};

Corridor build_corridor(const ObstacleSet& obstacles, const Vector3d& a, const Vector3d& b);

}  // namespace flatflight::planning

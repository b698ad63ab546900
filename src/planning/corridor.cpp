#include "flatflight/planning/corridor.hpp"

#include <algorithm>
#include <limits>

namespace flatflight::planning {
namespace {

// The smallest n.v over the obstacle: its support towards -n.
double lowest(const ConvexObstacle& o, const Vector3d& n) {
  double m = std::numeric_limits<double>::infinity();
  for (const Vector3d& v : o.vertices) m = std::min(m, n.dot(v));
  return m;
}

bool kept_away(const ConvexObstacle& o, const HalfSpace& f) {
  return lowest(o, f.normal) >= f.offset + o.inflation;
}

}  // namespace

double Corridor::violation(const Vector3d& p) const {
  double v = -std::numeric_limits<double>::infinity();
  for (const HalfSpace& f : faces) v = std::max(v, f.normal.dot(p) - f.offset);
  return v;
}

double Corridor::margin(std::span<const Vector3d> points) const {
  double m = std::numeric_limits<double>::infinity();
  for (const HalfSpace& f : faces) {
    double top = -std::numeric_limits<double>::infinity();
    for (const Vector3d& p : points) top = std::max(top, f.normal.dot(p));
    m = std::min(m, f.offset - top);
  }
  return m;
}

Corridor build_corridor(const ObstacleSet& obstacles, const Vector3d& a, const Vector3d& b) {
  Corridor c;
  c.a = a;
  c.b = b;
  const AlignedBox& region = obstacles.region();
  for (int d = 0; d < 3; ++d) {
    c.faces.push_back({Vector3d::Unit(d), region.max[d]});
    c.obstacle.push_back(-1);
    c.faces.push_back({-Vector3d::Unit(d), -region.min[d]});
    c.obstacle.push_back(-1);
  }
  struct Candidate {
    double distance;
    int k;
    Vector3d on_segment, on_obstacle;
  };
  std::vector<Candidate> candidates;
  const Vector3d ends[2] = {a, b};
  for (int k = 0; k < obstacles.size(); ++k) {
    const ConvexObstacle& o = obstacles.obstacles()[static_cast<std::size_t>(k)];
    bool away = false;
    for (const HalfSpace& f : c.faces) away = away || kept_away(o, f);
    if (away) continue;
    const HullDistance h = hull_distance(ends, o.vertices);
    candidates.push_back({h.distance, k, h.point_a, h.point_b});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.distance < y.distance || (x.distance == y.distance && x.k < y.k);
  });
  for (const Candidate& cand : candidates) {
    const ConvexObstacle& o = obstacles.obstacles()[static_cast<std::size_t>(cand.k)];
    bool away = false;
    for (const HalfSpace& f : c.faces) away = away || kept_away(o, f);
    if (away) continue;
    Vector3d n = cand.on_obstacle - cand.on_segment;
    if (!(n.norm() > 0.0)) n = o.aabb.centre() - 0.5 * (a + b);  // touching: any direction
    n.normalize();
    c.faces.push_back({n, lowest(o, n) - o.inflation});
    c.obstacle.push_back(cand.k);
  }
  return c;
}

}  // namespace flatflight::planning

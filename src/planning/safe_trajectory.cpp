#include "flatflight/planning/safe_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/time_allocation.hpp"

namespace flatflight::planning {
namespace {

constexpr int kSnap = 4;

struct Piece {
  int segment = 0;
  double u0 = 0.0, u1 = 1.0;  // fractions of the segment
  double duration = 0.0;
};

Vector3d point_on(const Route& route, int segment, double u) {
  const Vector3d& a = route.vertices[static_cast<std::size_t>(segment)].position;
  const Vector3d& b = route.vertices[static_cast<std::size_t>(segment + 1)].position;
  if (u <= 0.0) return a;
  if (u >= 1.0) return b;
  return a + u * (b - a);
}

void check_route(const Route& route) {
  if (route.vertices.size() < 2) throw InputError("route", "needs at least two vertices");
  if (route.segments.size() + 1 != route.vertices.size()) {
    throw InputError("route", "needs one segment per pair of consecutive vertices");
  }
  for (std::size_t s = 0; s < route.segments.size(); ++s) {
    const RouteSegment& seg = route.segments[s];
    if (seg.corridor >= static_cast<int>(route.corridors.size())) {
      throw InputError("route", "segment " + std::to_string(s) + " names a missing corridor");
    }
    if (!std::isfinite(seg.duration) || seg.duration < 0.0) {
      throw InputError("route", "segment " + std::to_string(s) + " has a bad duration");
    }
    if ((route.vertices[s + 1].position - route.vertices[s].position).norm() == 0.0) {
      throw InputError("route", "segment " + std::to_string(s) + " has zero length");
    }
  }
}

}  // namespace

SafeTrajectory plan_safe_trajectory(const Route& route, const SafeTrajectoryOptions& options) {
  check_route(route);
  const int segments = static_cast<int>(route.segments.size());
  Eigen::MatrixXd vertices(3, segments + 1);
  for (int v = 0; v <= segments; ++v)
    vertices.col(v) = route.vertices[static_cast<std::size_t>(v)].position;
  const std::vector<double> allocated =
      trajectory::trapezoidal_durations(vertices, options.max_speed, options.max_acceleration);
  std::vector<Piece> pieces;
  for (int s = 0; s < segments; ++s) {
    const RouteSegment& seg = route.segments[static_cast<std::size_t>(s)];
    const double base = seg.duration > 0.0 ? seg.duration : allocated[static_cast<std::size_t>(s)];
    pieces.push_back({s, 0.0, 1.0, seg.scaled ? base * options.allocated_scale : base});
  }

  SafeTrajectory out;
  std::vector<std::uint8_t> split;
  for (int round = 1; round <= options.max_rounds; ++round) {
    const int n = static_cast<int>(pieces.size());
    Eigen::MatrixXd waypoints(3, n + 1);
    std::vector<double> durations(static_cast<std::size_t>(n));
    out.vertex_waypoint.assign(route.vertices.size(), -1);
    for (int i = 0; i < n; ++i) {
      const Piece& p = pieces[static_cast<std::size_t>(i)];
      waypoints.col(i) = point_on(route, p.segment, p.u0);
      durations[static_cast<std::size_t>(i)] = p.duration;
      if (p.u0 == 0.0) out.vertex_waypoint[static_cast<std::size_t>(p.segment)] = i;
    }
    waypoints.col(n) = route.vertices.back().position;
    out.vertex_waypoint.back() = n;
    trajectory::MinimumDerivativeProblem problem(kSnap, waypoints, durations);
    for (std::size_t v = 0; v < route.vertices.size(); ++v) {
      for (int r = 1; r <= 3; ++r) {
        const auto& value = route.vertices[v].fixed[static_cast<std::size_t>(r - 1)];
        if (value) problem.fix(out.vertex_waypoint[v], r, *value);
      }
    }
    out.position = trajectory::solve_minimum_derivative(problem).trajectory;
    out.rounds = round;

    out.piece_segment.assign(static_cast<std::size_t>(n), 0);
    out.piece_margin.assign(static_cast<std::size_t>(n), 0.0);
    split.assign(static_cast<std::size_t>(n), 0);
    int splits = 0;
    out.min_margin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const Piece& p = pieces[static_cast<std::size_t>(i)];
      out.piece_segment[static_cast<std::size_t>(i)] = p.segment;
      const int c = route.segments[static_cast<std::size_t>(p.segment)].corridor;
      if (c < 0) continue;
      const ControlPolygon polygon = control_polygon(out.position, i);
      const double m = route.corridors[static_cast<std::size_t>(c)].margin(polygon.span());
      out.piece_margin[static_cast<std::size_t>(i)] = m;
      out.min_margin = std::min(out.min_margin, m);
      if (m < 0.0) {
        split[static_cast<std::size_t>(i)] = 1;
        ++splits;
      }
    }
    if (!std::isfinite(out.min_margin)) out.min_margin = 0.0;
    if (splits == 0) {
      out.certified = true;
      return out;
    }
    if (n + splits > options.max_pieces || round == options.max_rounds) break;
    std::vector<Piece> next;
    next.reserve(static_cast<std::size_t>(n + splits));
    for (int i = 0; i < n; ++i) {
      const Piece& p = pieces[static_cast<std::size_t>(i)];
      if (!split[static_cast<std::size_t>(i)]) {
        next.push_back(p);
        continue;
      }
      const double um = 0.5 * (p.u0 + p.u1);
      next.push_back({p.segment, p.u0, um, 0.5 * p.duration});
      next.push_back({p.segment, um, p.u1, 0.5 * p.duration});
    }
    pieces = std::move(next);
  }
  out.certified = false;
  return out;
}

namespace {

struct Node {
  ControlPolygon polygon;
  double t0 = 0.0, t1 = 0.0;  // global times
  int piece = 0;
  double lower = 0.0;
};

struct NodeOrder {
  bool operator()(const Node& a, const Node& b) const { return a.lower > b.lower; }
};

}  // namespace

ClearanceBound certified_clearance(const trajectory::PiecewisePolynomial& position,
                                   std::span<const int> pieces, const ObstacleSet& obstacles,
                                   std::span<const int> obstacle_ids,
                                   std::span<const Vector3d> body_offsets, double tolerance,
                                   double cap, long max_nodes) {
  ClearanceBound out;
  out.lower = out.upper = cap;
  if (pieces.empty() || obstacle_ids.empty()) return out;
  const std::vector<Vector3d> centre_only{Vector3d::Zero()};
  const std::span<const Vector3d> offsets =
      body_offsets.empty() ? std::span<const Vector3d>(centre_only) : body_offsets;
  const AlignedBox offset_box = bounding_box(offsets);
  std::vector<Vector3d> hull;
  hull.reserve(static_cast<std::size_t>(kMaxBernsteinDegree + 1) * offsets.size());

  double upper = cap;
  double upper_time = 0.0;
  int upper_obstacle = -1;
  // Attained distance at time t: updates the upper bound.
  const auto sample = [&](double t) {
    const Eigen::VectorXd p = position.evaluate(t);
    const Vector3d c(p[0], p[1], p[2]);
    hull.clear();
    for (const Vector3d& o : offsets) hull.push_back(c + o);
    const AlignedBox body{c + offset_box.min, c + offset_box.max};
    for (int k : obstacle_ids) {
      const ConvexObstacle& ob = obstacles.obstacles()[static_cast<std::size_t>(k)];
      if (box_box_distance(body, ob.aabb) >= upper) continue;
      const double d = (body_offsets.empty() && ob.is_box)
                           ? point_box_distance(c, ob.aabb)
                           : hull_distance(hull, ob.vertices).distance;
      if (d < upper) {
        upper = d;
        upper_time = t;
        upper_obstacle = k;
      }
    }
  };
  // Certified lower bound of the distance over the node's time span.
  const auto bound = [&](const Node& node) {
    hull.clear();
    for (int j = 0; j < node.polygon.count; ++j) {
      for (const Vector3d& o : offsets)
        hull.push_back(node.polygon.points[static_cast<std::size_t>(j)] + o);
    }
    const AlignedBox box = bounding_box(hull);
    double lower = upper;  // obstacles skipped below cannot bring the minimum under `upper`
    for (int k : obstacle_ids) {
      const ConvexObstacle& ob = obstacles.obstacles()[static_cast<std::size_t>(k)];
      if (box_box_distance(box, ob.aabb) >= lower) continue;
      lower = std::min(lower, hull_distance(hull, ob.vertices).lower_bound);
    }
    return lower;
  };

  std::priority_queue<Node, std::vector<Node>, NodeOrder> open;
  for (int i : pieces) {
    const double t0 = position.start_time(i), t1 = t0 + position.duration(i);
    sample(t0);
    sample(0.5 * (t0 + t1));
  }
  sample(position.start_time(pieces.back()) + position.duration(pieces.back()));
  double discarded = cap;  // smallest lower bound of the nodes dropped as unable to improve
  const auto consider = [&](Node& node) {
    node.lower = bound(node);
    ++out.nodes;
    if (node.lower < upper - tolerance) {
      open.push(node);
    } else {
      discarded = std::min(discarded, node.lower);
    }
  };
  for (int i : pieces) {
    Node node;
    node.polygon = control_polygon(position, i);
    node.t0 = position.start_time(i);
    node.t1 = node.t0 + position.duration(i);
    node.piece = i;
    consider(node);
  }
  double lower = std::min(discarded, upper);
  while (!open.empty()) {
    const Node top = open.top();
    if (top.lower >= upper - tolerance || out.nodes >= max_nodes) {
      lower = std::min(lower, top.lower);
      break;
    }
    open.pop();
    Node halves[2];
    split_control_polygon(top.polygon, halves[0].polygon, halves[1].polygon);
    const double tm = 0.5 * (top.t0 + top.t1);
    halves[0].t0 = top.t0;
    halves[0].t1 = tm;
    halves[1].t0 = tm;
    halves[1].t1 = top.t1;
    for (Node& h : halves) {
      h.piece = top.piece;
      sample(0.5 * (h.t0 + h.t1));
    }
    for (Node& h : halves) consider(h);
    lower = std::min(discarded, upper);
  }
  if (open.empty()) lower = std::min(discarded, upper);
  out.lower = std::max(0.0, std::min(lower, upper));
  out.upper = upper;
  out.time = upper_time;
  out.obstacle = upper_obstacle;
  return out;
}

}  // namespace flatflight::planning

#include "flatflight/planning/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/error.hpp"

namespace flatflight::planning {

std::array<Vector3d, 8> AlignedBox::vertices() const {
  std::array<Vector3d, 8> v;
  for (int k = 0; k < 8; ++k) {
    v[static_cast<std::size_t>(k)] = Vector3d(
        (k & 1) ? max.x() : min.x(), (k & 2) ? max.y() : min.y(), (k & 4) ? max.z() : min.z());
  }
  return v;
}

std::array<Vector3d, 8> OrientedBox::vertices() const {
  std::array<Vector3d, 8> v;
  for (int k = 0; k < 8; ++k) {
    const Vector3d u((k & 1) ? half_extents.x() : -half_extents.x(),
                     (k & 2) ? half_extents.y() : -half_extents.y(),
                     (k & 4) ? half_extents.z() : -half_extents.z());
    v[static_cast<std::size_t>(k)] = centre + axes * u;
  }
  return v;
}

double OrientedBox::support_radius(const Vector3d& direction) const {
  return half_extents.x() * std::abs(axes.col(0).dot(direction)) +
         half_extents.y() * std::abs(axes.col(1).dot(direction)) +
         half_extents.z() * std::abs(axes.col(2).dot(direction));
}

double point_box_distance(const Vector3d& p, const AlignedBox& box) {
  const Vector3d d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.norm();
}

double box_box_distance(const AlignedBox& a, const AlignedBox& b) {
  const Vector3d d = (b.min - a.max).cwiseMax(a.min - b.max).cwiseMax(0.0);
  return d.norm();
}

AlignedBox bounding_box(std::span<const Vector3d> points) {
  AlignedBox box{points.front(), points.front()};
  for (const Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

namespace {

struct SimplexVertex {
  Vector3d w;  // a[ia] - b[ib]
  int ia = 0, ib = 0;
};

struct Simplex {
  std::array<SimplexVertex, 4> v;
  std::array<double, 4> lambda{};  // barycentric weights of the closest point
  int n = 0;
};

int support(std::span<const Vector3d> points, const Vector3d& d) {
  int best = 0;
  double best_dot = points[0].dot(d);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double dot = points[i].dot(d);
    if (dot > best_dot) {
      best_dot = dot;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Keeps the vertices listed in `keep` (in order) with the given weights.
void reduce(Simplex& s, std::initializer_list<int> keep, std::initializer_list<double> weights) {
  std::array<SimplexVertex, 4> v = s.v;
  int n = 0;
  auto w = weights.begin();
  for (int k : keep) {
    s.v[static_cast<std::size_t>(n)] = v[static_cast<std::size_t>(k)];
    s.lambda[static_cast<std::size_t>(n)] = *w++;
    ++n;
  }
  s.n = n;
}

// Closest point of the segment v0 v1 to the origin.
void closest_segment(Simplex& s, int i0, int i1) {
  const Vector3d& a = s.v[static_cast<std::size_t>(i0)].w;
  const Vector3d& b = s.v[static_cast<std::size_t>(i1)].w;
  const Vector3d ab = b - a;
  const double t = -a.dot(ab);
  const double len2 = ab.squaredNorm();
  if (t <= 0.0 || len2 <= 0.0) {
    reduce(s, {i0}, {1.0});
  } else if (t >= len2) {
    reduce(s, {i1}, {1.0});
  } else {
    const double u = t / len2;
    reduce(s, {i0, i1}, {1.0 - u, u});
  }
}

// [Eri05] 5.1.5, ClosestPtPointTriangle with the query point at the origin.
void closest_triangle(Simplex& s, int ia, int ib, int ic) {
  const Vector3d& a = s.v[static_cast<std::size_t>(ia)].w;
  const Vector3d& b = s.v[static_cast<std::size_t>(ib)].w;
  const Vector3d& c = s.v[static_cast<std::size_t>(ic)].w;
  const Vector3d ab = b - a, ac = c - a;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) return reduce(s, {ia}, {1.0});
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) return reduce(s, {ib}, {1.0});
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return reduce(s, {ia, ib}, {1.0 - v, v});
  }
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) return reduce(s, {ic}, {1.0});
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return reduce(s, {ia, ic}, {1.0 - w, w});
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return reduce(s, {ib, ic}, {1.0 - w, w});
  }
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) {  // degenerate (collinear) triangle: the closest of its edges
    Simplex best = s;
    double best_d2 = std::numeric_limits<double>::infinity();
    const int edges[3][2] = {{ia, ib}, {ia, ic}, {ib, ic}};
    for (const auto& e : edges) {
      Simplex trial = s;
      closest_segment(trial, e[0], e[1]);
      Vector3d p = Vector3d::Zero();
      for (int k = 0; k < trial.n; ++k) {
        p += trial.lambda[static_cast<std::size_t>(k)] * trial.v[static_cast<std::size_t>(k)].w;
      }
      if (p.squaredNorm() < best_d2) {
        best_d2 = p.squaredNorm();
        best = trial;
      }
    }
    s = best;
    return;
  }
  const double v = vb / denom, w = vc / denom;
  reduce(s, {ia, ib, ic}, {1.0 - v - w, v, w});
}

Vector3d point_of(const Simplex& s) {
  Vector3d p = Vector3d::Zero();
  for (int k = 0; k < s.n; ++k) {
    p += s.lambda[static_cast<std::size_t>(k)] * s.v[static_cast<std::size_t>(k)].w;
  }
  return p;
}

// Closest point of the tetrahedron to the origin ([Eri05] 5.1.6); false when the origin is
// inside it (the hulls overlap).
bool closest_tetrahedron(Simplex& s) {
  const Vector3d a = s.v[0].w, b = s.v[1].w, c = s.v[2].w, d = s.v[3].w;
  const double volume = (b - a).cross(c - a).dot(d - a);
  const double scale =
      std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (d - a).squaredNorm()});
  const bool degenerate = std::abs(volume) <= 1e-14 * scale * std::sqrt(scale);
  // Face (p, q, r) opposite vertex o: the origin is outside it when it lies on the other side.
  struct Face {
    int p, q, r, o;
  };
  constexpr Face faces[4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}};
  bool any_outside = false;
  Simplex best = s;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const Face& f : faces) {
    const Vector3d& p = s.v[static_cast<std::size_t>(f.p)].w;
    const Vector3d n =
        (s.v[static_cast<std::size_t>(f.q)].w - p).cross(s.v[static_cast<std::size_t>(f.r)].w - p);
    const double side_origin = -p.dot(n);
    const double side_opposite = (s.v[static_cast<std::size_t>(f.o)].w - p).dot(n);
    if (!degenerate && side_origin * side_opposite >= 0.0) continue;
    any_outside = true;
    Simplex trial = s;
    closest_triangle(trial, f.p, f.q, f.r);
    const double d2 = point_of(trial).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = trial;
    }
  }
  if (!any_outside) return false;
  s = best;
  return true;
}

}  // namespace

HullDistance hull_distance(std::span<const Vector3d> a, std::span<const Vector3d> b) {
  if (a.empty() || b.empty()) throw InputError("hull_distance", "needs two non-empty point sets");
  HullDistance out;
  Simplex s;
  s.n = 1;
  s.v[0] = {a[0] - b[0], 0, 0};
  s.lambda[0] = 1.0;
  Vector3d v = s.v[0].w;
  double lower = 0.0, largest = v.squaredNorm();
  bool overlap = false;
  int iteration = 0;
  for (; iteration < 128; ++iteration) {
    const double vv = v.squaredNorm();
    // At the origin to rounding (the tetrahedron test can miss it by ulps): overlapping.
    if (vv <= 1e-30 * largest) {
      overlap = true;
      break;
    }
    const int ia = support(a, -v), ib = support(b, v);
    const Vector3d w = a[static_cast<std::size_t>(ia)] - b[static_cast<std::size_t>(ib)];
    const double vw = v.dot(w);
    largest = std::max(largest, w.squaredNorm());
    // Every z of conv(a) - conv(b) has z.v >= w.v, hence |z| >= w.v / |v|.
    lower = std::max(lower, vw / std::sqrt(vv));
    if (vv - vw <= 1e-12 * vv) break;
    bool repeated = false;
    for (int k = 0; k < s.n; ++k) {
      if (s.v[static_cast<std::size_t>(k)].ia == ia && s.v[static_cast<std::size_t>(k)].ib == ib) {
        repeated = true;
      }
    }
    if (repeated) break;
    Simplex next = s;
    next.v[static_cast<std::size_t>(next.n)] = {w, ia, ib};
    ++next.n;
    if (next.n == 2) {
      closest_segment(next, 0, 1);
    } else if (next.n == 3) {
      closest_triangle(next, 0, 1, 2);
    } else if (!closest_tetrahedron(next)) {
      overlap = true;
      s = next;
      break;
    }
    const Vector3d v_next = point_of(next);
    if (v_next.squaredNorm() >= vv) break;  // no progress at double precision
    s = next;
    v = v_next;
  }
  out.iterations = iteration;
  if (overlap) {
    out.distance = 0.0;
    out.lower_bound = 0.0;
    out.point_a = a[static_cast<std::size_t>(s.v[0].ia)];
    out.point_b = out.point_a;
    return out;
  }
  Vector3d pa = Vector3d::Zero(), pb = Vector3d::Zero();
  for (int k = 0; k < s.n; ++k) {
    const double l = s.lambda[static_cast<std::size_t>(k)];
    pa += l * a[static_cast<std::size_t>(s.v[static_cast<std::size_t>(k)].ia)];
    pb += l * b[static_cast<std::size_t>(s.v[static_cast<std::size_t>(k)].ib)];
  }
  out.point_a = pa;
  out.point_b = pb;
  out.distance = v.norm();
  out.lower_bound = std::clamp(lower, 0.0, out.distance);
  return out;
}

ControlPolygon control_polygon(const trajectory::PiecewisePolynomial& trajectory, int piece,
                               int first_axis) {
  const int n = trajectory.degree();
  if (n > kMaxBernsteinDegree) {
    throw InputError("trajectory", "degree " + std::to_string(n) + " above the " +
                                       std::to_string(kMaxBernsteinDegree) +
                                       " that control polygons support");
  }
  if (first_axis < 0 || first_axis + 3 > trajectory.dimension()) {
    throw InputError("trajectory", "needs three axes from axis " + std::to_string(first_axis));
  }
  const double T = trajectory.duration(piece);
  ControlPolygon out;
  out.count = n + 1;
  // Power coefficients on u = tau / T, then b_k = sum_{j<=k} C(k,j)/C(n,j) a_j [Far12].
  std::array<double, kMaxBernsteinDegree + 1> binom_n{};
  binom_n[0] = 1.0;
  for (int j = 1; j <= n; ++j)
    binom_n[static_cast<std::size_t>(j)] =
        binom_n[static_cast<std::size_t>(j - 1)] * (n - j + 1) / j;
  for (int d = 0; d < 3; ++d) {
    std::array<double, kMaxBernsteinDegree + 1> a{};
    double Tj = 1.0;
    for (int j = 0; j <= n; ++j) {
      a[static_cast<std::size_t>(j)] = trajectory.coefficient(piece, first_axis + d, j) * Tj;
      Tj *= T;
    }
    for (int k = 0; k <= n; ++k) {
      double b = 0.0, binom_k = 1.0;  // C(k, j)
      for (int j = 0; j <= k; ++j) {
        b += binom_k / binom_n[static_cast<std::size_t>(j)] * a[static_cast<std::size_t>(j)];
        binom_k = binom_k * (k - j) / (j + 1);
      }
      out.points[static_cast<std::size_t>(k)][d] = b;
    }
  }
  return out;
}

void split_control_polygon(const ControlPolygon& whole, ControlPolygon& left,
                           ControlPolygon& right) {
  const int m = whole.count;
  std::array<Vector3d, kMaxBernsteinDegree + 1> work = whole.points;
  left.count = right.count = m;
  for (int r = 0; r < m; ++r) {
    left.points[static_cast<std::size_t>(r)] = work[0];
    right.points[static_cast<std::size_t>(m - 1 - r)] = work[static_cast<std::size_t>(m - 1 - r)];
    for (int k = 0; k < m - 1 - r; ++k) {
      work[static_cast<std::size_t>(k)] =
          0.5 * (work[static_cast<std::size_t>(k)] + work[static_cast<std::size_t>(k + 1)]);
    }
  }
}

}  // namespace flatflight::planning

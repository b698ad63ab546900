// Convex geometry: GJK distances and their lower bounds against closed forms, dense sampling
// and an independent quadratic-programming solve; Bernstein control polygons against direct
// evaluation.
#include <gtest/gtest.h>

#include <random>

#include "flatflight/planning/geometry.hpp"
#include "independent.hpp"

namespace flatflight::planning {
namespace {

using test::uniform;

Vector3d random_point(std::mt19937& gen, double half) {
  return Vector3d(uniform(gen, -half, half), uniform(gen, -half, half), uniform(gen, -half, half));
}

AlignedBox random_box(std::mt19937& gen) {
  const Vector3d lo = random_point(gen, 2.0);
  const Vector3d size(uniform(gen, 0.0, 2.0), uniform(gen, 0.0, 2.0), uniform(gen, 0.0, 2.0));
  return {lo, lo + size};
}

TEST(HullDistance, PointToBoxIsTheClampedDistance) {
  std::mt19937 gen(1);
  for (int trial = 0; trial < 2000; ++trial) {
    const AlignedBox box = random_box(gen);
    const Vector3d p = random_point(gen, 4.0);
    const double exact = test::clamp_distance(p, box.min, box.max);
    const auto v = box.vertices();
    const HullDistance h = hull_distance(std::span<const Vector3d>(&p, 1), v);
    EXPECT_NEAR(h.distance, exact, 1e-9 * (1.0 + exact)) << trial;
    EXPECT_LE(h.lower_bound, exact + 1e-12) << trial;
    EXPECT_GE(h.lower_bound, exact - 1e-9 * (1.0 + exact)) << trial;
    EXPECT_NEAR(point_box_distance(p, box), exact, 1e-15);
    EXPECT_NEAR((h.point_a - h.point_b).norm(), h.distance, 1e-12);
  }
}

TEST(HullDistance, SegmentToBoxAgreesWithDenseSampling) {
  std::mt19937 gen(2);
  for (int trial = 0; trial < 300; ++trial) {
    const AlignedBox box = random_box(gen);
    const Vector3d seg[2] = {random_point(gen, 4.0), random_point(gen, 4.0)};
    const int samples = 20000;
    double sampled = 1e300;
    for (int k = 0; k <= samples; ++k) {
      const Vector3d p = seg[0] + (seg[1] - seg[0]) * (static_cast<double>(k) / samples);
      sampled = std::min(sampled, test::clamp_distance(p, box.min, box.max));
    }
    const double step = (seg[1] - seg[0]).norm() / samples;
    const auto v = box.vertices();
    const HullDistance h = hull_distance(seg, v);
    // The sampled minimum is at most half a step above the true one (distance is 1-Lipschitz).
    EXPECT_LE(h.distance, sampled + 1e-12) << trial;
    EXPECT_GE(h.distance, sampled - 0.5 * step - 1e-12) << trial;
    EXPECT_LE(h.lower_bound, h.distance);
    EXPECT_GE(h.lower_bound, h.distance * (1.0 - 1e-9) - 1e-15);
  }
}

TEST(HullDistance, AgreesWithAnIndependentQuadraticProgram) {
  std::mt19937 gen(3);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vector3d> a, b;
    const Vector3d offset = random_point(gen, 3.0);
    const int na = 1 + static_cast<int>(gen() % 9), nb = 1 + static_cast<int>(gen() % 9);
    for (int i = 0; i < na; ++i) a.push_back(random_point(gen, 1.0));
    for (int i = 0; i < nb; ++i) b.push_back(offset + random_point(gen, 1.0));
    const double reference = test::hull_distance_reference(a, b, 20000);
    const HullDistance h = hull_distance(a, b);
    EXPECT_NEAR(h.distance, reference, 1e-6) << trial;
    EXPECT_LE(h.lower_bound, reference + 1e-9) << trial;
    // The separating plane through the closest points certifies it: every point of a is on
    // one side, every point of b on the other, the slab as wide as the distance.
    if (h.distance > 1e-9) {
      const Vector3d n = (h.point_b - h.point_a) / h.distance;
      double top_a = -1e300, bottom_b = 1e300;
      for (const Vector3d& p : a) top_a = std::max(top_a, n.dot(p));
      for (const Vector3d& p : b) bottom_b = std::min(bottom_b, n.dot(p));
      EXPECT_NEAR(bottom_b - top_a, h.distance, 1e-9) << trial;
    }
  }
}

TEST(HullDistance, OverlappingHullsAreAtZero) {
  const AlignedBox a{Vector3d(0, 0, 0), Vector3d(1, 1, 1)},
      b{Vector3d(0.5, 0.5, 0.5), Vector3d(2, 2, 2)};
  const auto va = a.vertices(), vb = b.vertices();
  EXPECT_EQ(hull_distance(va, vb).distance, 0.0);
  EXPECT_EQ(box_box_distance(a, b), 0.0);
  const Vector3d inside(0.3, 0.2, 0.9);
  EXPECT_LT(hull_distance(std::span<const Vector3d>(&inside, 1), va).distance, 1e-15);
  // Degenerate hulls: a flat square and a segment through it.
  std::vector<Vector3d> square{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  std::vector<Vector3d> through{{0.5, 0.5, -1}, {0.5, 0.5, 1}}, beside{{2, 0.5, -1}, {2, 0.5, 1}};
  EXPECT_LT(hull_distance(square, through).distance, 1e-12);
  EXPECT_NEAR(hull_distance(square, beside).distance, 1.0, 1e-12);
}

TEST(HullDistance, OrientedBoxSupportAndVertices) {
  OrientedBox box;
  box.centre = Vector3d(1, 2, 3);
  box.axes = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  box.half_extents = Vector3d(0.3, 0.2, 0.05);
  const auto v = box.vertices();
  std::mt19937 gen(4);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3d d = random_point(gen, 1.0).normalized();
    double top = -1e300;
    for (const Vector3d& p : v) top = std::max(top, d.dot(p - box.centre));
    EXPECT_NEAR(box.support_radius(d), top, 1e-14);
  }
}

// A random degree-7 piece; its control polygon evaluated by de Casteljau is the piece.
TEST(ControlPolygon, IsThePieceAndItsHalvesAreToo) {
  std::mt19937 gen(5);
  const int degree = 7;
  std::vector<double> coefficients;
  std::vector<double> durations{0.7, 2.3};
  for (int i = 0; i < 2 * 3 * (degree + 1); ++i) coefficients.push_back(uniform(gen, -1.0, 1.0));
  const trajectory::PiecewisePolynomial p(3, degree, durations, coefficients);
  const auto casteljau = [](const ControlPolygon& c, double u) {
    std::vector<Vector3d> w(c.points.begin(), c.points.begin() + c.count);
    for (int r = 1; r < c.count; ++r)
      for (int k = 0; k < c.count - r; ++k)
        w[static_cast<std::size_t>(k)] =
            (1 - u) * w[static_cast<std::size_t>(k)] + u * w[static_cast<std::size_t>(k + 1)];
    return w[0];
  };
  for (int piece = 0; piece < 2; ++piece) {
    const ControlPolygon c = control_polygon(p, piece);
    ControlPolygon left, right;
    split_control_polygon(c, left, right);
    Vector3d lo = c.points[0], hi = c.points[0];
    for (int k = 1; k < c.count; ++k) {
      lo = lo.cwiseMin(c.points[static_cast<std::size_t>(k)]);
      hi = hi.cwiseMax(c.points[static_cast<std::size_t>(k)]);
    }
    const double t0 = p.start_time(piece), T = p.duration(piece);
    for (int k = 0; k <= 100; ++k) {
      const double u = k / 100.0;
      Vector3d expected;  // Horner on the piece's own coefficients (the end included)
      for (int d = 0; d < 3; ++d) {
        double v = 0.0;
        for (int j = degree; j >= 0; --j) v = v * (u * T) + p.coefficient(piece, d, j);
        expected[d] = v;
      }
      EXPECT_LT((casteljau(c, u) - expected).norm(), 1e-11);
      const Vector3d half = u < 0.5 ? casteljau(left, 2 * u) : casteljau(right, 2 * u - 1);
      EXPECT_LT((half - expected).norm(), 1e-11);
      // Convex hull property, seen through the hull's bounding box.
      EXPECT_LE(test::clamp_distance(expected, lo, hi), 1e-12);
    }
    const Eigen::VectorXd start = p.evaluate(t0);
    EXPECT_LT((c.points[0] - Vector3d(start[0], start[1], start[2])).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace flatflight::planning

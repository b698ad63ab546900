#pragma once
// Independent references for the planning tests, written from the definitions and sharing
// no code with src/planning: Euclidean distance to an axis-aligned box by clamping, the
// separating-axis test for two oriented boxes, and the distance between two convex hulls by
// projected gradient descent over the two weight simplices.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace flatflight::planning::test {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// u uniform in [lo, hi), from the generator's 32 bits (the same with any standard library).
inline double uniform(std::mt19937& gen, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(gen()) / 4294967296.0);
}

inline double clamp_distance(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double c = std::min(std::max(p[d], lo[d]), hi[d]);
    s += (p[d] - c) * (p[d] - c);
  }
  return std::sqrt(s);
}

// The largest gap between the projections of two boxes (centre, axes as columns, half
// extents) over the 15 axes of the separating-axis theorem. Positive: separated, and the
// gap is a lower bound of their distance (equal to it for face-to-face contact).
inline double separating_gap(const Vector3d& ca, const Matrix3d& Ra, const Vector3d& ea,
                             const Vector3d& cb, const Matrix3d& Rb, const Vector3d& eb) {
  std::vector<Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(Ra.col(i));
    axes.push_back(Rb.col(i));
    for (int j = 0; j < 3; ++j) {
      const Vector3d c = Ra.col(i).cross(Rb.col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  double best = -1e300;
  for (const Vector3d& u : axes) {
    double ra = 0.0, rb = 0.0;
    for (int i = 0; i < 3; ++i) {
      ra += ea[i] * std::abs(Ra.col(i).dot(u));
      rb += eb[i] * std::abs(Rb.col(i).dot(u));
    }
    best = std::max(best, std::abs((cb - ca).dot(u)) - ra - rb);
  }
  return best;
}

// Euclidean projection onto the probability simplex (sort-based).
inline Eigen::VectorXd project_simplex(const Eigen::VectorXd& v) {
  std::vector<double> u(v.data(), v.data() + v.size());
  std::sort(u.begin(), u.end(), [](double a, double b) { return a > b; });
  double cumulative = 0.0, theta = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    cumulative += u[k];
    const double t = (cumulative - 1.0) / static_cast<double>(k + 1);
    if (u[k] - t > 0.0) theta = t;
  }
  return (v.array() - theta).cwiseMax(0.0).matrix();
}

// min |A l - B m| over weights l, m on the simplices, by projected gradient descent with
// step 1 / L (L the largest eigenvalue bound of the quadratic's Hessian); many iterations.
inline double hull_distance_reference(const std::vector<Vector3d>& a,
                                      const std::vector<Vector3d>& b, int iterations = 200000) {
  const int m = static_cast<int>(a.size()), n = static_cast<int>(b.size());
  Eigen::MatrixXd A(3, m), B(3, n);
  for (int i = 0; i < m; ++i) A.col(i) = a[static_cast<std::size_t>(i)];
  for (int j = 0; j < n; ++j) B.col(j) = b[static_cast<std::size_t>(j)];
  Eigen::VectorXd l = Eigen::VectorXd::Constant(m, 1.0 / m),
                  w = Eigen::VectorXd::Constant(n, 1.0 / n);
  const double L = 2.0 * (A.squaredNorm() + B.squaredNorm());
  for (int it = 0; it < iterations; ++it) {
    const Vector3d z = A * l - B * w;
    l = project_simplex(l - (2.0 / L) * (A.transpose() * z));
    const Vector3d z2 = A * l - B * w;
    w = project_simplex(w + (2.0 / L) * (B.transpose() * z2));
  }
  return (A * l - B * w).norm();
}

}  // namespace flatflight::planning::test

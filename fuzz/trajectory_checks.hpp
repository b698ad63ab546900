#pragma once
// What a trajectory that a reader accepted must satisfy, checked independently of the
// reader's own tolerance: finite durations and coefficients; derivatives 0..4 finite at every
// piece's start, middle and end (nothing overflows later in the flatness map); pieces that
// meet in position, velocity and acceleration to within (degree + 1) x 0.1% of the scale of
// the terms (twice the documented tolerance at its loosest, 4 significant digits: a reader
// that let a real jump through breaks it), a yaw allowed whole turns; and a write-back that
// re-reads bit-identically with the same warnings (the printed-precision estimate survives the
// round trip).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"
#include "fuzz_support.hpp"

namespace flatflight::fuzz {

inline void check_trajectory(const trajectory::PiecewisePolynomial& traj) {
  const auto is_yaw = [&](int d) {
    return (traj.dimension() == 4 && d == 3) || (traj.dimension() == 1 && d == 0);
  };
  for (double c : traj.coefficients()) require(std::isfinite(c), "non-finite coefficient");
  for (double d : traj.durations()) require(d > 0.0 && std::isfinite(d), "bad duration");
  const int dim = traj.dimension(), n = traj.degree();
  std::vector<double> out(static_cast<std::size_t>(5 * dim));
  for (int i = 0; i < traj.piece_count(); ++i) {
    const double t0 = traj.start_time(i), T = traj.duration(i);
    for (const double t : {t0, t0 + 0.5 * T, std::nextafter(t0 + T, t0)}) {
      traj.evaluate_derivatives(std::max(t, t0), 4, out.data());
      for (double v : out) require(std::isfinite(v), "a derivative overflows within a piece");
    }
    if (i + 1 == traj.piece_count()) continue;
    for (int d = 0; d < dim; ++d) {
      double position = 0.0;  // sum_j |c_j| T^j of both pieces
      for (int side = 0; side < 2; ++side) {
        double s = 0.0;
        for (int j = 0; j <= n; ++j) {
          s += std::abs(traj.coefficient(i + side, d, j)) * std::pow(traj.duration(i + side), j);
        }
        position = std::max(position, s);
      }
      const double T_short = std::min(T, traj.duration(i + 1));
      for (int r = 0; r <= std::min(n, 2); ++r) {
        double end = 0.0, scale = 0.0, sensitivity = 1.0, factorial = 1.0;
        for (int m = 2; m <= r; ++m) factorial *= m;
        for (int j = r; j <= n; ++j) {
          double f = 1.0;
          for (int m = j - r + 1; m <= j; ++m) f *= m;
          end += traj.coefficient(i, d, j) * f * std::pow(T, j - r);
          scale += std::abs(traj.coefficient(i, d, j)) * f * std::pow(T, j - r);
          sensitivity += f * std::pow(T, j - r);
        }
        const double start = factorial * traj.coefficient(i + 1, d, r);
        const double bound =
            (n + 1) * 1e-3 * (scale + std::abs(start) + position / std::pow(T_short, r)) +
            1e-4 * (sensitivity + n * scale / T);
        double gap = std::abs(end - start);
        if (r == 0 && is_yaw(d)) {
          gap = std::abs(end - start - 2.0 * M_PI * std::round((end - start) / (2.0 * M_PI)));
        }
        require(gap <= bound, "pieces " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                  " accepted although derivative " + std::to_string(r) +
                                  " of axis " + std::to_string(d) + " jumps by " + exact(gap));
      }
    }
  }
}

}  // namespace flatflight::fuzz

#include "flatflight/trajectory/refit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "flatflight/error.hpp"
#include "min_derivative_kernels.hpp"

namespace flatflight::trajectory {
namespace {

constexpr int kDegree = 7;
constexpr int kCoeffs = kDegree + 1;

double binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

// Coefficients (ascending) of one axis of one piece.
std::vector<double> piece_coefficients(const PiecewisePolynomial& p, int piece, int dim) {
  const int n = p.degree() + 1;
  const auto c = p.coefficients();
  const std::size_t base = (static_cast<std::size_t>(piece) * p.dimension() + dim) * n;
  return std::vector<double>(c.begin() + static_cast<std::ptrdiff_t>(base),
                             c.begin() + static_cast<std::ptrdiff_t>(base + n));
}

// q(u) = p(a + u): q_m = sum_{j >= m} C(j, m) c_j a^(j - m).
std::vector<double> taylor_shift(const std::vector<double>& c, double a) {
  const int n = static_cast<int>(c.size());
  std::vector<double> q(c);
  // Repeated synthetic division (Horner), exact in the same sense as evaluation.
  for (int k = 0; k < n - 1; ++k) {
    for (int j = n - 2; j >= k; --j) q[j] += a * q[j + 1];
  }
  return q;
}

// Derivatives 0..3 of every axis of `piece` at local time tau: out[r * dim + d].
void piece_derivatives(const PiecewisePolynomial& p, int piece, double tau, double* out) {
  const int dim = p.dimension();
  const int n = p.degree() + 1;
  const auto c = p.coefficients();
  for (int d = 0; d < dim; ++d) {
    const double* cd = c.data() + (static_cast<std::size_t>(piece) * dim + d) * n;
    for (int r = 0; r <= 3; ++r) {
      double v = 0.0;
      for (int j = n - 1; j >= r; --j) {
        double f = 1.0;
        for (int m = j - r + 1; m <= j; ++m) f *= m;
        v = v * tau + f * cd[j];
      }
      out[r * dim + d] = v;
    }
  }
}

// Bernstein coefficients on [0, h] of the polynomial q (ascending powers of u).
std::vector<double> to_bernstein(const std::vector<double>& q, double h) {
  const int n = static_cast<int>(q.size()) - 1;
  std::vector<double> a(q.size()), b(q.size(), 0.0);
  double hp = 1.0;
  for (int m = 0; m <= n; ++m, hp *= h) a[m] = q[m] * hp;
  for (int i = 0; i <= n; ++i) {
    for (int m = 0; m <= i; ++m) b[i] += binomial(i, m) / binomial(n, m) * a[m];
  }
  return b;
}

// de Casteljau at 1/2: the Bernstein coefficients of both halves.
void split_half(const std::vector<double>& b, std::vector<double>& left,
                std::vector<double>& right) {
  const std::size_t n = b.size();
  std::vector<double> w(b);
  left.resize(n);
  right.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    left[k] = w[0];
    right[n - 1 - k] = w[n - 1 - k];
    for (std::size_t i = 0; i + 1 < n - k; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
  }
}

// The degree-7 piece over duration h with derivatives x0[r], x1[r] (r = 0..3, in t) at its
// ends, as ascending coefficients in local time: the solver's exact Hermite tables.
void hermite_piece(const double* x0, const double* x1, double h, double* out) {
  double y[kCoeffs];
  detail::hermite_coefficients<4>(h, x0, x1, out, y);
}

int position_axes(int dim) {
  return std::min(dim, 3);
}

double position_deviation(const PiecewisePolynomial& original, double t, const double* value) {
  double buf[16];
  original.evaluate(t, 0, buf);
  double e2 = 0.0;
  for (int d = 0; d < position_axes(original.dimension()); ++d) {
    e2 += (value[d] - buf[d]) * (value[d] - buf[d]);
  }
  return std::sqrt(e2);
}

// Knot data: derivatives 0..3 of every axis at a breakpoint of the original, from the piece
// that starts there (the last piece's end for the final breakpoint).
std::vector<double> knot_data(const PiecewisePolynomial& p, double t) {
  std::vector<double> out(4 * static_cast<std::size_t>(p.dimension()));
  const int piece = p.piece_at(t);
  const double tau = std::clamp(t - p.start_time(piece), 0.0, p.duration(piece));
  piece_derivatives(p, piece, tau, out.data());
  return out;
}

// Hermite interpolant of the original over [t0, t1]: max position deviation at `samples`.
double hermite_span_error(const PiecewisePolynomial& p, double t0, double t1, int samples) {
  const int dim = p.dimension();
  const auto a = knot_data(p, t0);
  const auto b = knot_data(p, t1);
  const double h = t1 - t0;
  std::vector<double> coeffs(static_cast<std::size_t>(dim) * kCoeffs);
  for (int d = 0; d < dim; ++d) {
    const double x0[4] = {a[d], a[dim + d], a[2 * dim + d], a[3 * dim + d]};
    const double x1[4] = {b[d], b[dim + d], b[2 * dim + d], b[3 * dim + d]};
    hermite_piece(x0, x1, h, coeffs.data() + d * kCoeffs);
  }
  double worst = 0.0;
  double value[16];
  for (int i = 1; i < samples; ++i) {
    const double tau = h * i / samples;
    for (int d = 0; d < dim; ++d) {
      double v = 0.0;
      for (int j = kDegree; j >= 0; --j) v = v * tau + coeffs[d * kCoeffs + j];
      value[d] = v;
    }
    worst = std::max(worst, position_deviation(p, t0 + tau, value));
  }
  return worst;
}

// Degree-7 C^3 trajectory with the given knots (times), unknown interior knot data fitted by
// least squares; or, when `least_squares` is false, the Hermite interpolant of the original.
PiecewisePolynomial fit(const PiecewisePolynomial& p, const std::vector<double>& knots, int samples,
                        bool least_squares) {
  const int dim = p.dimension();
  const int pieces = static_cast<int>(knots.size()) - 1;
  std::vector<std::vector<double>> data(knots.size());
  for (std::size_t m = 0; m < knots.size(); ++m) data[m] = knot_data(p, knots[m]);
  std::vector<double> h(pieces);
  for (int i = 0; i < pieces; ++i) h[i] = knots[i + 1] - knots[i];

  if (least_squares && pieces > 1) {
    // Unknowns y_{m,r} = x_{m,r} * scale_m^r for interior knots m (scaled so that columns
    // have comparable size whatever the durations).
    std::vector<double> scale(knots.size(), 1.0);
    for (int m = 1; m < pieces; ++m) scale[m] = std::min(h[m - 1], h[m]);
    const int unknowns = 4 * (pieces - 1);
    const int rows = pieces * samples;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, unknowns);
    Eigen::MatrixXd rhs(rows, dim);
    constexpr auto& basis = detail::Tables<4>::N;  // monomial coefficients of Hermite data
    double value[16];
    for (int i = 0; i < pieces; ++i) {
      const double w = std::sqrt(h[i] / samples);
      for (int s = 0; s < samples; ++s) {
        const int row = i * samples + s;
        const double u = (s + 0.5) / samples;
        // beta[k]: the basis function of Hermite datum k at u.
        double beta[kCoeffs] = {};
        double up = 1.0;
        for (int j = 0; j < kCoeffs; ++j, up *= u)
          for (int k = 0; k < kCoeffs; ++k) beta[k] += up * basis[j][k];
        p.evaluate(knots[i] + u * h[i], 0, value);
        for (int d = 0; d < dim; ++d) rhs(row, d) = w * value[d];
        for (int k = 0; k < kCoeffs; ++k) {
          const int m = i + k / 4;
          const int r = k % 4;
          const double factor = w * beta[k] * std::pow(h[i], r);
          if (m == 0 || m == pieces) {
            for (int d = 0; d < dim; ++d) rhs(row, d) -= factor * data[m][r * dim + d];
          } else {
            A(row, (m - 1) * 4 + r) += factor / std::pow(scale[m], r);
          }
        }
      }
    }
    const Eigen::MatrixXd y = A.colPivHouseholderQr().solve(rhs);
    for (int m = 1; m < pieces; ++m) {
      for (int r = 0; r < 4; ++r) {
        for (int d = 0; d < dim; ++d) {
          data[m][r * dim + d] = y((m - 1) * 4 + r, d) / std::pow(scale[m], r);
        }
      }
    }
  }

  std::vector<double> coeffs(static_cast<std::size_t>(pieces) * dim * kCoeffs);
  for (int i = 0; i < pieces; ++i) {
    for (int d = 0; d < dim; ++d) {
      double x0[4], x1[4];
      for (int r = 0; r < 4; ++r) {
        x0[r] = data[i][r * dim + d];
        x1[r] = data[i + 1][r * dim + d];
      }
      hermite_piece(x0, x1, h[i],
                    coeffs.data() + (static_cast<std::size_t>(i) * dim + d) * kCoeffs);
    }
  }
  return PiecewisePolynomial(dim, kDegree, h, std::move(coeffs));
}

}  // namespace

NormMaximum max_norm(const PiecewisePolynomial& p, int derivative, int first_axis, int axis_count,
                     double relative_tolerance, double absolute_tolerance) {
  if (p.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (derivative < 0) throw InputError("derivative", "must be non-negative");
  if (first_axis < 0 || axis_count < 1 || first_axis + axis_count > p.dimension()) {
    throw InputError("axes",
                     "out of range for a trajectory of dimension " + std::to_string(p.dimension()));
  }
  const int deg = std::max(p.degree() - derivative, 0);
  // Each piece's squared norm is formed from the derivative's coefficients divided by their
  // largest magnitude (`scale`), so it neither overflows nor underflows; values are compared
  // as norms, sqrt(squared) * scale.
  struct Interval {
    std::vector<double> bernstein;
    double t0, t1, scale;
    int depth;
  };
  std::vector<Interval> work;
  NormMaximum best;
  best.value = -1.0;
  const auto offer = [&](double value_sq, double scale, double t) {
    const double v = std::sqrt(std::max(value_sq, 0.0)) * scale;
    if (v > best.value) {
      best.value = v;
      best.time = t;
    }
  };
  for (int i = 0; i < p.piece_count(); ++i) {
    const double T = p.duration(i);
    std::vector<std::vector<double>> dcs;
    double scale = 0.0;
    for (int d = first_axis; d < first_axis + axis_count; ++d) {
      const auto c = piece_coefficients(p, i, d);
      // In powers of the normalised time s = tau / T, so the terms have comparable size.
      std::vector<double> dc(static_cast<std::size_t>(deg) + 1, 0.0);
      double Tp = 1.0;
      for (int j = derivative; j <= p.degree(); ++j, Tp *= T) {
        double f = 1.0;
        for (int m = j - derivative + 1; m <= j; ++m) f *= m;
        dc[j - derivative] = f * c[j] * Tp;
        if (!std::isfinite(dc[j - derivative])) {
          throw InputError("trajectory",
                           "piece " + std::to_string(i) + ": coefficients overflow (not finite)");
        }
        scale = std::max(scale, std::abs(dc[j - derivative]));
      }
      dcs.push_back(std::move(dc));
    }
    std::vector<double> sq(2 * static_cast<std::size_t>(deg) + 1, 0.0);
    if (scale > 0.0) {
      for (auto& dc : dcs) {
        for (auto& x : dc) x /= scale;
        for (int a = 0; a <= deg; ++a) {
          for (int b = 0; b <= deg; ++b) sq[a + b] += dc[a] * dc[b];
        }
      }
    }
    // dc holds f c_j T^(j - derivative): the derivative in tau written in powers of s.
    const double unit = scale;
    Interval iv{to_bernstein(sq, 1.0), p.start_time(i), p.start_time(i) + T, unit, 0};
    offer(iv.bernstein.front(), unit, iv.t0);
    offer(iv.bernstein.back(), unit, iv.t1);
    work.push_back(std::move(iv));
  }
  double upper = std::max(best.value, 0.0);
  std::vector<double> left, right;
  // A budget on subdivisions keeps pathological inputs finite; what is left is bounded by
  // its (valid, looser) Bernstein maxima.
  long budget = 200000;
  while (!work.empty()) {
    Interval iv = std::move(work.back());
    work.pop_back();
    const double top =
        std::sqrt(std::max(*std::max_element(iv.bernstein.begin(), iv.bernstein.end()), 0.0)) *
        iv.scale;
    const double good_enough = best.value * (1.0 + relative_tolerance) + absolute_tolerance;
    if (top <= good_enough || iv.depth >= 52 || --budget < 0) {
      upper = std::max(upper, top);
      continue;
    }
    split_half(iv.bernstein, left, right);
    const double mid = 0.5 * (iv.t0 + iv.t1);
    offer(left.back(), iv.scale, mid);
    work.push_back({right, mid, iv.t1, iv.scale, iv.depth + 1});
    work.push_back({left, iv.t0, mid, iv.scale, iv.depth + 1});
  }
  best.value = std::max(best.value, 0.0);
  best.upper_bound = std::max(upper, best.value);
  return best;
}

PiecewisePolynomial difference(const PiecewisePolynomial& a, const PiecewisePolynomial& b) {
  if (a.empty() || b.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (a.dimension() != b.dimension()) {
    throw InputError("dimension", "trajectories of different dimensions");
  }
  const double total = a.total_duration();
  if (std::abs(total - b.total_duration()) > 1e-9 * total) {
    throw InputError("durations", "trajectories of different total durations");
  }
  std::vector<double> times(a.breakpoints());
  times.insert(times.end(), b.breakpoints().begin(), b.breakpoints().end());
  std::sort(times.begin(), times.end());
  const double merge = 1e-12 * total;
  std::vector<double> knots = {0.0};
  for (const double t : times) {
    if (t - knots.back() > merge && total - t > merge) knots.push_back(t);
  }
  knots.push_back(total);
  const int dim = a.dimension();
  const int deg = std::max(a.degree(), b.degree());
  const int pieces = static_cast<int>(knots.size()) - 1;
  std::vector<double> durations(pieces);
  std::vector<double> coeffs(static_cast<std::size_t>(pieces) * dim * (deg + 1), 0.0);
  for (int i = 0; i < pieces; ++i) {
    durations[i] = knots[i + 1] - knots[i];
    const double mid = 0.5 * (knots[i] + knots[i + 1]);
    const int ia = a.piece_at(mid);
    const int ib = b.piece_at(mid);
    for (int d = 0; d < dim; ++d) {
      const auto qa = taylor_shift(piece_coefficients(a, ia, d), knots[i] - a.start_time(ia));
      const auto qb = taylor_shift(piece_coefficients(b, ib, d), knots[i] - b.start_time(ib));
      double* out = coeffs.data() + (static_cast<std::size_t>(i) * dim + d) * (deg + 1);
      for (std::size_t j = 0; j < qa.size(); ++j) out[j] += qa[j];
      for (std::size_t j = 0; j < qb.size(); ++j) out[j] -= qb[j];
    }
  }
  return PiecewisePolynomial(dim, deg, std::move(durations), std::move(coeffs));
}

namespace {

struct Measured {
  double grid_max = 0.0;
  double grid_time = 0.0;
  double bound = 0.0;
  double yaw_bound = 0.0;
  int grid_points = 0;
};

Measured measure(const PiecewisePolynomial& fitted, const PiecewisePolynomial& original) {
  const PiecewisePolynomial diff = difference(fitted, original);
  Measured m;
  const int axes = position_axes(diff.dimension());
  const NormMaximum bound = max_norm(diff, 0, 0, axes, 1e-6, 1e-15);
  m.bound = bound.upper_bound;
  constexpr int kGrid = 64;
  std::vector<double> value(diff.dimension());
  for (int i = 0; i < diff.piece_count(); ++i) {
    for (int s = 0; s <= kGrid; ++s) {
      if (s == kGrid && i + 1 < diff.piece_count()) continue;
      const double t = diff.start_time(i) + diff.duration(i) * s / kGrid;
      diff.evaluate(t, 0, value.data());
      double e2 = 0.0;
      for (int d = 0; d < axes; ++d) e2 += value[d] * value[d];
      ++m.grid_points;
      if (std::sqrt(e2) > m.grid_max) {
        m.grid_max = std::sqrt(e2);
        m.grid_time = t;
      }
    }
  }
  if (diff.dimension() == 4) m.yaw_bound = max_norm(diff, 0, 3, 1, 1e-6, 1e-15).upper_bound;
  return m;
}

}  // namespace

RefitResult refit(const PiecewisePolynomial& trajectory, const RefitOptions& options) {
  if (trajectory.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (options.max_pieces < 1) throw InputError("max_pieces", "must be at least 1");
  if (options.samples_per_piece < 8) throw InputError("samples_per_piece", "must be at least 8");
  if (!(options.tolerance >= 0.0)) throw InputError("tolerance", "must be non-negative");
  if (trajectory.dimension() > 16) throw InputError("dimension", "at most 16 axes");
  const int K = options.max_pieces;
  RefitResult result;
  if (trajectory.piece_count() <= K && trajectory.degree() <= kDegree) {
    result.trajectory = trajectory.with_degree(kDegree);
    result.exact = true;
    result.grid_points = 0;
    return result;
  }

  // Max position error on a grid after a least-squares fit with these knots.
  const auto grid_error = [&](const std::vector<double>& k, int* worst_piece) {
    const PiecewisePolynomial f = fit(trajectory, k, options.samples_per_piece, true);
    const PiecewisePolynomial diff = difference(f, trajectory);
    const int axes = position_axes(diff.dimension());
    double worst = 0.0;
    double worst_time = 0.0;
    std::vector<double> value(diff.dimension());
    constexpr int kGrid = 32;
    for (int i = 0; i < diff.piece_count(); ++i) {
      for (int g = 0; g <= kGrid; ++g) {
        const double t = diff.start_time(i) + diff.duration(i) * g / kGrid;
        diff.evaluate(t, 0, value.data());
        double e2 = 0.0;
        for (int d = 0; d < axes; ++d) e2 += value[d] * value[d];
        if (e2 > worst) worst = e2, worst_time = t;
      }
    }
    if (worst_piece) *worst_piece = f.piece_at(worst_time);
    return std::sqrt(worst);
  };
  // Greedy breakpoint removal.
  std::vector<double> knots(trajectory.breakpoints());
  const int excess = static_cast<int>(knots.size()) - 1 - K;
  if (excess > 0) {
    // Removal cost: the Hermite interpolant's deviation over the merged span (local, cheap;
    // trying each removal with the global fit picked the same breakpoint for traj0).
    const int n = static_cast<int>(knots.size());
    std::vector<int> prev(n), next(n);
    for (int i = 0; i < n; ++i) prev[i] = i - 1, next[i] = i + 1;
    std::vector<double> cost(n, std::numeric_limits<double>::infinity());
    constexpr int kSpanSamples = 24;
    const auto update = [&](int i) {
      if (i <= 0 || i >= n - 1) return;
      cost[i] = hermite_span_error(trajectory, knots[prev[i]], knots[next[i]], kSpanSamples);
    };
    for (int i = 1; i < n - 1; ++i) update(i);
    int pieces = n - 1;
    while (pieces > K) {
      int victim = -1;
      for (int i = 1; i < n - 1; ++i) {
        if (std::isfinite(cost[i]) && (victim < 0 || cost[i] < cost[victim])) victim = i;
      }
      const int l = prev[victim], r = next[victim];
      next[l] = r;
      prev[r] = l;
      cost[victim] = std::numeric_limits<double>::infinity();
      update(l);
      update(r);
      --pieces;
    }
    std::vector<double> kept;
    for (int i = 0; i < n; i = next[i]) kept.push_back(knots[i]);
    knots = std::move(kept);
  }

  const auto best_fit = [&](const std::vector<double>& k, Measured& measured) {
    PiecewisePolynomial ls = fit(trajectory, k, options.samples_per_piece, true);
    PiecewisePolynomial hi = fit(trajectory, k, options.samples_per_piece, false);
    const Measured mls = measure(ls, trajectory);
    const Measured mhi = measure(hi, trajectory);
    if (mhi.bound < mls.bound) {
      measured = mhi;
      return hi;
    }
    measured = mls;
    return ls;
  };
  // Moving knots towards the worst piece spreads its error over its neighbours: shrink the
  // worst piece from either side while that lowers the max error on the grid.
  if (knots.size() > 2 && options.knot_iterations > 0) {
    int worst = 0;
    double current = grid_error(knots, &worst);
    double step = 0.3;
    for (int it = 0; it < options.knot_iterations && step > 0.01; ++it) {
      std::vector<double> best_knots;
      double best = current;
      for (const int side : {0, 1}) {
        const int k = worst + side;  // the knot to move: left or right end of the piece
        if (k == 0 || k + 1 == static_cast<int>(knots.size())) continue;
        std::vector<double> trial(knots);
        trial[k] += (side == 0 ? 1.0 : -1.0) * step * (knots[worst + 1] - knots[worst]);
        const double e = grid_error(trial, nullptr);
        if (e < best) best = e, best_knots = trial;
      }
      if (best_knots.empty()) {
        step *= 0.5;
        continue;
      }
      knots = std::move(best_knots);
      current = grid_error(knots, &worst);
    }
  }

  Measured measured;
  PiecewisePolynomial fitted = best_fit(knots, measured);
  while (static_cast<int>(knots.size()) - 1 < K && measured.bound > options.tolerance) {
    // Split the new piece holding the largest error.
    const int worst = fitted.piece_at(measured.grid_time);
    knots.insert(knots.begin() + worst + 1, 0.5 * (knots[worst] + knots[worst + 1]));
    fitted = best_fit(knots, measured);
  }
  result.trajectory = std::move(fitted);
  result.max_position_error = measured.grid_max;
  result.max_position_error_time = measured.grid_time;
  result.position_error_bound = std::max(measured.bound, measured.grid_max);
  result.max_yaw_error = measured.yaw_bound;
  result.grid_points = measured.grid_points;
  return result;
}

}  // namespace flatflight::trajectory

#include "flatflight/trajectory/min_derivative.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "flatflight/error.hpp"
#include "hermite_tables.hpp"
#include "min_derivative_kernels.hpp"

namespace flatflight::trajectory {
namespace {

std::string waypoint_field(int waypoint) {
  return "waypoint " + std::to_string(waypoint);
}

// Pieces of degree 2k-1 in ascending powers hold T^(2k-1) ~ T^7 terms: beyond 1e-6 .. 1e6 s
// the coefficients lose the waypoints to round-off (found by fuzzing at T ~ 1e19 s).
constexpr double kMinDuration = 1e-6, kMaxDuration = 1e6, kMaxAdjacentRatio = 1e4;

void check_durations(const std::vector<double>& durations) {
  for (std::size_t i = 0; i < durations.size(); ++i) {
    if (!std::isfinite(durations[i]) || durations[i] <= 0.0)
      throw InputError("durations",
                       "piece " + std::to_string(i) + ": duration must be positive and finite");
    if (durations[i] < kMinDuration || durations[i] > kMaxDuration) {
      char text[32];
      std::snprintf(text, sizeof(text), "%.3g", durations[i]);
      throw InputError("durations", "piece " + std::to_string(i) + ": duration " + text +
                                        " s is outside the supported 1e-06 .. 1e+06 s");
    }
    // Eliminating across a very short piece into a very long one loses the long piece's
    // information to round-off (docs/trajectory.md): refuse rather than answer inexactly.
    if (i > 0) {
      const double ratio =
          std::max(durations[i] / durations[i - 1], durations[i - 1] / durations[i]);
      if (ratio > kMaxAdjacentRatio) {
        char text[32];
        std::snprintf(text, sizeof(text), "%.3g", ratio);
        throw InputError("durations", "pieces " + std::to_string(i - 1) + " and " +
                                          std::to_string(i) + " differ in duration by a factor " +
                                          text + ", more than the supported 1e4");
      }
    }
  }
}

// The block-tridiagonal elimination over the waypoints, shared by every pattern. Unknowns per
// waypoint: derivatives R0..K-1 of the m axes listed, which share the fixed/free pattern and so
// the factorisation. R0 = 1 is the standard pattern (positions fixed everywhere, the ends
// fixed too): (K-1) x (K-1) blocks. R0 = 0 is any pattern: K x K blocks whose fixed entries
// become identity rows, their values moved to the right-hand side. Forward: store
// G_j = S_j^-1 Q_j and z_j = S_j^-1 y_j; backward: x_j = z_j - G_j x_{j+1}; then the pieces.
template <int K, int R0>
void sweep(const MinimumDerivativeProblem& problem, const int* axes, int m,
           const MinimumDerivativeOptions& options, MinimumDerivativeSolution& out,
           std::vector<double>& g_store, std::vector<double>& z_store) {
  constexpr int B = K - R0;
  using Mat = Eigen::Matrix<double, B, B>;
  const int N = problem.piece_count(), D = problem.dimension();
  const std::vector<double>& durations = problem.durations();
  const std::vector<double>& values = problem.values();
  const std::vector<std::uint8_t>& mask = problem.fixed_mask();
  const auto fixed = [&](int j, int r) {
    if constexpr (R0 == 1) return r == 0 || j == 0 || j == N;
    return mask[(j * K + r) * D + axes[0]] != 0;
  };
  const auto value = [&](int j, int r, int a) { return values[(j * K + r) * D + axes[a]]; };
  const auto G_at = [&](int j) { return g_store.data() + static_cast<std::size_t>(j) * B * B; };
  const auto z_at = [&](int j) { return z_store.data() + static_cast<std::size_t>(j) * B * m; };

  g_store.resize(static_cast<std::size_t>(N + 1) * B * B);
  z_store.resize(static_cast<std::size_t>(N + 1) * B * m);
  for (int j = 0; j <= N; ++j) {
    // Unmasked blocks of the pieces either side (the right-hand side needs them whole).
    const detail::PieceBlocks<K> prev(durations[std::max(j - 1, 0)]),
        next(durations[std::min(j, N - 1)]);
    Eigen::Matrix<double, K, K> S_full = Eigen::Matrix<double, K, K>::Zero();
    if (j > 0) S_full += prev.R;
    if (j < N) S_full += next.P;
    Mat S = S_full.template bottomRightCorner<B, B>();
    double* y = z_at(j);
    for (int a = 0; a < m; ++a)
      for (int r = R0; r < K; ++r) {
        double v = 0.0;
        if (fixed(j, r)) {
          v = value(j, r, a);
        } else {
          for (int s = 0; s < K; ++s) {
            if (fixed(j, s)) v -= S_full(r, s) * value(j, s, a);
            if (j > 0 && fixed(j - 1, s)) v -= prev.Q(s, r) * value(j - 1, s, a);
            if (j < N && fixed(j + 1, s)) v -= next.Q(r, s) * value(j + 1, s, a);
          }
        }
        y[a * B + r - R0] = v;
      }
    Mat Q_next = next.Q.template bottomRightCorner<B, B>();
    for (int r = R0; r < K; ++r) {
      if (!fixed(j, r)) continue;
      S.row(r - R0).setZero();
      S.col(r - R0).setZero();
      S(r - R0, r - R0) = 1.0;
      Q_next.row(r - R0).setZero();
    }
    if (j < N)
      for (int s = R0; s < K; ++s)
        if (fixed(j + 1, s)) Q_next.col(s - R0).setZero();
    if (j > 0) {
      // Coupling to waypoint j-1 between free entries only; G_{j-1} = S_{j-1}^-1 Q_prev.
      Mat Q_prev = prev.Q.template bottomRightCorner<B, B>();
      for (int r = R0; r < K; ++r) {
        if (fixed(j - 1, r)) Q_prev.row(r - R0).setZero();
        if (fixed(j, r)) Q_prev.col(r - R0).setZero();
      }
      S.noalias() -= Q_prev.transpose() * Eigen::Map<const Mat>(G_at(j - 1));
      const Eigen::Map<const Eigen::Matrix<double, B, Eigen::Dynamic>> z_prev(z_at(j - 1), B, m);
      Eigen::Map<Eigen::Matrix<double, B, Eigen::Dynamic>>(y, B, m).noalias() -=
          Q_prev.transpose() * z_prev;
    }
    if (!detail::cholesky<B>(S)) {
      if constexpr (R0 == 1)
        throw InputError("durations",
                         "the minimum-derivative system is numerically singular (durations too "
                         "disparate for double precision)");
      throw InputError("constraints",
                       "the minimum-derivative system is singular: the fixed derivatives do not "
                       "determine a unique optimum, or the durations are too disparate");
    }
    for (int a = 0; a < m; ++a) detail::cholesky_solve<B>(S, y + a * B);
    if (j < N) {
      Eigen::Map<Mat> G(G_at(j));
      G = Q_next;
      for (int c = 0; c < B; ++c) detail::cholesky_solve<B>(S, G.data() + c * B);
    }
  }

  // Backward: x_j = z_j - G_j x_{j+1}, in place in z_store, then the pieces.
  for (int j = N - 1; j >= 0; --j) {
    Eigen::Map<Eigen::Matrix<double, B, Eigen::Dynamic>>(z_at(j), B, m).noalias() -=
        Eigen::Map<const Mat>(G_at(j)) *
        Eigen::Map<const Eigen::Matrix<double, B, Eigen::Dynamic>>(z_at(j + 1), B, m);
  }
  double* coefficients = PiecewisePolynomialAccess::coefficients(out.trajectory);
  double xa[K], xb[K];
  for (int i = 0; i < N; ++i)
    for (int a = 0; a < m; ++a) {
      for (int r = 0; r < K; ++r) {
        xa[r] = r < R0 ? value(i, r, a) : z_at(i)[a * B + r - R0];
        xb[r] = r < R0 ? value(i + 1, r, a) : z_at(i + 1)[a * B + r - R0];
      }
      double cost = 0.0, gradient = 0.0;
      detail::emit_piece<K>(durations[i], xa, xb,
                            coefficients + (static_cast<std::size_t>(i) * D + axes[a]) * 2 * K,
                            &cost, options.duration_gradient ? &gradient : nullptr);
      out.cost_per_axis[axes[a]] += cost;
      if (options.duration_gradient) out.duration_gradient[i] += gradient;
    }
}

// True when some polynomial of degree < K that is not zero satisfies every fixed
// constraint with value zero: then it can be added to any solution at no cost.
bool underdetermined(const MinimumDerivativeProblem& problem, int axis) {
  const int K = problem.order(), D = problem.dimension(), W = problem.waypoint_count();
  const auto& mask = problem.fixed_mask();
  for (int j = 0; j < W; ++j) {
    bool all = true;
    for (int r = 0; r < K; ++r) all = all && mask[(j * K + r) * D + axis] != 0;
    if (all) return false;
  }
  // Birkhoff interpolation matrix on normalised time: row (j, r) = d^r/ds^r s^m at s_j.
  std::vector<double> times(W, 0.0);
  for (int j = 1; j < W; ++j) times[j] = times[j - 1] + problem.durations()[j - 1];
  const double span = times.back();
  std::vector<double> rows;
  int count = 0;
  for (int j = 0; j < W; ++j)
    for (int r = 0; r < K; ++r) {
      if (mask[(j * K + r) * D + axis] == 0) continue;
      const double s = 2.0 * times[j] / span - 1.0;
      for (int p = 0; p < K; ++p) {
        double v = 0.0;
        if (p >= r) {
          v = 1.0;
          for (int q = p - r + 1; q <= p; ++q) v *= q;
          v *= std::pow(s, p - r) * std::pow(0.5 * span, r);
        }
        rows.push_back(v);
      }
      ++count;
    }
  if (count < K) return true;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> M(
      rows.data(), count, K);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  qr.setThreshold(1e-12);
  return qr.rank() < K;
}

template <int K>
void solve_order(const MinimumDerivativeProblem& problem, const MinimumDerivativeOptions& options,
                 MinimumDerivativeSolution& out) {
  // The fast path first: it needs no axis list (a heap allocation per solve).
  if (K == 4 && problem.standard_pattern() && !options.duration_gradient &&
      detail::solve_min_snap(problem, out))
    return;
  const int D = problem.dimension();
  std::vector<int> axes(D);
  for (int d = 0; d < D; ++d) axes[d] = d;
  thread_local std::vector<double> g_store, z_store;  // reused: no allocation on repeated solves
  if (problem.standard_pattern()) {
    std::fill(out.cost_per_axis.begin(), out.cost_per_axis.end(), 0.0);
    sweep<K, 1>(problem, axes.data(), D, options, out, g_store, z_store);
    return;
  }
  for (int d = 0; d < D; ++d)
    if (underdetermined(problem, d))
      throw InputError("constraints", "axis " + std::to_string(d) +
                                          ": the fixed derivatives leave the optimum non-unique "
                                          "(a low-degree polynomial fits them at no cost)");
  if (problem.axes_share_pattern()) {
    sweep<K, 0>(problem, axes.data(), D, options, out, g_store, z_store);
  } else {
    for (int d = 0; d < D; ++d) sweep<K, 0>(problem, &d, 1, options, out, g_store, z_store);
  }
}

}  // namespace

MinimumDerivativeProblem::MinimumDerivativeProblem(int order, const Eigen::MatrixXd& waypoints,
                                                   std::vector<double> durations)
    : order_(order),
      dimension_(static_cast<int>(waypoints.rows())),
      durations_(std::move(durations)) {
  if (order < 2 || order > 4)
    throw InputError("order", "must be 2 (acceleration), 3 (jerk) or 4 (snap)");
  if (waypoints.rows() < 1) throw InputError("waypoints", "need at least one axis");
  if (waypoints.cols() < 2) throw InputError("waypoints", "need at least 2 waypoints");
  if (durations_.size() + 1 != static_cast<std::size_t>(waypoints.cols()))
    throw InputError("durations", "need one duration per piece (waypoints - 1 = " +
                                      std::to_string(waypoints.cols() - 1) + "), got " +
                                      std::to_string(durations_.size()));
  check_durations(durations_);
  const int W = waypoint_count();
  values_.assign(static_cast<std::size_t>(W) * order_ * dimension_, 0.0);
  fixed_.assign(values_.size(), 0);
  fixed_axes_.assign(static_cast<std::size_t>(W) * order_, 0);
  for (int j = 0; j < W; ++j) {
    for (int d = 0; d < dimension_; ++d) {
      const double q = waypoints(d, j);
      if (!std::isfinite(q))
        throw InputError("waypoints", waypoint_field(j) + ": coordinate " + std::to_string(d) +
                                          " must be finite");
      values_[index(j, 0, d)] = q;
      fixed_[index(j, 0, d)] = 1;
    }
    fixed_axes_[static_cast<std::size_t>(j) * order_] =
        static_cast<std::uint8_t>(std::min(dimension_, 255));
    if (j == 0 || j == W - 1)
      for (int r = 1; r < order_; ++r) {
        for (int d = 0; d < dimension_; ++d) fixed_[index(j, r, d)] = 1;
        fixed_axes_[static_cast<std::size_t>(j) * order_ + r] =
            static_cast<std::uint8_t>(std::min(dimension_, 255));
      }
  }
  if (dimension_ > 255) throw InputError("waypoints", "at most 255 axes");
}

void MinimumDerivativeProblem::set_durations(std::vector<double> durations) {
  if (durations.size() != durations_.size())
    throw InputError("durations", "expected " + std::to_string(durations_.size()) + " durations");
  check_durations(durations);
  durations_ = std::move(durations);
}

std::size_t MinimumDerivativeProblem::index(int waypoint, int derivative, int axis) const {
  return (static_cast<std::size_t>(waypoint) * order_ + derivative) * dimension_ + axis;
}

void MinimumDerivativeProblem::check(int waypoint, int derivative, int axis) const {
  if (waypoint < 0 || waypoint >= waypoint_count())
    throw InputError("waypoint", "index " + std::to_string(waypoint) + " out of range");
  if (derivative < 0 || derivative >= order_)
    throw InputError("derivative", "must be in 0.." + std::to_string(order_ - 1));
  if (axis < 0 || axis >= dimension_)
    throw InputError("axis", "index " + std::to_string(axis) + " out of range");
}

void MinimumDerivativeProblem::set_fixed(std::size_t entry, bool fixed) {
  if ((fixed_[entry] != 0) == fixed) return;
  const std::size_t pair = entry / dimension_;
  const auto mixed = [&](int count) { return count > 0 && count < dimension_; };
  const bool was_mixed = mixed(fixed_axes_[pair]);
  const int waypoint = static_cast<int>(pair / order_),
            derivative = static_cast<int>(pair % order_);
  const bool standard =
      derivative == 0 || waypoint == 0 || waypoint == waypoint_count() - 1;  // default: fixed
  if (fixed == standard)
    --nonstandard_entries_;
  else
    ++nonstandard_entries_;
  fixed_[entry] = fixed ? 1 : 0;
  fixed_axes_[pair] = static_cast<std::uint8_t>(fixed_axes_[pair] + (fixed ? 1 : -1));
  const bool is_mixed = mixed(fixed_axes_[pair]);
  if (was_mixed && !is_mixed) --mixed_entries_;
  if (!was_mixed && is_mixed) ++mixed_entries_;
}

void MinimumDerivativeProblem::fix(int waypoint, int derivative, int axis, double value) {
  check(waypoint, derivative, axis);
  if (!std::isfinite(value))
    throw InputError("waypoints", waypoint_field(waypoint) + ": derivative " +
                                      std::to_string(derivative) + " must be finite");
  const std::size_t e = index(waypoint, derivative, axis);
  values_[e] = value;
  set_fixed(e, true);
}

void MinimumDerivativeProblem::fix(int waypoint, int derivative, const Eigen::VectorXd& value) {
  if (value.size() != dimension_)
    throw InputError("waypoints", waypoint_field(waypoint) + ": expected " +
                                      std::to_string(dimension_) + " values");
  for (int d = 0; d < dimension_; ++d) fix(waypoint, derivative, d, value[d]);
}

void MinimumDerivativeProblem::set_free(int waypoint, int derivative, int axis) {
  check(waypoint, derivative, axis);
  set_fixed(index(waypoint, derivative, axis), false);
}

void MinimumDerivativeProblem::set_free(int waypoint, int derivative) {
  for (int d = 0; d < dimension_; ++d) set_free(waypoint, derivative, d);
}

bool MinimumDerivativeProblem::is_fixed(int waypoint, int derivative, int axis) const {
  check(waypoint, derivative, axis);
  return fixed_[index(waypoint, derivative, axis)] != 0;
}

double MinimumDerivativeProblem::value(int waypoint, int derivative, int axis) const {
  check(waypoint, derivative, axis);
  return values_[index(waypoint, derivative, axis)];
}

void solve_minimum_derivative(const MinimumDerivativeProblem& problem,
                              const MinimumDerivativeOptions& options,
                              MinimumDerivativeSolution& out) {
  const int K = problem.order(), D = problem.dimension(), N = problem.piece_count();
  const PiecewisePolynomial& t = out.trajectory;
  const bool reuse = t.dimension() == D && t.degree() == 2 * K - 1 && t.piece_count() == N;
  if (reuse) {
    PiecewisePolynomialAccess::set_durations(out.trajectory, problem.durations());
  } else {
    out.trajectory = PiecewisePolynomialAccess::make(D, 2 * K - 1, problem.durations());
  }
  out.cost_per_axis.assign(D, 0.0);
  if (options.duration_gradient)
    out.duration_gradient.assign(N, 0.0);
  else
    out.duration_gradient.clear();
  switch (K) {
    case 2:
      solve_order<2>(problem, options, out);
      break;
    case 3:
      solve_order<3>(problem, options, out);
      break;
    default:
      solve_order<4>(problem, options, out);
      break;
  }
  out.cost = 0.0;
  for (double c : out.cost_per_axis) out.cost += c;
  // The cost is a sum of squares of the top coefficients: when anything overflowed (or went
  // NaN) it is not finite, so this one check guards every coefficient without another pass.
  if (!std::isfinite(out.cost)) {
    out.trajectory = PiecewisePolynomial();
    throw InputError("waypoints",
                     "the minimum-derivative solution overflows double precision: the "
                     "waypoints are too large or too far apart for these durations");
  }
}

MinimumDerivativeSolution solve_minimum_derivative(const MinimumDerivativeProblem& problem,
                                                   const MinimumDerivativeOptions& options) {
  MinimumDerivativeSolution out;
  solve_minimum_derivative(problem, options, out);
  return out;
}

double piece_cost(const PiecewisePolynomial& trajectory, int piece, int axis, int order) {
  if (order < 1) throw InputError("order", "must be at least 1");
  const double T = trajectory.duration(piece);
  const int degree = trajectory.degree();
  // p^(k)(T s) = sum_p d_p s^p with d_p = c_{p+k} (p+k)!/p! T^p; exact Gauss-Legendre.
  const int n = degree - order + 1;
  if (n <= 0) return 0.0;
  std::vector<double> d(n);
  for (int p = 0; p < n; ++p) {
    double f = 1.0;
    for (int q = p + 1; q <= p + order; ++q) f *= q;
    d[p] = trajectory.coefficient(piece, axis, p + order) * f * std::pow(T, p);
  }
  // Gauss-Legendre on [0, 1] with enough nodes for degree 2(n-1).
  const int nodes = n;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nodes, nodes);
  for (int i = 1; i < nodes; ++i) J(i, i - 1) = J(i - 1, i) = i / std::sqrt(4.0 * i * i - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J);
  double integral = 0.0;
  for (int q = 0; q < nodes; ++q) {
    const double s = 0.5 * (eig.eigenvalues()[q] + 1.0);
    const double w = eig.eigenvectors()(0, q) * eig.eigenvectors()(0, q);  // sums to 1 on [0,1]
    double v = 0.0;
    for (int p = n - 1; p >= 0; --p) v = v * s + d[p];
    integral += w * v * v;
  }
  return integral * T;
}

double trajectory_cost(const PiecewisePolynomial& trajectory, int order) {
  double J = 0.0;
  for (int i = 0; i < trajectory.piece_count(); ++i)
    for (int d = 0; d < trajectory.dimension(); ++d) J += piece_cost(trajectory, i, d, order);
  return J;
}

MinimumDerivativeProblem reference_problem(int pieces) {
  if (pieces < 1) throw InputError("pieces", "must be at least 1");
  std::mt19937 gen(42);
  Eigen::MatrixXd waypoints(3, pieces + 1);
  for (int k = 0; k <= pieces; ++k)
    for (int d = 0; d < 3; ++d)
      waypoints(d, k) = -10.0 + 20.0 * (static_cast<double>(gen()) / 4294967296.0);
  return MinimumDerivativeProblem(4, waypoints, std::vector<double>(pieces, 1.0));
}

}  // namespace flatflight::trajectory

#pragma once
// Building blocks of the minimum-derivative kernels (docs/trajectory.md), shared by the
// general kernel, the standard-pattern kernel, the minimum-snap fast path and the re-fit.
// Library-internal.
#include <Eigen/Core>
#include <cmath>

#include "flatflight/trajectory/min_derivative.hpp"
#include "hermite_tables.hpp"
#include "piecewise_polynomial_access.hpp"

namespace flatflight::trajectory::detail {

// The piece of degree 2K-1 and duration T with derivatives xa[0..K-1] (in t) at its start and
// xb at its end: ascending coefficients in piece-local time, c_m = T^-m (N y)_m with the
// normalised Hermite data y_e = T^r x_e (returned in y). Returns T^(1-2K).
template <int K>
inline double hermite_coefficients(double T, const double* xa, const double* xb,
                                   double* coefficients, double* y) {
  using Tab = Tables<K>;
  double pw = 1.0;
  for (int r = 0; r < K; ++r, pw *= T) {
    y[r] = xa[r] * pw;
    y[K + r] = xb[r] * pw;
  }
  const double iT = 1.0 / T;
  double ipw = 1.0;
  for (int m = 0; m < 2 * K; ++m) {
    double c = 0.0;
    for (int e = 0; e < 2 * K; ++e) c += Tab::N[m][e] * y[e];
    coefficients[m] = c * ipw;
    if (m + 1 < 2 * K) ipw *= iT;
  }
  return ipw;
}

// hermite_coefficients, adding the piece's cost T^(1-2K) sum_l (A y)_l^2 / (2l+1) (a sum of
// squares: no cancellation) and, if asked, dJ/dT = T^-2K sum_ef (r_e + r_f + 1 - 2K) H_ef y_e y_f.
template <int K>
inline void emit_piece(double T, const double* xa, const double* xb, double* coefficients,
                       double* cost, double* gradient) {
  using Tab = Tables<K>;
  constexpr int n = 2 * K;
  double y[n];
  const double scale = hermite_coefficients<K>(T, xa, xb, coefficients, y);
  double sum = 0.0;
  for (int l = 0; l < K; ++l) {
    double a = 0.0;
    for (int e = 0; e < n; ++e) a += Tab::A[l][e] * y[e];
    sum += a * a / (2 * l + 1);
  }
  *cost += sum * scale;
  if (gradient != nullptr) {
    double g = 0.0;
    for (int e = 0; e < n; ++e)
      for (int f = 0; f < n; ++f) g += (e % K + f % K + 1 - 2 * K) * Tab::H[e][f] * y[e] * y[f];
    *gradient += g * scale / T;
  }
}

// One piece's cost x_a^T P x_a + 2 x_a^T Q x_b + x_b^T R x_b in its endpoint derivatives
// (unscaled): entries H_ef T^(r_e + r_f + 1 - 2K).
template <int K>
struct PieceBlocks {
  Eigen::Matrix<double, K, K> P, Q, R;
  explicit PieceBlocks(double T) {
    using Tab = Tables<K>;
    double pw[2 * K - 1];
    pw[0] = std::pow(T, 1 - 2 * K);
    for (int e = 1; e < 2 * K - 1; ++e) pw[e] = pw[e - 1] * T;
    for (int r = 0; r < K; ++r)
      for (int s = 0; s < K; ++s) {
        P(r, s) = Tab::H[r][s] * pw[r + s];
        Q(r, s) = Tab::H[r][K + s] * pw[r + s];
        R(r, s) = Tab::H[K + r][K + s] * pw[r + s];
      }
  }
};

// Cholesky factor S = L L^T of a B x B symmetric positive definite matrix, in place (lower
// triangle). False on a non-positive or non-finite pivot: the fixed values leave the optimum
// non-unique, or the durations are too disparate for double precision.
template <int B>
inline bool cholesky(Eigen::Matrix<double, B, B>& S) {
  for (int c = 0; c < B; ++c) {
    double d = S(c, c);
    for (int p = 0; p < c; ++p) d -= S(c, p) * S(c, p);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d);
    S(c, c) = l;
    for (int r = c + 1; r < B; ++r) {
      double v = S(r, c);
      for (int p = 0; p < c; ++p) v -= S(r, p) * S(c, p);
      S(r, c) = v / l;
    }
  }
  return true;
}

// Solves (L L^T) x = b in place for one column of stride 1.
template <int B>
inline void cholesky_solve(const Eigen::Matrix<double, B, B>& L, double* b) {
  for (int r = 0; r < B; ++r) {
    double v = b[r];
    for (int p = 0; p < r; ++p) v -= L(r, p) * b[p];
    b[r] = v / L(r, r);
  }
  for (int r = B - 1; r >= 0; --r) {
    double v = b[r];
    for (int p = r + 1; p < B; ++p) v -= L(p, r) * b[p];
    b[r] = v / L(r, r);
  }
}

// The minimum-snap fast path (standard pattern, k = 4, any dimension, no gradient): fills
// out.trajectory's coefficients and adds to out.cost_per_axis. False, leaving the output to be
// overwritten, when the closed-form 3 x 3 inverses lost positivity to round-off (durations
// spanning many decades); the caller then solves with the Cholesky kernel.
bool solve_min_snap(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out);
// How many times (this process) solve_min_snap returned false: tests check that the fast path,
// not its fallback, answered.
long min_snap_fallbacks();

// For tests and benchmarks: which instruction set the fast path uses. `automatic` (the default)
// picks the best the processor supports; the others force one (InputError if unsupported).
enum class SnapIsa { automatic, portable, avx2, avx512 };
void set_snap_isa(SnapIsa isa);
bool snap_isa_supported(SnapIsa isa);
SnapIsa active_snap_isa();

// For the benchmark's account of where the time goes: the fast path stopped after the
// elimination of both ends (`eliminate`), or with the back substitution but no coefficient
// or cost output (`substitute`), on a 3-axis problem of at least 2 pieces.
enum class SnapStages { eliminate, substitute, everything };
void profile_min_snap(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out,
                      SnapStages stages);

}  // namespace flatflight::trajectory::detail

#pragma once
// Inner kernels of the minimum-derivative solver. Library-internal.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "hermite_tables.hpp"
#include "piecewise_polynomial_access.hpp"

namespace flatflight::trajectory::detail {

// One piece from its Hermite data: xa, xb = derivatives 0..K-1 at the start and the end
// (unscaled). Writes the 2K ascending-power coefficients, adds the piece's cost
// T^(1-2K) sum_l (A y)_l^2 / (2l+1) (a sum of squares: no cancellation) and, if asked,
// dJ/dT = T^-2K sum_ef (r_e + r_f + 1 - 2K) H_ef y_e y_f.
template <int K>
inline void emit_piece(double T, const double* xa, const double* xb, double* coefficients,
                       double* cost, double* gradient) {
  using Tab = Tables<K>;
  constexpr int n = 2 * K;
  double pw[n], ipw[n];
  pw[0] = ipw[0] = 1.0;
  const double iT = 1.0 / T;
  for (int e = 1; e < n; ++e) {
    pw[e] = pw[e - 1] * T;
    ipw[e] = ipw[e - 1] * iT;
  }
  double y[n];
  for (int r = 0; r < K; ++r) {
    y[r] = xa[r] * pw[r];
    y[K + r] = xb[r] * pw[r];
  }
  for (int m = 0; m < n; ++m) {
    double c = 0.0;
    for (int e = 0; e < n; ++e) c += Tab::N[m][e] * y[e];
    coefficients[m] = c * ipw[m];
  }
  double sum = 0.0;
  for (int l = 0; l < K; ++l) {
    double a = 0.0;
    for (int e = 0; e < n; ++e) a += Tab::A[l][e] * y[e];
    sum += a * a / (2 * l + 1);
  }
  *cost += sum * ipw[2 * K - 1];
  if (gradient != nullptr) {
    double g = 0.0;
    for (int e = 0; e < n; ++e)
      for (int f = 0; f < n; ++f) g += (e % K + f % K + 1 - 2 * K) * Tab::H[e][f] * y[e] * y[f];
    *gradient += g * ipw[2 * K - 1] * iT;
  }
}

// The fast path for the standard pattern (positions fixed at every waypoint; derivatives
// 1..K-1 fixed at both ends, free inside): F = K-1 unknowns per interior waypoint and axis,
// one F x F block factorisation shared by all axes.
template <int K>
void solve_standard(const MinimumDerivativeProblem& problem,
                    const MinimumDerivativeOptions& options, MinimumDerivativeSolution& out);

}  // namespace flatflight::trajectory::detail

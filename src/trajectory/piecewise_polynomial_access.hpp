#pragma once
// Library-internal: lets the solvers fill a trajectory in place without a second validation
// pass over their own (already finite, positive) output.
#include <span>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::trajectory {

struct PiecewisePolynomialAccess {
  // A trajectory with the given shape, durations copied, breakpoints computed, coefficients
  // uninitialised (the caller writes every one).
  static PiecewisePolynomial make(int dimension, int degree, std::span<const double> durations);
  static double* coefficients(PiecewisePolynomial& p) { return p.coefficients_.data(); }
  // Replaces the durations (same count) and recomputes the breakpoints.
  static void set_durations(PiecewisePolynomial& p, std::span<const double> durations);
};

}  // namespace flatflight::trajectory

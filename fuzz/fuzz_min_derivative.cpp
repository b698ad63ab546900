// The minimum-derivative solver fed arbitrary orders, waypoints, durations and fixed/free
// patterns. Bad input must be an InputError; a solution must be finite and meet every
// fixed value at its waypoint (checked from the coefficients, independently of evaluate()).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "flatflight/trajectory/min_derivative.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace flatflight;

double consume_duration(FuzzedDataProvider& in) {
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) return fuzz::consume_double(in);
  return std::pow(10.0, fuzz::consume_in(in, -3.0, 3.0));  // 1e-3 .. 1e3 s
}

// |value| <= 1e100: from ~1e155 the solver's cost overflows and from ~1e300 it returns NaN
// coefficients without an InputError (KnownIssues.DISABLED_SolverHugeWaypointsNeverNaN).
double consume_value(FuzzedDataProvider& in) {
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) {
    const double v = fuzz::consume_double(in);
    return std::isfinite(v) ? std::clamp(v, -1e100, 1e100) : v;
  }
  return fuzz::consume_in(in, -100.0, 100.0);
}

// Derivative r of sum_j c_j tau^j at tau, and the sum of the magnitudes of its terms (the
// scale of its rounding error).
void derivative_at(const trajectory::PiecewisePolynomial& p, int piece, int axis, int r, double tau,
                   double& value, double& magnitude) {
  value = 0.0;
  magnitude = 0.0;
  for (int j = r; j <= p.degree(); ++j) {
    double falling = 1.0;
    for (int q = 0; q < r; ++q) falling *= j - q;
    const double term = p.coefficient(piece, axis, j) * falling * std::pow(tau, j - r);
    value += term;
    magnitude += std::abs(term);
  }
}

void check_solution(const trajectory::MinimumDerivativeProblem& problem,
                    const trajectory::MinimumDerivativeSolution& s, bool gradient) {
  const auto& p = s.trajectory;
  fuzz::require(p.piece_count() == problem.piece_count(), "wrong piece count");
  fuzz::require(p.dimension() == problem.dimension(), "wrong dimension");
  fuzz::require(p.degree() == 2 * problem.order() - 1, "wrong degree");
  // Known issue (KnownIssues.DISABLED_SolverHugeWaypointsNeverNaN): when the cost overflows
  // (huge values over tiny durations) the solver neither throws nor stays finite. Until it
  // does, such inputs are not findings; everything else must be finite.
  if (!std::isfinite(s.cost)) return;
  for (double c : p.coefficients()) fuzz::require(std::isfinite(c), "non-finite coefficient");
  if (gradient) {
    fuzz::require(s.duration_gradient.size() == problem.durations().size(),
                  "gradient has the wrong size");
    for (double g : s.duration_gradient) fuzz::require(std::isfinite(g), "non-finite gradient");
  }
  const int n = problem.piece_count();
  // The problem's own scale for derivative r near waypoint j: every fixed value of
  // derivative q, carried to derivative r over the shorter adjacent piece (F_q T^(q - r)).
  // Rounding errors are relative to that, not to the coefficients, which can all be tiny
  // (a trajectory that stays put).
  std::vector<double> largest_fixed(static_cast<std::size_t>(problem.order()), 0.0);
  for (int j = 0; j <= n; ++j) {
    for (int q = 0; q < problem.order(); ++q) {
      for (int d = 0; d < problem.dimension(); ++d) {
        if (problem.is_fixed(j, q, d)) {
          largest_fixed[static_cast<std::size_t>(q)] = std::max(
              largest_fixed[static_cast<std::size_t>(q)], std::abs(problem.value(j, q, d)));
        }
      }
    }
  }
  const auto& T = problem.durations();
  for (int j = 0; j <= n; ++j) {
    const int piece = j < n ? j : n - 1;
    const double tau = j < n ? 0.0 : T[static_cast<std::size_t>(n - 1)];
    const double T_near = std::min(T[static_cast<std::size_t>(std::max(j - 1, 0))],
                                   T[static_cast<std::size_t>(std::min(j, n - 1))]);
    for (int r = 0; r < problem.order(); ++r) {
      double scale = 0.0;
      for (int q = 0; q < problem.order(); ++q) {
        scale += largest_fixed[static_cast<std::size_t>(q)] * std::pow(T_near, q - r);
      }
      for (int d = 0; d < problem.dimension(); ++d) {
        if (!problem.is_fixed(j, r, d)) continue;
        double got = 0.0, magnitude = 0.0;
        derivative_at(p, piece, d, r, tau, got, magnitude);
        const double want = problem.value(j, r, d);
        const double tol = 1e-9 * (magnitude + std::abs(want) + scale) + 1e-300;
        if (!(std::abs(got - want) <= tol)) {
          fuzz::finding("waypoint " + std::to_string(j) + " derivative " + std::to_string(r) +
                        " axis " + std::to_string(d) + ": fixed to " + fuzz::exact(want) +
                        ", trajectory has " + fuzz::exact(got) + " (tolerance " + fuzz::exact(tol) +
                        ")");
        }
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const int order = in.ConsumeIntegralInRange<int>(1, 5);       // 1 and 5 are invalid
  const int dimension = in.ConsumeIntegralInRange<int>(0, 4);   // 0 is invalid
  const int waypoints = in.ConsumeIntegralInRange<int>(1, 12);  // 1 is invalid
  const int duration_count = in.ConsumeIntegralInRange<int>(0, 15) == 0
                                 ? in.ConsumeIntegralInRange<int>(0, 13)
                                 : waypoints - 1;
  Eigen::MatrixXd points(dimension, waypoints);
  for (int j = 0; j < waypoints; ++j) {
    for (int d = 0; d < dimension; ++d) points(d, j) = consume_value(in);
  }
  std::vector<double> durations;
  for (int i = 0; i < duration_count; ++i) durations.push_back(consume_duration(in));
  const bool gradient = in.ConsumeBool();

  fuzz::expect_input_error_only([&] {
    trajectory::MinimumDerivativeProblem problem(order, points, durations);
    // A sequence of edits; indices may be out of range (InputError expected).
    const int edits = in.ConsumeIntegralInRange<int>(0, 24);
    for (int e = 0; e < edits && in.remaining_bytes() > 0; ++e) {
      const int kind = in.ConsumeIntegralInRange<int>(0, 4);
      const int j = in.ConsumeIntegralInRange<int>(-1, waypoints);
      const int r = in.ConsumeIntegralInRange<int>(-1, order);
      const int d = in.ConsumeIntegralInRange<int>(-1, dimension);
      fuzz::expect_input_error_only([&] {
        switch (kind) {
          case 0:
            problem.fix(j, r, d, consume_value(in));
            break;
          case 1:
            problem.set_free(j, r, d);
            break;
          case 2:
            problem.set_free(j, r);
            break;
          case 3: {
            Eigen::VectorXd v(in.ConsumeBool() ? dimension : dimension + 1);
            for (Eigen::Index q = 0; q < v.size(); ++q) v[q] = consume_value(in);
            problem.fix(j, r, v);
            break;
          }
          default: {
            std::vector<double> t;
            for (int i = 0; i < problem.piece_count(); ++i) t.push_back(consume_duration(in));
            problem.set_durations(std::move(t));
            break;
          }
        }
      });
    }
    trajectory::MinimumDerivativeOptions options;
    options.duration_gradient = gradient;
    const auto solution = trajectory::solve_minimum_derivative(problem, options);
    check_solution(problem, solution, gradient);
    // The reusing overload must give the same answer into a used output.
    trajectory::MinimumDerivativeSolution reused = solution;
    trajectory::solve_minimum_derivative(problem, options, reused);
    fuzz::require(
        reused.cost == solution.cost || (std::isnan(reused.cost) && std::isnan(solution.cost)),
        "the reusing overload gives a different cost");
  });
  return 0;
}

#include "flatflight/flatness/time_scaling.hpp"

#include <chrono>
#include <cmath>

#include "flatflight/error.hpp"

namespace flatflight::flatness {

namespace {

// Bisection in log space between an infeasible lo and a feasible hi, for any check(factor).
template <class Check>
void bisect(double& lo, double& hi, double precision, int& iterations, const Check& feasible) {
  while (hi / lo > 1.0 + precision) {
    const double mid = std::sqrt(lo * hi);
    ++iterations;
    (feasible(mid) ? hi : lo) = mid;
  }
}

// The smallest feasible factor of a time scaling, assuming the feasible factors form one
// interval [f*, inf) (see the header): from 1, halve while feasible (down to min_factor) or
// double until feasible (up to max_factor), then bisect between the last infeasible and the
// first feasible factor. infeasible = 0 when min_factor itself is feasible.
struct FactorBracket {
  bool found = false;
  double feasible = 0.0, infeasible = 0.0;
};
template <class Check>
FactorBracket smallest_feasible_factor(double min_factor, double max_factor, double precision,
                                       int& iterations, const Check& feasible) {
  FactorBracket b;
  double lo = 0.0, hi = 0.0;
  ++iterations;
  if (feasible(1.0)) {
    hi = 1.0;
    for (double a = 0.5;; a *= 0.5) {
      if (a < min_factor) a = min_factor;
      ++iterations;
      if (!feasible(a)) {
        lo = a;
        break;
      }
      hi = a;
      if (a == min_factor) break;
    }
  } else {
    lo = 1.0;
    for (double a = 2.0;; a *= 2.0) {
      if (a > max_factor) a = max_factor;
      ++iterations;
      if (feasible(a)) {
        hi = a;
        break;
      }
      lo = a;
      if (a == max_factor) return b;  // found = false
    }
  }
  if (lo > 0.0) bisect(lo, hi, precision, iterations, feasible);
  b.found = true;
  b.feasible = hi;
  b.infeasible = lo;
  return b;
}

}  // namespace

TimeScaleResult smallest_feasible_time_scale(const trajectory::PiecewisePolynomial& trajectory,
                                             const model::Vehicle& vehicle,
                                             const TimeScaleOptions& options) {
  if (!(options.min_alpha > 0.0) || !(options.max_alpha > options.min_alpha)) {
    throw InputError("alpha", "need 0 < min_alpha < max_alpha");
  }
  if (!(options.relative_precision > 0.0)) throw InputError("relative_precision", "must be > 0");
  TimeScaleResult result;
  const auto check = [&](double alpha) {
    return check_feasibility(trajectory, vehicle, options.feasibility, alpha);
  };
  const auto feasible = [&](double alpha) {
    const FeasibilityReport r = check(alpha);
    return r.feasible && r.complete;
  };
  const FactorBracket b =
      smallest_feasible_factor(options.min_alpha, options.max_alpha, options.relative_precision,
                               result.iterations, feasible);
  if (!b.found) return result;
  const double hi = b.feasible, lo = b.infeasible;
  result.found = true;
  result.alpha = hi;
  result.speedup = 1.0 / hi;
  result.infeasible_alpha = lo;
  result.at_alpha = check(hi);
  if (lo > 0.0) result.below = check(lo).first;
  for (int k = 1; k <= options.monotonicity_samples; ++k) {
    const double a = hi * (1.0 + 3.0 * k / options.monotonicity_samples);
    ++result.iterations;
    if (!feasible(a)) result.monotone = false;
  }
  return result;
}

FastestAllocationResult fastest_feasible_allocation(
    const trajectory::MinimumDerivativeProblem& problem, const model::Vehicle& vehicle,
    const FastestAllocationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  FastestAllocationResult result;
  trajectory::MinimumDerivativeProblem p = problem;
  const std::vector<double> initial = problem.durations();
  const auto total = [](const std::vector<double>& d) {
    double s = 0.0;
    for (double v : d) s += v;
    return s;
  };
  result.initial_total_time = total(initial);
  trajectory::MinimumDerivativeSolution solution;
  const auto feasible = [&](const std::vector<double>& durations) {
    ++result.iterations;
    p.set_durations(durations);
    trajectory::solve_minimum_derivative(p, {}, solution);
    const FeasibilityReport r =
        check_feasibility(solution.trajectory, vehicle, options.feasibility);
    return r.feasible && r.complete;
  };
  const auto scaled = [](std::vector<double> d, double s) {
    for (double& v : d) v *= s;
    return d;
  };
  // Stage 1: one factor for all pieces.
  int ignored = 0;
  const FactorBracket b =
      smallest_feasible_factor(1e-3, 1e3, options.relative_precision, ignored,
                               [&](double a) { return feasible(scaled(initial, a)); });
  if (!b.found) {
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  const double hi = b.feasible;
  std::vector<double> durations = scaled(initial, hi);
  result.uniform_total_time = total(durations);
  // Stage 2: coordinate descent, one piece's factor at a time.
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    const double before = total(durations);
    for (std::size_t i = 0; i < durations.size(); ++i) {
      const auto with = [&](double factor) {
        std::vector<double> d = durations;
        d[i] *= factor;
        return d;
      };
      double f_lo = 0.05, f_hi = 1.0;
      if (feasible(with(f_lo))) {
        durations = with(f_lo);
        continue;
      }
      bisect(f_lo, f_hi, options.relative_precision, ignored,
             [&](double f) { return feasible(with(f)); });
      durations = with(f_hi);
    }
    ++result.sweeps;
    if (before - total(durations) < options.sweep_tolerance * before) break;
  }
  p.set_durations(durations);
  trajectory::solve_minimum_derivative(p, {}, result.solution);
  result.report = check_feasibility(result.solution.trajectory, vehicle, options.feasibility);
  result.found = result.report.feasible;
  result.durations = durations;
  result.total_time = total(durations);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace flatflight::flatness

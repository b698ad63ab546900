#pragma once
// Searches over time scalings for the fastest feasible flight (feasibility.hpp checks each
// candidate): one factor for the whole trajectory, or one per piece of a minimum-derivative
// problem. Both bracket the smallest feasible factor by halving or doubling from 1 and then
// bisect in log space (src/flatness/time_scaling.cpp, one loop for both).
#include <optional>
#include <vector>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::flatness {

// Uniform time scaling. feasible(alpha) is found by bisection on alpha in log space, which
// assumes that the feasible alphas form one interval [alpha*, inf). That holds for the
// speed limit (|v| ~ 1/alpha), the tilt (the thrust vector a/alpha^2 + g e3 turns away
// from e3 monotonically as alpha falls) and, for most trajectories, the maximum rotor force;
// it can fail for the MINIMUM rotor force and near free fall: a trajectory that accelerates
// downwards harder than g (a_z < -g, a flip) is feasible inverted at alpha = 1, passes
// through free fall (zero thrust, rotors below their minimum) at alpha = sqrt(-a_z / g)
// and is feasible again at large alpha. The result then is one alpha of the boundary, not
// necessarily the smallest; check_monotone samples alphas above it to detect this.
struct TimeScaleOptions {
  double min_alpha = 1e-3, max_alpha = 1e3;
  double relative_precision = 1e-4;  // on alpha
  int monotonicity_samples = 0;      // > 0: also check this many alphas in (alpha*, 4 alpha*]
  FeasibilityOptions feasibility;
};

struct TimeScaleResult {
  bool found = false;              // a feasible alpha in [min_alpha, max_alpha]
  double alpha = 0.0;              // smallest feasible alpha found (within relative_precision)
  double speedup = 0.0;            // 1 / alpha: > 1 means the trajectory can be flown faster
  double infeasible_alpha = 0.0;   // the largest infeasible alpha bracketing it (0: none)
  int iterations = 0;              // feasibility checks
  bool monotone = true;            // false when a sampled alpha above alpha was infeasible
  FeasibilityReport at_alpha;      // the report at alpha
  std::optional<Violation> below;  // why alpha / (1 + precision) fails
};

TimeScaleResult smallest_feasible_time_scale(const trajectory::PiecewisePolynomial& trajectory,
                                             const model::Vehicle& vehicle,
                                             const TimeScaleOptions& options = {});

// The fastest time allocation of a minimum-derivative trajectory within the
// vehicle's limits. Stage 1 scales all durations of `problem` by one factor (bisection,
// re-solving each time, as above); stage 2 shrinks each piece in turn by bisection on its
// own factor while the re-solved trajectory stays feasible, in sweeps until a sweep gains
// less than `sweep_tolerance` of the total time. This is a coordinate-descent heuristic:
// the result is a local optimum of the total time, not a certified global one.
struct FastestAllocationOptions {
  int max_sweeps = 6;
  double sweep_tolerance = 1e-3;     // relative gain in total time that ends the sweeps
  double relative_precision = 1e-3;  // on each bisected factor
  FeasibilityOptions feasibility;
};

struct FastestAllocationResult {
  bool found = false;
  std::vector<double> durations;
  trajectory::MinimumDerivativeSolution solution;
  double initial_total_time = 0.0;  // of problem.durations()
  double uniform_total_time = 0.0;  // after stage 1
  double total_time = 0.0;          // after stage 2
  int sweeps = 0;
  int iterations = 0;  // feasibility checks (each with one solve)
  double seconds = 0.0;
  FeasibilityReport report;  // of the result
};

FastestAllocationResult fastest_feasible_allocation(
    const trajectory::MinimumDerivativeProblem& problem, const model::Vehicle& vehicle,
    const FastestAllocationOptions& options = {});

}  // namespace flatflight::flatness

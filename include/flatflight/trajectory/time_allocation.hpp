#pragma once
// Choosing the piece durations T_i.
//
// (a) A heuristic: each piece flown as a rest-to-rest trapezoidal (or triangular) speed
//     profile over the straight-line distance between its waypoints.
// (b) Optimisation of J(T) + rho * sum T_i, and of J(T) at a fixed total time, with the
//     analytic gradient dJ/dT_i from solve_minimum_derivative (envelope theorem). The
//     durations are optimised in log coordinates T_i = exp(s_i) (positive by construction);
//     the fixed-total case uses T_i = total * softmax(s)_i. Limited-memory BFGS with a
//     backtracking line search.
// (c) The fastest allocation within a vehicle's limits lives in flatness/, on this API.
#include <Eigen/Core>
#include <vector>

#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::trajectory {

// (a) For waypoints one per column: T_i = time to travel |q_{i+1} - q_i| from rest to rest
// with |v| <= max_speed and |a| <= max_acceleration, at least min_duration. Throws InputError
// ("max_speed", "max_acceleration", "waypoints") on non-positive limits or non-finite points.
std::vector<double> trapezoidal_durations(const Eigen::MatrixXd& waypoints, double max_speed,
                                          double max_acceleration, double min_duration = 1e-3);

struct TimeAllocationOptions {
  int max_iterations = 200;
  // Stop when the gradient norm in log coordinates falls below this times (1 + |objective|).
  double relative_tolerance = 1e-9;
  double min_duration = 1e-4;  // durations are kept at or above this (s)
};

struct TimeAllocationResult {
  std::vector<double> durations;
  MinimumDerivativeSolution solution;  // at the final durations
  double objective = 0.0;              // J + rho sum T (time-weighted) or J (fixed total)
  int iterations = 0;
  int solves = 0;        // minimum-derivative solves, line search included
  double seconds = 0.0;  // wall time taken
  bool converged = false;
};

// (b) min_T J(T) + time_weight * sum T_i, starting from problem.durations(). time_weight > 0.
TimeAllocationResult optimize_durations(const MinimumDerivativeProblem& problem, double time_weight,
                                        const TimeAllocationOptions& options = {});

// (b) min_T J(T) subject to sum T_i = total_time, starting from problem.durations() rescaled
// to total_time. total_time > 0.
TimeAllocationResult optimize_durations_fixed_total(const MinimumDerivativeProblem& problem,
                                                    double total_time,
                                                    const TimeAllocationOptions& options = {});

}  // namespace flatflight::trajectory

#pragma once
// Minimum-derivative piecewise polynomials through waypoints [MK11, Ric16, Wang22].
//
// Minimises J = sum_axes sum_pieces int_0^{T_i} |p^(k)(tau)|^2 dtau (no 1/2) for k = 2
// (minimum acceleration), 3 (jerk) or 4 (snap), over pieces of degree 2k-1 through N+1
// waypoints with given durations T_1..T_N. At every waypoint j and for every derivative
// r = 0..k-1 and axis d, the value sigma_d^(r)(t_j) is either fixed or free. Derivatives
// 0..k-1 are continuous everywhere by construction; at a waypoint where derivative r is free,
// optimality makes derivatives r..2k-2 continuous too (all of 0..2k-2 when 1..k-1 are free).
//
// Design (docs/trajectory.md): the unknowns are the free endpoint derivatives; each piece's
// cost is a quadratic form in its two endpoint states with closed-form blocks in powers of
// 1/T, so the optimality conditions form a block-tridiagonal symmetric positive definite
// system (k x k blocks, or (k-1) x (k-1) when positions are fixed), solved in O(N) time and
// memory by one forward elimination sweep and one backward sweep that also writes the
// coefficients. Axes that share a fixed/free pattern share one factorisation.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::trajectory {

class MinimumDerivativeProblem {
 public:
  // order k in {2, 3, 4}; waypoints one per column (dimension = rows, N + 1 = cols >= 2);
  // durations N positive finite numbers. Starts rest to rest: every waypoint's position is
  // fixed to the given one, derivatives 1..k-1 are fixed to zero at the first and the last
  // waypoint and free at the interior ones. Throws InputError ("order", "waypoints",
  // "durations") on bad input.
  MinimumDerivativeProblem(int order, const Eigen::MatrixXd& waypoints,
                           std::vector<double> durations);

  int order() const { return order_; }
  int dimension() const { return dimension_; }
  int piece_count() const { return static_cast<int>(durations_.size()); }
  int waypoint_count() const { return piece_count() + 1; }
  const std::vector<double>& durations() const { return durations_; }
  // Replaces the durations (same count, positive, finite), keeping the constraints.
  void set_durations(std::vector<double> durations);

  // Fix derivative `derivative` (0..k-1) of `axis` at `waypoint` to `value` (finite).
  void fix(int waypoint, int derivative, int axis, double value);
  // Fix all axes at once (value.size() == dimension()).
  void fix(int waypoint, int derivative, const Eigen::VectorXd& value);
  // Leave it free (all axes when axis is omitted).
  void set_free(int waypoint, int derivative, int axis);
  void set_free(int waypoint, int derivative);

  bool is_fixed(int waypoint, int derivative, int axis) const;
  // The fixed value (0 for a free one, unless it was fixed before).
  double value(int waypoint, int derivative, int axis) const;

  // Storage, for the solver: entry (waypoint j, derivative r, axis d) at index
  // (j * order() + r) * dimension() + d.
  const std::vector<double>& values() const { return values_; }
  const std::vector<std::uint8_t>& fixed_mask() const { return fixed_; }
  // True when every (waypoint, derivative) is fixed for all axes or for none.
  bool axes_share_pattern() const { return mixed_entries_ == 0; }
  // True when the pattern is the constructor's (positions fixed everywhere, derivatives
  // 1..k-1 fixed at both ends and free inside), whatever the fixed values: the fast path.
  bool standard_pattern() const { return nonstandard_entries_ == 0; }

 private:
  std::size_t index(int waypoint, int derivative, int axis) const;
  void check(int waypoint, int derivative, int axis) const;
  void set_fixed(std::size_t entry_index, bool fixed);

  int order_ = 4;
  int dimension_ = 3;
  std::vector<double> durations_;
  std::vector<double> values_;
  std::vector<std::uint8_t> fixed_;
  std::vector<std::uint8_t> fixed_axes_;  // per (waypoint, derivative): how many axes fixed
  std::size_t mixed_entries_ = 0;         // (waypoint, derivative) pairs with 0 < count < D
  std::size_t nonstandard_entries_ = 0;   // entries whose fixed/free differs from the default
};

struct MinimumDerivativeOptions {
  // Also compute dJ/dT_i (the envelope theorem: the partial derivative of piece i's cost
  // with its endpoint states held at the optimum).
  bool duration_gradient = false;
};

struct MinimumDerivativeSolution {
  PiecewisePolynomial trajectory;         // dimension() axes, degree 2k - 1
  double cost = 0.0;                      // J as defined above, all axes
  std::vector<double> cost_per_axis;      // J split by axis
  std::vector<double> duration_gradient;  // dJ/dT_i, when asked for; else empty
};

// The unique optimum, in O(N) time and memory. Throws InputError("constraints", ...) when the
// fixed values leave it non-unique (e.g. every derivative free at both ends of a single
// piece) or the system is numerically singular.
MinimumDerivativeSolution solve_minimum_derivative(const MinimumDerivativeProblem& problem,
                                                   const MinimumDerivativeOptions& options = {});

// Same, writing into `out` (whose storage is reused when its shape matches: no allocation
// on repeated solves of same-size problems, e.g. in time allocation).
void solve_minimum_derivative(const MinimumDerivativeProblem& problem,
                              const MinimumDerivativeOptions& options,
                              MinimumDerivativeSolution& out);

// The cost of one piece of degree <= 2k-1 from its coefficients (ascending powers,
// piece-local time), exactly: int_0^T (p^(k))^2 by k-point Gauss-Legendre quadrature. For
// tests and for trajectories that did not come from the solver.
double piece_cost(const PiecewisePolynomial& trajectory, int piece, int axis, int order);
// Sum over pieces and axes.
double trajectory_cost(const PiecewisePolynomial& trajectory, int order);

// The reference problem (other solvers are measured on it): N pieces of 1 s; waypoints
// from std::mt19937 gen(42), for k = 0..N and x, y, z in that order,
// coord = -10 + 20 * (gen() / 4294967296.0); rest to rest (minimum snap, k = 4).
// J = 3.761692193543e+06 for N = 10 and 8.187026897750e+07 for N = 1000.
MinimumDerivativeProblem reference_problem(int pieces);

}  // namespace flatflight::trajectory

#pragma once
// Re-fitting a trajectory into fewer degree-7 pieces (a Crazyflie holds at most 31), with the
// position error measured and bounded, and exact maxima of derivative norms over a
// trajectory (max speed, max acceleration) by Bernstein branch and bound.
//
// Method (docs/formats.md): the new breakpoints are a subset of the old ones, chosen by
// greedily removing the breakpoint whose removal costs least (the max deviation of the
// degree-7 Hermite interpolant of the original over the merged span); pieces are split at
// their midpoint while fewer than max_pieces are used and the error is above tolerance. The
// new trajectory is C^3 by construction: its unknowns are the position, velocity,
// acceleration and jerk at the new breakpoints (degree-7 Hermite pieces), fitted to dense
// samples of the original by linear least squares, with the first and last breakpoints' data
// taken from the original (so rest-to-rest stays rest-to-rest). The error is then bounded
// over the whole time range, not just at samples.
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::trajectory {

// max over t in [0, T] of |d^derivative/dt^derivative (trajectory axes first_axis ..
// first_axis + axis_count - 1)| (Euclidean norm), found by branch and bound on the Bernstein
// coefficients of the squared norm on each piece: `value` is attained at `time` (a lower
// bound) and `upper_bound` holds for every t, with upper_bound <= value * (1 +
// relative_tolerance) + absolute_tolerance. Throws InputError on an empty trajectory or axes
// out of range.
struct NormMaximum {
  double value = 0.0;
  double time = 0.0;
  double upper_bound = 0.0;
};
NormMaximum max_norm(const PiecewisePolynomial& trajectory, int derivative, int first_axis,
                     int axis_count, double relative_tolerance = 1e-9,
                     double absolute_tolerance = 1e-14);

// a - b as one piecewise polynomial over the union of both breakpoint sets (breakpoints
// closer than 1e-12 of the duration merged). Dimensions must match and the total durations
// agree to 1e-9 relative (InputError otherwise).
PiecewisePolynomial difference(const PiecewisePolynomial& a, const PiecewisePolynomial& b);

struct RefitOptions {
  int max_pieces = 31;         // K >= 1
  double tolerance = 0.0;      // m: stop splitting once the position error bound is below it
  int samples_per_piece = 48;  // least-squares samples per new piece (>= 8)
  // Knot moves tried (each one least-squares fit) to lower the max error; 0 keeps the knots
  // chosen among the original breakpoints.
  int knot_iterations = 60;
};

struct RefitResult {
  PiecewisePolynomial trajectory;  // degree 7, same dimension, at most max_pieces pieces
  // Position error |p_new(t) - p(t)| over axes 0..2 (all axes when dimension < 3): the max
  // found on the grid below and an upper bound valid for all t (max_norm on the difference).
  double max_position_error = 0.0;
  double max_position_error_time = 0.0;
  double position_error_bound = 0.0;
  double max_yaw_error = 0.0;  // rad, axis 3 of a 4-dimensional trajectory (bound)
  int grid_points = 0;         // dense grid: 64 points per piece of the common refinement
  bool exact = false;          // true when the input already fit (copied, degree padded)
};

// Throws InputError("max_pieces") when K < 1, InputError("trajectory") when empty.
RefitResult refit(const PiecewisePolynomial& trajectory, const RefitOptions& options = {});

}  // namespace flatflight::trajectory

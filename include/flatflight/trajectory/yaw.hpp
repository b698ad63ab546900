#pragma once
// Yaw: a 1-D minimum-acceleration (k = 2) or minimum-jerk (k = 3) problem over the same
// piece durations as the position trajectory, solved by solve_minimum_derivative.
//
// Angles are unwrapped before solving (each target is moved by a multiple of 2 pi to lie
// within pi of the previous one), so the planned yaw never turns the long way round, and the
// result is continuous (no 2 pi jumps); wrap it only for display.
#include <optional>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::trajectory {

// Moves angles[i] by multiples of 2 pi so that |angles[i] - angles[i-1]| <= pi.
std::vector<double> unwrap_angles(std::vector<double> angles);

struct YawProblem {
  int order = 3;                           // 2: minimum acceleration, 3: minimum jerk
  std::vector<double> durations;           // N pieces, as the position trajectory's
  std::vector<std::optional<double>> yaw;  // N + 1 waypoints: fixed yaw (rad) or free
  // Yaw derivatives 1..k-1 at the first and last waypoint: zero (rest) when true, else free.
  bool rest_at_ends = true;
};

// 1-D trajectory of degree 2k-1. A waypoint without a fixed yaw is free (the optimiser
// chooses it); when none is fixed, the first is fixed to 0. Throws InputError ("order",
// "durations", "yaw") on bad input.
PiecewisePolynomial plan_yaw(const YawProblem& problem);

struct FaceTravelOptions {
  int order = 3;
  // Below this horizontal speed (m/s) the heading is taken from the chord to the next (or,
  // at the last waypoint, from the previous) waypoint and the yaw rate is left free.
  double min_speed = 0.05;
  // Used when every chord is shorter than 1e-9 m (purely vertical flight): yaw stays here.
  double default_yaw = 0.0;
};

// "Face the direction of travel": at every waypoint of `position` (dimension >= 2; x, y used),
// yaw = atan2(vy, vx) and yaw rate = (vx ay - vy ax) / (vx^2 + vy^2) where the horizontal
// speed allows it, unwrapped; 1-D result over the same durations.
PiecewisePolynomial plan_yaw_facing_travel(const PiecewisePolynomial& position,
                                           const FaceTravelOptions& options = {});

}  // namespace flatflight::trajectory

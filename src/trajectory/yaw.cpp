#include "flatflight/trajectory/yaw.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::trajectory {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// `angle` moved by a multiple of 2 pi to lie within pi of `reference`.
double nearest_turn(double angle, double reference) {
  return angle - kTwoPi * std::round((angle - reference) / kTwoPi);
}

void check_order(int order) {
  if (order != 2 && order != 3)
    throw InputError("order", "yaw order must be 2 (minimum acceleration) or 3 (minimum jerk)");
}

PiecewisePolynomial solve_yaw(MinimumDerivativeProblem& problem) {
  try {
    return solve_minimum_derivative(problem).trajectory;
  } catch (const InputError& e) {
    throw InputError("yaw", e.message());
  }
}

}  // namespace

std::vector<double> unwrap_angles(std::vector<double> angles) {
  for (std::size_t i = 1; i < angles.size(); ++i)
    angles[i] = nearest_turn(angles[i], angles[i - 1]);
  return angles;
}

PiecewisePolynomial plan_yaw(const YawProblem& problem) {
  check_order(problem.order);
  const std::size_t W = problem.yaw.size();
  if (W < 2) throw InputError("yaw", "need at least 2 waypoints");
  if (problem.durations.size() + 1 != W)
    throw InputError("durations", "need one duration per piece (" + std::to_string(W - 1) + ")");
  std::vector<std::optional<double>> yaw = problem.yaw;
  bool any = false;
  double previous = 0.0;
  for (std::size_t j = 0; j < W; ++j) {
    if (!yaw[j]) continue;
    if (!std::isfinite(*yaw[j]))
      throw InputError("yaw", "waypoint " + std::to_string(j) + ": yaw must be finite");
    // [unwrap] each fixed yaw within pi of the previous fixed one: never the long way round.
    if (any) yaw[j] = nearest_turn(*yaw[j], previous);
    previous = *yaw[j];
    any = true;
  }
  if (!any) yaw[0] = 0.0;
  Eigen::MatrixXd targets = Eigen::MatrixXd::Zero(1, static_cast<Eigen::Index>(W));
  for (std::size_t j = 0; j < W; ++j)
    if (yaw[j]) targets(0, static_cast<Eigen::Index>(j)) = *yaw[j];
  MinimumDerivativeProblem p(problem.order, targets, problem.durations);
  for (std::size_t j = 0; j < W; ++j)
    if (!yaw[j]) p.set_free(static_cast<int>(j), 0);
  if (!problem.rest_at_ends)
    for (int r = 1; r < problem.order; ++r) {
      p.set_free(0, r);
      p.set_free(static_cast<int>(W) - 1, r);
    }
  return solve_yaw(p);
}

PiecewisePolynomial plan_yaw_facing_travel(const PiecewisePolynomial& position,
                                           const FaceTravelOptions& options) {
  check_order(options.order);
  if (position.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (position.dimension() < 2) throw InputError("trajectory", "needs x and y to face travel");
  if (!std::isfinite(options.min_speed) || options.min_speed < 0.0)
    throw InputError("min_speed", "must be non-negative and finite");
  require_finite(options.default_yaw, "default_yaw");
  const int N = position.piece_count(), W = N + 1;
  const int D = position.dimension();
  std::vector<double> xy(static_cast<std::size_t>(W) * 2);
  std::vector<double> sample(static_cast<std::size_t>(3) * D);
  std::vector<double> heading(W), rate(W);
  std::vector<bool> moving(W);
  for (int j = 0; j < W; ++j) {
    position.evaluate_derivatives(position.start_time(j), 2, sample.data());
    xy[2 * j] = sample[0];
    xy[2 * j + 1] = sample[1];
    const double vx = sample[D], vy = sample[D + 1], ax = sample[2 * D], ay = sample[2 * D + 1];
    const double speed2 = vx * vx + vy * vy;
    moving[j] = std::sqrt(speed2) >= options.min_speed && speed2 > 0.0;
    if (moving[j]) {
      heading[j] = std::atan2(vy, vx);
      rate[j] = (vx * ay - vy * ax) / speed2;  // d/dt atan2(vy, vx)
    }
  }
  // Slow waypoints face along the nearest chord of non-zero length (forward first).
  for (int j = 0; j < W; ++j) {
    if (moving[j]) continue;
    bool found = false;
    for (int step : {1, -1}) {
      for (int k = j + step; k >= 0 && k < W && !found; k += step) {
        const double dx = step * (xy[2 * k] - xy[2 * j]),
                     dy = step * (xy[2 * k + 1] - xy[2 * j + 1]);
        if (std::hypot(dx, dy) > 1e-9) {
          heading[j] = std::atan2(dy, dx);
          found = true;
        }
      }
      if (found) break;
    }
    if (!found) heading[j] = options.default_yaw;
  }
  heading = unwrap_angles(heading);
  Eigen::MatrixXd targets(1, W);
  for (int j = 0; j < W; ++j) targets(0, j) = heading[j];
  MinimumDerivativeProblem p(options.order, targets, position.durations());
  for (int j = 0; j < W; ++j) {
    const bool end = j == 0 || j == W - 1;
    if (moving[j]) {
      p.fix(j, 1, 0, rate[j]);
      if (end)
        for (int r = 2; r < options.order; ++r) p.set_free(j, r);
    } else if (!end) {
      p.set_free(j, 1);
    }
  }
  return solve_yaw(p);
}

}  // namespace flatflight::trajectory

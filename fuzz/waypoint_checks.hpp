#pragma once
// What a parsed waypoint file must satisfy: finite values, and for every order a problem
// that either is refused with InputError or solves to a trajectory through the waypoints.
#include <cmath>
#include <string>

#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "fuzz_support.hpp"

namespace flatflight::fuzz {

inline void check_waypoint_file(const io::WaypointFile& file) {
  require(file.waypoints.size() >= 2, "parser accepted fewer than 2 waypoints");
  for (const auto& w : file.waypoints) {
    require(w.position.allFinite(), "parser accepted a non-finite position");
    if (w.time) require(std::isfinite(*w.time), "parser accepted a non-finite time");
    if (w.yaw) require(std::isfinite(*w.yaw), "parser accepted a non-finite yaw");
  }
  // Keep one input's work small: big files are for the parser only.
  if (file.waypoints.size() > 64) return;
  for (int order = 2; order <= 4; ++order) {
    expect_input_error_only([&] {
      const planning::WaypointProblem problem = planning::make_waypoint_problem(file, order);
      for (double d : problem.position.durations()) {
        require(std::isfinite(d) && d > 0.0, "problem with a non-positive duration");
      }
      const auto solution = trajectory::solve_minimum_derivative(problem.position);
      const auto& traj = solution.trajectory;
      require(std::isfinite(solution.cost), "non-finite cost");
      for (double c : traj.coefficients()) require(std::isfinite(c), "non-finite coefficient");
      // Round-off is relative to the problem's scale (the largest waypoint coordinate): a
      // waypoint at 0 next to one at 1e143 is met to 1e104, which is exact to 40 digits.
      double problem_scale = 0.0;
      for (int j = 0; j < problem.position.waypoint_count(); ++j)
        for (int d = 0; d < 3; ++d)
          problem_scale = std::max(problem_scale, std::abs(problem.position.value(j, 0, d)));
      for (int j = 0; j < problem.position.waypoint_count(); ++j) {
        const double t = traj.breakpoints()[static_cast<std::size_t>(j)];
        const Eigen::VectorXd p = traj.evaluate(t);
        for (int d = 0; d < 3; ++d) {
          const double want = problem.position.value(j, 0, d);
          const double scale = 1.0 + problem_scale;
          if (!(std::abs(p[d] - want) <= 1e-6 * scale)) {
            finding("order " + std::to_string(order) + ": trajectory misses waypoint " +
                    std::to_string(j) + " axis " + std::to_string(d) + ": " + std::to_string(p[d]) +
                    " instead of " + std::to_string(want) + " at t = " + std::to_string(t));
          }
        }
      }
    });
  }
}

}  // namespace flatflight::fuzz

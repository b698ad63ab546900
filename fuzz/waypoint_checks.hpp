#pragma once
// What a parsed waypoint file must satisfy: finite values, and for every order a problem
// that either is refused with InputError or solves to a trajectory through the waypoints.
// A file with planning keys (bounds, obstacles, window, clearance, thrust_direction) must
// also give a valid world or an InputError, and, when small, a plan through its waypoints
// whose certified clearance meets the required one.
#include <cmath>
#include <string>

#include <variant>

#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "fuzz_support.hpp"

namespace flatflight::fuzz {

inline void check_planning_keys(const io::WaypointFile& file) {
  if (file.bounds) {
    require(file.bounds->min.allFinite() && file.bounds->max.allFinite() &&
                (file.bounds->min.array() < file.bounds->max.array()).all(),
            "parser accepted empty or non-finite bounds");
  }
  for (const auto& o : file.obstacles) {
    if (const auto* b = std::get_if<planning::AlignedBox>(&o)) {
      require(b->min.allFinite() && b->max.allFinite() && (b->min.array() < b->max.array()).all(),
              "parser accepted an empty or non-finite box");
    } else {
      const auto& faces = std::get<planning::Polytope>(o).faces;
      require(!faces.empty(), "parser accepted a polytope without faces");
      for (const auto& f : faces) {
        require(f.normal.allFinite() && f.normal.norm() > 0.0 && std::isfinite(f.offset),
                "parser accepted a zero or non-finite half-space");
      }
    }
  }
  if (file.window) {
    const auto& w = *file.window;
    require(w.centre.allFinite() && w.short_side > 0.0 && w.long_side >= w.short_side &&
                w.thickness > 0.0 && w.frame_width > 0.0 && std::isfinite(w.long_side),
            "parser accepted a bad window");
  }
  if (file.clearance) require(*file.clearance > 0.0, "parser accepted a non-positive clearance");
  for (const auto& w : file.waypoints) {
    if (w.thrust) require(*w.thrust > 0.0, "parser accepted a non-positive thrust");
    if (w.thrust_direction) {
      require(w.thrust_direction->allFinite() && w.thrust_direction->norm() > 0.0,
              "parser accepted a zero or non-finite thrust direction");
    }
  }
  expect_input_error_only([&] {
    const planning::WaypointPlanningProblem p = planning::make_planning_problem(file);
    planning::validate(p.problem.world);  // a problem it returns holds a valid world
  });
  // Planning is for small problems only: one input's work stays bounded.
  if (file.waypoints.size() > 4 || file.obstacles.size() > 6) return;
  planning::PlannerOptions options;
  options.path.max_cells_auto = 20'000;
  options.path.max_cells = 200'000;
  options.trajectory.max_pieces = 400;
  options.trajectory.max_rounds = 12;
  options.max_stretches = 2;
  expect_input_error_only([&] {
    const planning::Plan plan =
        planning::plan_waypoint_file(file, model::preset("crazyflie"), options);
    for (double c : plan.trajectory.coefficients()) require(std::isfinite(c), "non-finite plan");
    require(plan.clearance.lower >= plan.clearance_required - 1e-9,
            "plan's certified clearance " + exact(plan.clearance.lower) + " below the required " +
                exact(plan.clearance_required));
    for (std::size_t j = 0; j < file.waypoints.size(); ++j) {
      const Eigen::Vector3d x = plan.trajectory.evaluate(plan.waypoint_times[j]).head<3>();
      const Eigen::Vector3d& want = file.waypoints[j].position;
      require((x - want).norm() <= 1e-6 * (1.0 + want.cwiseAbs().maxCoeff()),
              "plan misses waypoint " + std::to_string(j));
    }
  });
}

inline void check_waypoint_file(const io::WaypointFile& file) {
  require(file.waypoints.size() >= 2, "parser accepted fewer than 2 waypoints");
  for (const auto& w : file.waypoints) {
    require(w.position.allFinite(), "parser accepted a non-finite position");
    if (w.time) require(std::isfinite(*w.time), "parser accepted a non-finite time");
    if (w.yaw) require(std::isfinite(*w.yaw), "parser accepted a non-finite yaw");
  }
  // Keep one input's work small: big files are for the parser only.
  if (file.waypoints.size() > 64) return;
  if (file.needs_planner()) check_planning_keys(file);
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

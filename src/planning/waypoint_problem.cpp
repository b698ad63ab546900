#include "flatflight/planning/waypoint_problem.hpp"

#include <cmath>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "flatflight/trajectory/time_allocation.hpp"

namespace flatflight::planning {

namespace {

// The solver does not know the file; what it refuses came from it.
InputError from_file(const InputError& e, const io::WaypointFile& file) {
  return e.file().empty() ? InputError(e.field(), e.message(), file.source) : e;
}

}  // namespace

WaypointProblem make_waypoint_problem(const io::WaypointFile& file, int order) {
  if (order < 2 || order > 4) throw InputError("order", "must be 2 (acc), 3 (jerk) or 4 (snap)");
  io::validate(file);
  const int n = static_cast<int>(file.waypoints.size());
  Eigen::MatrixXd points(3, n);
  for (int j = 0; j < n; ++j) points.col(j) = file.waypoints[j].position;

  std::vector<double> durations;
  bool allocated = false;
  if (file.has_times()) {
    for (int j = 0; j + 1 < n; ++j) {
      durations.push_back(*file.waypoints[j + 1].time - *file.waypoints[j].time);
    }
  } else {
    durations =
        trajectory::trapezoidal_durations(points, file.max_speed.value_or(kDefaultMaxSpeed),
                                          file.max_acceleration.value_or(kDefaultMaxAcceleration));
    allocated = true;
  }
  for (int j = 0; j + 1 < n; ++j) {
    if (!(durations[j] > 0.0) || !std::isfinite(durations[j])) {
      const std::string field = "waypoints[" + std::to_string(j + 1) + "]";
      if (allocated) {
        throw InputError(field,
                         "time allocation gives this piece a duration that is not positive "
                         "and finite (" +
                             io::format_double(durations[j]) + " s): coordinates too large?",
                         file.source, file.waypoints[j + 1].line);
      }
      // Distinct times can still give a difference that is not finite far from t = 0.
      throw InputError(field + ".time", "gives a piece of non-positive or infinite duration",
                       file.source, file.waypoints[j + 1].time_line);
    }
  }

  trajectory::MinimumDerivativeProblem problem(order, points, durations);
  if (file.start.kind == io::BoundaryKind::kFree) {
    for (int r = 1; r < order; ++r) problem.set_free(0, r);
  }
  if (file.end.kind == io::BoundaryKind::kFree) {
    for (int r = 1; r < order; ++r) problem.set_free(n - 1, r);
  }
  for (int j = 0; j < n; ++j) {
    const io::Waypoint& w = file.waypoints[j];
    const io::Boundary* end = j == 0 ? &file.start : j == n - 1 ? &file.end : nullptr;
    for (int r = 1; r <= 3; ++r) {
      const auto& fixed = w.derivatives[r - 1];
      if (!fixed) continue;
      const std::string field = "waypoints[" + std::to_string(j) + "]." + io::derivative_key(r);
      if (r >= order) {
        std::string allowed;
        for (int q = 0; q < order; ++q)
          allowed += std::string(q ? ", " : "") + io::derivative_key(q);
        throw InputError(field,
                         "cannot be fixed in a minimum-" + trajectory::order_derivative(order) +
                             " trajectory (it fixes " + allowed + " only)",
                         file.source, fixed->line);
      }
      for (int d = 0; d < 3; ++d) {
        if (!fixed->axes[d]) continue;
        const double v = *fixed->axes[d];
        if (end && end->given && end->kind == io::BoundaryKind::kRest && v != 0.0) {
          throw InputError(field,
                           "is " + io::format_double(v) + " on axis " + "xyz"[d] +
                               " but the boundary is written as rest (zero)",
                           file.source, fixed->line);
        }
        problem.fix(j, r, d, v);
      }
    }
  }

  WaypointProblem out{std::move(problem), file.yaw_mode, {}, file.yaw_order.value_or(3), allocated};
  if (file.yaw_mode == io::YawMode::kWaypoints) {
    out.yaw.order = out.yaw_order;
    out.yaw.durations = durations;
    for (const auto& w : file.waypoints) out.yaw.yaw.push_back(w.yaw);
    out.yaw.rest_at_ends = true;
  }
  return out;
}

PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order) {
  WaypointProblem problem = [&] {
    try {
      return make_waypoint_problem(file, order);
    } catch (const InputError& e) {
      throw from_file(e, file);
    }
  }();
  trajectory::MinimumDerivativeSolution solution;
  try {
    solution = trajectory::solve_minimum_derivative(problem.position);
  } catch (const InputError& e) {
    throw from_file(e, file);
  }
  PlannedTrajectory out{solution.trajectory, solution.cost, order, problem.durations_allocated};
  if (problem.yaw_mode == io::YawMode::kWaypoints) {
    try {
      out.trajectory =
          trajectory::PiecewisePolynomial::stack(out.trajectory, trajectory::plan_yaw(problem.yaw));
    } catch (const InputError& e) {
      throw InputError("yaw: " + e.field(), e.message(), file.source);
    }
  } else if (problem.yaw_mode == io::YawMode::kFaceTravel) {
    trajectory::FaceTravelOptions yaw_options;
    yaw_options.order = problem.yaw_order;
    out.trajectory = trajectory::PiecewisePolynomial::stack(
        out.trajectory, trajectory::plan_yaw_facing_travel(solution.trajectory, yaw_options));
  }
  return out;
}

PlannedTrajectory plan_waypoints(const io::WaypointFile& file) {
  return plan_waypoints(file, file.order.value_or(kDefaultOrder));
}

PlannedTrajectory plan_minimum_derivative(const trajectory::MinimumDerivativeProblem& problem) {
  trajectory::MinimumDerivativeSolution solution = trajectory::solve_minimum_derivative(problem);
  return {std::move(solution.trajectory), solution.cost, problem.order(), false};
}

}  // namespace flatflight::planning

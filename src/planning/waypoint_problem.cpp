#include "flatflight/planning/waypoint_problem.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <variant>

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

// The planner's fields are the file's keys: the line comes from WaypointFile::line_of.
InputError from_file_key(const InputError& e, const io::WaypointFile& file) {
  return e.file().empty() ? InputError(e.field(), e.message(), file.source, file.line_of(e.field()))
                          : e;
}

// The planning key written first (for "needs a vehicle"): its field and line.
std::pair<std::string, int> first_planning_key(const io::WaypointFile& file) {
  std::pair<std::string, int> first{"", 0};
  for (const auto& [key, line] : file.key_lines) {
    const bool planning_key = key == "bounds" || key == "obstacles" || key == "window" ||
                              key == "clearance" || key.find(".thrust") != std::string::npos;
    if (planning_key && (first.first.empty() || line < first.second)) first = {key, line};
  }
  return first;
}

void include(AlignedBox& box, const Vector3d& p) {
  box.min = box.min.cwiseMin(p);
  box.max = box.max.cwiseMax(p);
}

AlignedBox default_bounds(const io::WaypointFile& file) {
  AlignedBox box{file.waypoints.front().position, file.waypoints.front().position};
  for (const io::Waypoint& w : file.waypoints) include(box, w.position);
  if (file.window) {
    // The frame lies within this distance of its centre.
    const Window& win = *file.window;
    const double reach =
        0.5 * std::hypot(win.long_side, win.short_side) + win.frame_width + 0.5 * win.thickness;
    include(box, win.centre.array() - reach);
    include(box, win.centre.array() + reach);
  }
  for (const Obstacle& o : file.obstacles) {
    if (const auto* b = std::get_if<AlignedBox>(&o)) {
      include(box, b->min);
      include(box, b->max);
    }
  }
  box.min.array() -= kDefaultBoundsMargin;
  box.max.array() += kDefaultBoundsMargin;
  return box;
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

WaypointPlanningProblem make_planning_problem(const io::WaypointFile& file,
                                              const PlannerOptions& options) {
  io::validate(file);
  const auto refuse = [&](const std::string& field, const std::string& message, int line) {
    throw InputError(field, message, file.source, line);
  };
  if (file.has_times()) {
    refuse("waypoints[0].time",
           "the planner around obstacles chooses the times: leave out every waypoint's time "
           "(time_allocation sets its speed and acceleration)",
           file.waypoints.front().time_line);
  }
  if (file.order && *file.order != 4) {
    refuse("order", "the planner around obstacles minimises snap only", file.order_line);
  }
  for (const io::Boundary* b : {&file.start, &file.end}) {
    if (b->kind == io::BoundaryKind::kFree) {
      refuse("boundary",
             "the planner around obstacles starts and ends at rest: free is not available",
             b->line);
    }
  }
  if (file.yaw_mode != io::YawMode::kNone || file.yaw_order) {
    refuse("yaw", "the planner around obstacles keeps the yaw constant (heading the window)",
           file.yaw_line);
  }
  WaypointPlanningProblem out;
  out.options = options;
  if (file.max_speed) out.options.trajectory.max_speed = *file.max_speed;
  if (file.max_acceleration) out.options.trajectory.max_acceleration = *file.max_acceleration;
  for (std::size_t i = 0; i < file.waypoints.size(); ++i) {
    const io::Waypoint& w = file.waypoints[i];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    PlanningWaypoint p;
    p.position = w.position;
    if (const auto& v = w.derivatives[0]) {
      Vector3d velocity;
      for (int d = 0; d < 3; ++d) {
        if (!v->axes[d]) {
          refuse(field + ".velocity",
                 std::string("axis ") + "xyz"[d] +
                     " is free (~): the planner around obstacles fixes all three axes or none",
                 v->line);
        }
        velocity[d] = *v->axes[d];
      }
      p.velocity = velocity;
    }
    for (int r = 2; r <= 3; ++r) {
      if (const auto& fixed = w.derivatives[r - 1]) {
        refuse(field + "." + io::derivative_key(r),
               "cannot be fixed by the planner around obstacles (a required attitude is "
               "thrust_direction)",
               fixed->line);
      }
    }
    p.thrust_direction = w.thrust_direction;
    p.thrust = w.thrust;
    out.problem.waypoints.push_back(p);
  }
  out.problem.world.obstacles = file.obstacles;
  out.problem.window = file.window;
  out.problem.clearance = file.clearance;
  out.bounds_defaulted = !file.bounds;
  out.problem.world.bounds = file.bounds ? *file.bounds : default_bounds(file);
  try {
    validate(out.problem.world);
  } catch (const InputError& e) {
    throw from_file_key(e, file);
  }
  return out;
}

Plan plan_waypoint_file(const io::WaypointFile& file, const model::Vehicle& vehicle,
                        const PlannerOptions& options) {
  const WaypointPlanningProblem p = make_planning_problem(file, options);
  try {
    return plan(p.problem, vehicle, p.options);
  } catch (const InputError& e) {
    throw from_file_key(e, file);
  }
}

PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order,
                                 const model::Vehicle& vehicle, const PlannerOptions& options) {
  if (!file.needs_planner()) return plan_waypoints(file, order);
  if (order != 4) {
    throw InputError("order", "the planner around obstacles minimises snap only, not " +
                                  trajectory::order_derivative(order));
  }
  PlannedTrajectory out;
  out.plan = plan_waypoint_file(file, vehicle, options);
  out.trajectory = out.plan->trajectory;
  out.cost = trajectory::trajectory_cost(out.trajectory, 4);
  out.order = 4;
  out.durations_allocated = true;
  return out;
}

PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order) {
  if (file.needs_planner()) {
    const auto [key, line] = first_planning_key(file);
    throw InputError(key.empty() ? "obstacles" : key,
                     "plans around obstacles, which needs a vehicle (flatflight plan FILE "
                     "--vehicle NAME; planning::plan_waypoint_file)",
                     file.source, line);
  }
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
  PlannedTrajectory out{solution.trajectory, solution.cost, order, problem.durations_allocated,
                        std::nullopt};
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
  return {std::move(solution.trajectory), solution.cost, problem.order(), false, std::nullopt};
}

}  // namespace flatflight::planning

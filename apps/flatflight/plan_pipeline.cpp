#include "plan_pipeline.hpp"

#include "flatflight/error.hpp"
#include "flatflight/trajectory/yaw.hpp"

namespace flatflight::cli {

const char* order_words(int order) {
  return order == 2 ? "minimum acceleration" : order == 3 ? "minimum jerk" : "minimum snap";
}

PlannedTrajectory plan_waypoints(const io::WaypointFile& file, int order) {
  // The solver does not know the file; what it refuses came from it.
  const auto from_file = [&](const InputError& e) {
    return e.file().empty() ? InputError(e.field(), e.message(), file.source) : e;
  };
  trajectory::MinimumDerivativeSolution solution;
  io::WaypointProblem problem = [&] {
    try {
      return io::make_waypoint_problem(file, order);
    } catch (const InputError& e) {
      throw from_file(e);
    }
  }();
  try {
    solution = trajectory::solve_minimum_derivative(problem.position);
  } catch (const InputError& e) {
    throw from_file(e);
  }
  PlannedTrajectory out{solution.trajectory, solution.cost, order, problem.durations_allocated};
  if (problem.yaw_mode == io::YawMode::waypoints) {
    try {
      out.trajectory =
          trajectory::PiecewisePolynomial::stack(out.trajectory, trajectory::plan_yaw(problem.yaw));
    } catch (const InputError& e) {
      throw InputError("yaw: " + e.field(), e.message(), file.source);
    }
  } else if (problem.yaw_mode == io::YawMode::face_travel) {
    trajectory::FaceTravelOptions yaw_options;
    yaw_options.order = problem.yaw_order;
    out.trajectory = trajectory::PiecewisePolynomial::stack(
        out.trajectory, trajectory::plan_yaw_facing_travel(solution.trajectory, yaw_options));
  }
  return out;
}

}  // namespace flatflight::cli

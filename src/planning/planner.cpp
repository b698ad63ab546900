#include "flatflight/planning/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/planning/thrust_direction.hpp"
#include "text.hpp"

namespace flatflight::planning {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string waypoint_field(std::size_t i) {
  return "waypoints[" + std::to_string(i) + "]";
}

trajectory::PiecewisePolynomial with_constant_yaw(const trajectory::PiecewisePolynomial& position,
                                                  double yaw) {
  const std::vector<double>& d = position.durations();
  trajectory::PiecewisePolynomial psi(1, 0, d, std::vector<double>(d.size(), yaw));
  return trajectory::PiecewisePolynomial::stack(position, psi);
}

void check_waypoints(const PlanningProblem& problem) {
  if (problem.waypoints.size() < 2) throw InputError("waypoints", "needs at least two waypoints");
  for (std::size_t i = 0; i < problem.waypoints.size(); ++i) {
    const PlanningWaypoint& w = problem.waypoints[i];
    const std::string field = waypoint_field(i);
    if (!w.position.allFinite()) throw InputError(field, "the position must be finite numbers");
    if (w.velocity && !w.velocity->allFinite()) {
      throw InputError(field + ".velocity", "must be finite numbers");
    }
    if (w.thrust && !w.thrust_direction) {
      throw InputError(field + ".thrust", "needs a thrust_direction");
    }
    if (i > 0 && (w.position - problem.waypoints[i - 1].position).norm() == 0.0) {
      throw InputError(field, "repeats the previous waypoint");
    }
  }
}

// Everything one attempt (one passage speed) produces.
struct Attempt {
  Plan plan;
  std::vector<int> passage_pieces, other_pieces;
};

class Planner {
 public:
  Planner(const PlanningProblem& problem, const model::Vehicle& vehicle,
          const PlannerOptions& options)
      : problem_(problem), vehicle_(vehicle), options_(options), shape_(vehicle_shape(vehicle)) {
    if (problem.clearance && !std::isfinite(*problem.clearance)) {
      throw InputError("clearance", "must be a finite number (m)");
    }
    clearance_ = problem.clearance.value_or(shape_.radius + kDefaultClearanceMargin);
    obstacles_ = ObstacleSet(problem.world, clearance_, shape_.radius);
    world_obstacles_ = obstacles_.size();
    check_waypoints(problem);
    for (std::size_t i = 0; i < problem.waypoints.size(); ++i) {
      const PlanningWaypoint& w = problem.waypoints[i];
      if (w.thrust_direction) {
        accelerations_.push_back(
            thrust_acceleration(*w.thrust_direction, w.thrust, vehicle, waypoint_field(i)));
      } else {
        accelerations_.push_back(std::nullopt);
      }
    }
    if (problem.window) {
      const int after = problem.window->after_waypoint;
      if (after < 0 || after + 1 >= static_cast<int>(problem.waypoints.size())) {
        throw InputError("window.after_waypoint",
                         "must name a waypoint that has a next one (0 to " +
                             std::to_string(problem.waypoints.size() - 2) + ")");
      }
      for (ConvexObstacle& bar :
           window_obstacles(*problem.window, vehicle, clearance_, options.window)) {
        obstacles_.add(std::move(bar));
      }
    }
  }

  Plan run() {
    const auto t0 = Clock::now();
    path_ = std::make_unique<PathPlanner>(obstacles_, options_.path);
    stats_.seconds_path += seconds_since(t0);
    if (!problem_.window) {
      Attempt a = attempt(std::nullopt);
      return finish(std::move(a), t0);
    }
    const std::vector<double> speeds = window_speeds(*problem_.window, vehicle_, options_.window);
    std::optional<Attempt> infeasible;
    std::optional<InputError> first_error;
    for (double speed : speeds) {
      ++stats_.window_attempts;
      try {
        Attempt a = attempt(speed);
        if (a.plan.feasible) return finish(std::move(a), t0);
        stats_.window_rejections.push_back(detail::speed(speed) + ": " +
                                           a.plan.feasibility.describe());
        if (!infeasible) infeasible = std::move(a);
      } catch (const InputError& e) {
        stats_.window_rejections.push_back(detail::speed(speed) + ": " + e.what());
        if (!first_error) first_error = e;
      }
    }
    if (infeasible) return finish(std::move(*infeasible), t0);
    throw *first_error;
  }

 private:
  Plan finish(Attempt a, Clock::time_point t0) {
    a.plan.statistics = stats_;
    a.plan.statistics.path = path_->statistics();
    a.plan.statistics.pieces = a.plan.trajectory.piece_count();
    a.plan.statistics.seconds_total = seconds_since(t0);
    return std::move(a.plan);
  }

  RouteVertex vertex_of(std::size_t waypoint) const {
    RouteVertex v;
    const PlanningWaypoint& w = problem_.waypoints[waypoint];
    v.position = w.position;
    if (w.velocity) v.fixed[0] = *w.velocity;
    if (accelerations_[waypoint]) v.fixed[1] = *accelerations_[waypoint];
    return v;
  }

  // Appends the path from the route's last vertex to `to` (its vertex given).
  void add_leg(Route& route, const RouteVertex& to, const std::string& from_field,
               const std::string& to_field) {
    const auto t0 = Clock::now();
    const std::vector<Vector3d> path =
        path_->find(route.vertices.back().position, to.position, from_field, to_field);
    stats_.seconds_path += seconds_since(t0);
    for (std::size_t k = 1; k < path.size(); ++k) {
      RouteVertex v;
      v.position = path[k];
      if (k + 1 == path.size()) v = to;
      route.vertices.push_back(v);
      route.segments.push_back({0, 0.0, true});
    }
  }

  // A straight run-up (approach or recovery) of fixed duration, checked against the obstacles.
  void add_straight(Route& route, const RouteVertex& to, double duration, const char* what) {
    const Vector3d& from = route.vertices.back().position;
    if (!obstacles_.segment_clear(from, to.position, 0.0)) {
      std::string near = "the bounds";
      const ObstacleSet::Nearest n = obstacles_.nearest(0.5 * (from + to.position));
      if (n.obstacle >= 0) near = obstacles_.obstacles()[static_cast<std::size_t>(n.obstacle)].name;
      throw InputError(std::string("window.") + what,
                       "the straight run from " + detail::point(from) + " to " +
                           detail::point(to.position) + " is blocked (nearest: " + near + ")");
    }
    route.vertices.push_back(to);
    route.segments.push_back({0, duration, true});
  }

  Attempt attempt(std::optional<double> speed) {
    Attempt out;
    Plan& plan = out.plan;
    plan.clearance_required = clearance_;
    plan.radius = shape_.radius;
    double yaw = options_.yaw;
    Route route;
    route.vertices.push_back(vertex_of(0));
    std::vector<std::size_t> waypoint_vertex{0};
    std::size_t crossing_vertex = 0;
    std::vector<int> passage_segments;
    for (std::size_t i = 0; i + 1 < problem_.waypoints.size(); ++i) {
      const std::string from = waypoint_field(i), to = waypoint_field(i + 1);
      if (problem_.window && static_cast<int>(i) == problem_.window->after_waypoint) {
        const WindowPassage p = design_window_passage(*problem_.window, vehicle_, *speed,
                                                      clearance_, path_->slack(), options_.window);
        yaw = p.yaw;
        RouteVertex approach, entry, crossing, exit, recovery;
        approach.position = p.approach;
        add_leg(route, approach, from, "window.approach");
        const auto fixed_state = [&](const Vector3d& x, const Vector3d& v) {
          RouteVertex r;
          r.position = x;
          r.fixed = {v, p.acceleration, Vector3d::Zero()};
          return r;
        };
        entry = fixed_state(p.entry, p.entry_velocity);
        crossing = fixed_state(p.crossing, p.crossing_velocity);
        exit = fixed_state(p.exit, p.exit_velocity);
        recovery.position = p.recovery;
        add_straight(route, entry, p.approach_duration, "approach");
        passage_segments.push_back(static_cast<int>(route.segments.size()));
        route.vertices.push_back(crossing);
        route.segments.push_back({-1, -p.entry_time, false});
        passage_segments.push_back(static_cast<int>(route.segments.size()));
        route.vertices.push_back(exit);
        route.segments.push_back({-1, p.exit_time, false});
        add_straight(route, recovery, p.recovery_duration, "recovery");
        crossing_vertex = route.vertices.size() - 3;
        add_leg(route, vertex_of(i + 1), "window.recovery", to);
        plan.window = p;
      } else {
        add_leg(route, vertex_of(i + 1), from, to);
      }
      waypoint_vertex.push_back(route.vertices.size() - 1);
    }
    // Corridors for every segment that is not a passage.
    const auto tc = Clock::now();
    for (std::size_t s = 0; s < route.segments.size(); ++s) {
      if (std::find(passage_segments.begin(), passage_segments.end(), static_cast<int>(s)) !=
          passage_segments.end()) {
        route.segments[s].corridor = -1;
        continue;
      }
      route.segments[s].corridor = static_cast<int>(route.corridors.size());
      route.corridors.push_back(
          build_corridor(obstacles_, route.vertices[s].position, route.vertices[s + 1].position));
    }

    // Minimum snap in the corridors; stretched until the vehicle can fly it.
    SafeTrajectoryOptions topt = options_.trajectory;
    SafeTrajectory safe;
    for (int stretch = 0;; ++stretch) {
      topt.allocated_scale =
          options_.trajectory.allocated_scale * std::pow(options_.stretch_factor, stretch);
      safe = plan_safe_trajectory(route, topt);
      stats_.rounds += safe.rounds;
      if (!safe.certified) {
        throw InputError("trajectory", "no minimum-snap trajectory inside the corridors within " +
                                           std::to_string(topt.max_pieces) + " pieces and " +
                                           std::to_string(topt.max_rounds) +
                                           " rounds (worst corridor margin " +
                                           detail::mm(safe.min_margin) + ")");
      }
      plan.trajectory = with_constant_yaw(safe.position, yaw);
      plan.statistics.stretches = stretch;
      if (!options_.check_feasibility) break;
      stats_.seconds_trajectory += seconds_since(tc);
      const auto tf = Clock::now();
      plan.feasibility =
          flatness::check_feasibility(plan.trajectory, vehicle_, options_.feasibility);
      stats_.seconds_feasibility += seconds_since(tf);
      if (plan.feasibility.feasible || stretch >= options_.max_stretches) break;
    }
    if (!options_.check_feasibility) stats_.seconds_trajectory += seconds_since(tc);
    plan.feasible = !options_.check_feasibility || plan.feasibility.feasible;
    stats_.stretches = plan.statistics.stretches;
    plan.piece_segment = safe.piece_segment;
    const std::vector<double>& breaks = safe.position.breakpoints();
    const auto time_of = [&](std::size_t vertex) {
      return breaks[static_cast<std::size_t>(safe.vertex_waypoint[vertex])];
    };
    for (std::size_t v : waypoint_vertex) plan.waypoint_times.push_back(time_of(v));
    if (plan.window) plan.window_time = time_of(crossing_vertex);
    plan.route = std::move(route);

    // Certified clearances.
    const auto tk = Clock::now();
    for (int i = 0; i < safe.position.piece_count(); ++i) {
      const int s = safe.piece_segment[static_cast<std::size_t>(i)];
      const bool passage = plan.route.segments[static_cast<std::size_t>(s)].corridor < 0;
      (passage ? out.passage_pieces : out.other_pieces).push_back(i);
    }
    std::vector<int> all(static_cast<std::size_t>(safe.position.piece_count()));
    std::iota(all.begin(), all.end(), 0);
    std::vector<int> world_ids(static_cast<std::size_t>(world_obstacles_));
    std::iota(world_ids.begin(), world_ids.end(), 0);
    plan.clearance = certified_clearance(safe.position, all, obstacles_, world_ids, {},
                                         options_.clearance_tolerance);
    if (plan.clearance.lower < clearance_ - 1e-9) {
      // Only the window's passage is outside the corridors.
      const ConvexObstacle& o =
          obstacles_.obstacles()[static_cast<std::size_t>(std::max(plan.clearance.obstacle, 0))];
      throw InputError(o.name, "comes within " + detail::mm(plan.clearance.lower) +
                                   " of the window's passage, closer than the clearance " +
                                   detail::mm(clearance_));
    }
    if (plan.window) window_clearance(out, safe.position);
    stats_.seconds_clearance += seconds_since(tk);
    return out;
  }

  // The box against the frame: at the passage's constant attitude over the passage pieces
  // (its vertices widened by how far the attitude can move), and the centre's distance to
  // the bars minus the box's circumradius elsewhere.
  void window_clearance(Attempt& a, const trajectory::PiecewisePolynomial& position) {
    Plan& plan = a.plan;
    const WindowPassage& p = *plan.window;
    std::vector<int> bars;
    for (int k = world_obstacles_; k < obstacles_.size(); ++k) bars.push_back(k);
    const trajectory::PiecewisePolynomial acc = position.derivative(2);
    double da = 0.0;  // max |a(t) - a*| over the passage, from the control points
    for (int i : a.passage_pieces) {
      const ControlPolygon c = control_polygon(acc, i);
      for (const Vector3d& q : c.span()) da = std::max(da, (q - p.acceleration).norm());
    }
    const double thrust_norm = p.thrust / vehicle_.mass();
    const Vector3d heading(std::cos(p.yaw), std::sin(p.yaw), 0.0);
    const double b3_cross_c = std::max(p.attitude.col(0).dot(heading), 1e-12);
    const double db3 = 2.0 * da / thrust_norm;
    const double db2 = 2.0 * db3 / b3_cross_c;
    const double db1 = db2 + db3;
    const Vector3d& e = shape_.box_half_extents;
    const double widen = e.x() * db1 + e.y() * db2 + e.z() * db3;
    const OrientedBox box{Vector3d::Zero(), p.attitude, e};
    const auto vertices = box.vertices();
    const ClearanceBound in = certified_clearance(position, a.passage_pieces, obstacles_, bars,
                                                  vertices, options_.clearance_tolerance);
    const ClearanceBound out = certified_clearance(position, a.other_pieces, obstacles_, bars, {},
                                                   options_.clearance_tolerance);
    const double rho = shape_.box_circumradius();
    ClearanceBound w = in;
    w.lower = std::min(in.lower - widen, out.lower - rho);
    w.nodes = in.nodes + out.nodes;
    plan.window_clearance = w;
    if (w.lower < options_.window.gap) {
      throw InputError("window", "the certified distance from the vehicle's box to the frame is " +
                                     detail::mm(w.lower) + ", less than the gap " +
                                     detail::mm(options_.window.gap));
    }
  }

  const PlanningProblem& problem_;
  const model::Vehicle& vehicle_;
  const PlannerOptions& options_;
  VehicleShape shape_;
  double clearance_ = 0.0;
  ObstacleSet obstacles_;
  int world_obstacles_ = 0;
  std::vector<std::optional<Vector3d>> accelerations_;
  std::unique_ptr<PathPlanner> path_;
  PlanStatistics stats_;
};

}  // namespace

Plan plan(const PlanningProblem& problem, const model::Vehicle& vehicle,
          const PlannerOptions& options) {
  Planner planner(problem, vehicle, options);
  return planner.run();
}

}  // namespace flatflight::planning

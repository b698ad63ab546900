// The planner end to end: trajectories through cluttered random box worlds are collision-free
// along their whole length (independent distances at 1 mm spacing), inside their corridors,
// within the vehicle's limits, and bad input gets one clear error.
#include <gtest/gtest.h>

#include "flatflight/error.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/example_worlds.hpp"
#include "flatflight/planning/planner.hpp"
#include "independent.hpp"
#include "scenes.hpp"

namespace flatflight::planning {
namespace {

Vector3d position_at(const trajectory::PiecewisePolynomial& p, double t, int derivative = 0) {
  const Eigen::VectorXd x = p.evaluate(t, derivative);
  return Vector3d(x[0], x[1], x[2]);
}

// Times along the trajectory at most `spacing` metres of travel apart.
std::vector<double> arc_samples(const trajectory::PiecewisePolynomial& p, double spacing) {
  double vmax = 0.0;
  const double T = p.total_duration();
  for (int k = 0; k <= 20000; ++k) vmax = std::max(vmax, position_at(p, T * k / 20000.0, 1).norm());
  const double dt = spacing / (1.2 * vmax + 1e-9);
  std::vector<double> t;
  for (double s = 0.0; s < T; s += dt) t.push_back(s);
  t.push_back(T);
  return t;
}

PlanningWaypoint at(const Vector3d& p) {
  PlanningWaypoint w;
  w.position = p;
  return w;
}

PlanningProblem random_problem(unsigned seed) {
  const RandomWorld rw = random_box_world(seed);
  PlanningProblem problem;
  problem.world = rw.world;
  problem.waypoints = {at(rw.start), at(rw.goal)};
  return problem;
}

// Smallest independent box distance over the samples, with the time it occurs.
std::pair<double, double> sampled_clearance(const trajectory::PiecewisePolynomial& p,
                                            const World& world, double spacing = 1e-3) {
  std::pair<double, double> best{1e300, 0.0};
  for (double t : arc_samples(p, spacing)) {
    const Vector3d x = position_at(p, t);
    for (const Obstacle& o : world.obstacles) {
      const AlignedBox& b = std::get<AlignedBox>(o);
      const double d = test::clamp_distance(x, b.min, b.max);
      if (d < best.first) best = {d, t};
    }
  }
  return best;
}

TEST(Planner, RandomBoxWorldsAreCollisionFreeAlongTheWholeTrajectory) {
  struct Case {
    const char* vehicle;
    unsigned seed;
  };
  for (const Case c : {Case{"hummingbird", 1}, Case{"hummingbird", 2}, Case{"hummingbird", 3},
                       Case{"hummingbird", 4}, Case{"crazyflie", 5}, Case{"crazyflie", 6}}) {
    const model::Vehicle vehicle = model::preset(c.vehicle);
    const PlanningProblem problem = random_problem(c.seed);
    const Plan plan = planning::plan(problem, vehicle);
    SCOPED_TRACE(std::string(c.vehicle) + " seed " + std::to_string(c.seed));
    const double required = vehicle.params().radius + kDefaultClearanceMargin;
    EXPECT_DOUBLE_EQ(plan.clearance_required, required);
    const auto [sampled, at] = sampled_clearance(plan.trajectory, problem.world);
    EXPECT_GE(sampled, required);
    // The certified bound is below every sample and within the tolerance of the true
    // minimum, which the 1 mm samples reach to within 1 mm.
    EXPECT_GE(sampled, plan.clearance.lower - 1e-12);
    EXPECT_LE(sampled, plan.clearance.upper + 1e-3);
    EXPECT_GE(plan.clearance.lower, required);
    EXPECT_LE(plan.clearance.upper - plan.clearance.lower, 1e-4 + 1e-12);
    EXPECT_TRUE(plan.feasible) << plan.feasibility.describe();
    // Ends at rest at the waypoints; the vehicle's sphere inside the bounds throughout.
    const double T = plan.trajectory.total_duration();
    EXPECT_LT((position_at(plan.trajectory, 0.0) - problem.waypoints[0].position).norm(), 1e-9);
    EXPECT_LT((position_at(plan.trajectory, T) - problem.waypoints[1].position).norm(), 1e-9);
    EXPECT_LT(position_at(plan.trajectory, T, 1).norm(), 1e-9);
    for (double t : arc_samples(plan.trajectory, 0.05)) {
      const Vector3d x = position_at(plan.trajectory, t);
      EXPECT_TRUE(
          ((x.array() - problem.world.bounds.min.array()) >= vehicle.params().radius - 1e-9).all());
      EXPECT_TRUE(
          ((problem.world.bounds.max.array() - x.array()) >= vehicle.params().radius - 1e-9).all());
    }
    ASSERT_EQ(plan.waypoint_times.size(), 2u);
    EXPECT_DOUBLE_EQ(plan.waypoint_times.back(), T);
  }
}

// Every point of every corridor keeps the clearance (rejection-sampled), and each piece lies
// in its corridor at dense samples.
TEST(Planner, CorridorsKeepTheClearanceAndHoldTheirPieces) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  const PlanningProblem problem = random_problem(7);
  const Plan plan = planning::plan(problem, vehicle);
  std::mt19937 gen(9);
  const AlignedBox& b = problem.world.bounds;
  for (const Corridor& c : plan.route.corridors) {
    int accepted = 0;
    for (int trial = 0; trial < 200000 && accepted < 2000; ++trial) {
      const Vector3d x(test::uniform(gen, b.min.x(), b.max.x()),
                       test::uniform(gen, b.min.y(), b.max.y()),
                       test::uniform(gen, b.min.z(), b.max.z()));
      if (c.violation(x) > 0.0) continue;
      ++accepted;
      for (const Obstacle& o : problem.world.obstacles) {
        const AlignedBox& box = std::get<AlignedBox>(o);
        EXPECT_GE(test::clamp_distance(x, box.min, box.max), plan.clearance_required - 1e-9);
      }
    }
    EXPECT_GT(accepted, 0);
    EXPECT_LE(c.violation(c.a), -0.0);
    EXPECT_LE(c.violation(c.b), -0.0);
  }
  const auto& traj = plan.trajectory;
  for (int i = 0; i < traj.piece_count(); ++i) {
    const int s = plan.piece_segment[static_cast<std::size_t>(i)];
    const Corridor& c = plan.route.corridors[static_cast<std::size_t>(
        plan.route.segments[static_cast<std::size_t>(s)].corridor)];
    for (int k = 0; k <= 200; ++k) {
      const double t = traj.start_time(i) + traj.duration(i) * k / 200.0;
      EXPECT_LE(c.violation(position_at(traj, t)), 1e-12);
    }
  }
}

TEST(Planner, ThrustDirectionAtAWaypointIsMet) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  PlanningProblem problem;
  problem.world.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 4)};
  problem.world.obstacles.push_back(AlignedBox{Vector3d(4, 4, 0), Vector3d(6, 6, 4)});
  const Vector3d direction(0.2, -0.3, 1.0);
  problem.waypoints = {at(Vector3d(1, 1, 1)), at(Vector3d(5, 8, 2)), at(Vector3d(9, 9, 1))};
  problem.waypoints[1].thrust_direction = direction;
  problem.waypoints[1].velocity = Vector3d(1.0, 0.0, 0.0);
  const Plan plan = planning::plan(problem, vehicle);
  const double t = plan.waypoint_times[1];
  EXPECT_LT((position_at(plan.trajectory, t) - problem.waypoints[1].position).norm(), 1e-9);
  const Vector3d thrust =
      position_at(plan.trajectory, t, 2) + vehicle.gravity() * Vector3d::UnitZ();
  EXPECT_LT((thrust.normalized() - direction.normalized()).norm(), 1e-9);
  EXPECT_LT(std::abs(position_at(plan.trajectory, t, 2).z()), 1e-9);  // level: no vertical acc.
  EXPECT_LT((position_at(plan.trajectory, t, 1) - Vector3d(1, 0, 0)).norm(), 1e-9);
  EXPECT_GE(plan.clearance.lower, plan.clearance_required);
}

std::string error_field(const PlanningProblem& problem) {
  return test::input_error([&] { plan(problem, model::preset("hummingbird")); }).field;
}

TEST(Planner, BadInputGetsOneClearError) {
  PlanningProblem base;
  base.world.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 4)};
  for (int k = 0; k < 3; ++k) {
    base.world.obstacles.push_back(
        AlignedBox{Vector3d(2 + 2 * k, 6, 0), Vector3d(3 + 2 * k, 7, 2)});
  }
  base.world.obstacles.push_back(AlignedBox{Vector3d(0.5, 0.5, 0.5), Vector3d(1.5, 1.5, 1.5)});
  base.waypoints = {at(Vector3d(3, 3, 1)), at(Vector3d(8, 8, 2))};
  EXPECT_EQ(error_field(base), "");

  PlanningProblem p = base;
  p.waypoints[0].position = Vector3d(1, 1, 1);  // inside obstacles[3]
  EXPECT_EQ(error_field(p), "obstacles[3]");
  p = base;
  p.waypoints[1].position = Vector3d(1.0, 1.0, 1.8);  // 0.3 m above it: within the clearance
  EXPECT_EQ(error_field(p), "obstacles[3]");

  // The goal walled in by a box shell: unreachable.
  p = base;
  const Vector3d c(7.5, 3, 2);
  for (const AlignedBox& b : test::box_shell(c, 1.5, 1.8, p.world.bounds)) {
    p.world.obstacles.push_back(b);
  }
  p.waypoints[1].position = c;
  EXPECT_EQ(error_field(p), "waypoints[1]");

  p = base;
  p.waypoints.pop_back();
  EXPECT_EQ(error_field(p), "waypoints");
  p = base;
  p.waypoints[1].thrust = 5.0;
  EXPECT_EQ(error_field(p), "waypoints[1].thrust");
  p.waypoints[1].thrust_direction = Vector3d(1, 0, -1);  // downward with thrust: allowed
  EXPECT_EQ(error_field(p), "");
  p.waypoints[1].thrust.reset();  // downward without thrust
  EXPECT_EQ(error_field(p), "waypoints[1].thrust_direction");
  p = base;
  p.clearance = 0.1;  // below the hummingbird's radius
  EXPECT_EQ(error_field(p), "clearance");
  p = base;
  p.waypoints[1].position.x() = 20.0;
  EXPECT_EQ(error_field(p), "waypoints[1]");
}

}  // namespace
}  // namespace flatflight::planning

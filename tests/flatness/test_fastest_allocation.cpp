// The fastest minimum-snap time allocation within a vehicle's limits, and the
// published Crazyswarm trajectory against the Crazyflie's limits.
#include <gtest/gtest.h>

#include <cstdio>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/time_scaling.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/trajectory/time_allocation.hpp"

namespace flatflight::flatness {
namespace {

// Largest rotor-force excess (N, > 0 is a violation) over a dense grid: an independent check.
double dense_force_excess(const trajectory::PiecewisePolynomial& p, const model::Vehicle& v,
                          double step) {
  double worst = -1e300;
  for (double t = 0.0; t <= p.total_duration(); t += step) {
    const FlatState s = flat_state(sample_flat_output(p, t), v);
    worst = std::max({worst, (s.rotor_forces - v.force_max()).maxCoeff(),
                      (v.force_min() - s.rotor_forces).maxCoeff()});
  }
  return worst;
}

TEST(FastestAllocation, MinimumSnapThroughWaypointsWithinTheCrazyfliesLimits) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  Eigen::MatrixXd waypoints(3, 5);
  waypoints << 0.0, 1.0, 2.0, 1.0, 0.0,  //
      0.0, 1.0, 0.0, -1.0, 0.0,          //
      1.0, 1.5, 1.0, 0.5, 1.0;
  const std::vector<double> durations = trajectory::trapezoidal_durations(waypoints, 1.0, 1.0);
  const trajectory::MinimumDerivativeProblem problem(4, waypoints, durations);
  const FastestAllocationResult r = fastest_feasible_allocation(problem, vehicle);
  std::printf(
      "  total time %.4f s (initial %.4f, uniform scaling %.4f), %d sweeps, %d "
      "feasibility checks, %.3f s\n  durations:",
      r.total_time, r.initial_total_time, r.uniform_total_time, r.sweeps, r.iterations, r.seconds);
  for (double d : r.durations) std::printf(" %.4f", d);
  std::printf("\n  %s\n", r.report.describe().c_str());
  ASSERT_TRUE(r.found);
  EXPECT_LE(r.total_time, r.uniform_total_time + 1e-12);
  EXPECT_LT(r.uniform_total_time, r.initial_total_time);  // the heuristic's limits are slack
  // Independent: feasible on a 0.1 ms grid, and 1% faster everywhere is not.
  EXPECT_LE(dense_force_excess(r.solution.trajectory, vehicle, 1e-4), 1e-9);
  trajectory::MinimumDerivativeProblem faster = problem;
  std::vector<double> d = r.durations;
  for (double& x : d) x *= 0.99;
  faster.set_durations(d);
  const auto fast = trajectory::solve_minimum_derivative(faster);
  EXPECT_GT(dense_force_excess(fast.trajectory, vehicle, 1e-4), 0.0);
}

TEST(CrazyswarmTrajectory, CheckedAgainstTheCrazyfliePreset) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const trajectory::PiecewisePolynomial traj =
      io::read_trajectory(std::string(FLATFLIGHT_TEST_DATA_DIR) + "/crazyswarm-traj0.csv");
  ASSERT_EQ(traj.piece_count(), 32);
  FeasibilityOptions options;
  options.stop_at_first = false;
  const FeasibilityReport r = check_feasibility(traj, vehicle, options);
  std::printf("  crazyswarm traj0 on the crazyflie: %s\n", r.describe().c_str());
  EXPECT_TRUE(r.complete);
  // Independent: the dense grid agrees with the verdict.
  const double excess = dense_force_excess(traj, vehicle, 1e-3);
  EXPECT_EQ(r.feasible, excess <= 1e-9 * vehicle.force_max()[0]);
  TimeScaleOptions scale;
  scale.relative_precision = 1e-3;
  const TimeScaleResult s = smallest_feasible_time_scale(traj, vehicle, scale);
  std::printf("  smallest feasible time scale %.4f (speed-up %.3f), %d checks; faster: %s\n",
              s.alpha, s.speedup, s.iterations, s.below ? s.below->describe().c_str() : "-");
  EXPECT_TRUE(s.found);
}

}  // namespace
}  // namespace flatflight::flatness

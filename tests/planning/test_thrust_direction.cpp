// A thrust direction at a waypoint is a fixed acceleration: met to 1e-9 after the solve.
#include <gtest/gtest.h>

#include <random>

#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/thrust_direction.hpp"
#include "independent.hpp"
#include "scenes.hpp"

namespace flatflight::planning {
namespace {

using Eigen::Vector3d;

TEST(ThrustDirection, LevelFlightAndGivenThrust) {
  const model::Vehicle v = model::preset("hummingbird");
  const double g = v.gravity(), m = v.mass();
  // The window scenario's 45-degree roll: level flight accelerates at g tan 45 sideways.
  const Vector3d a = thrust_acceleration(Vector3d(0, -1, 1), std::nullopt, v);
  EXPECT_NEAR(a.x(), 0.0, 1e-15);
  EXPECT_NEAR(a.y(), -g, 1e-12);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  std::mt19937 gen(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d d(test::uniform(gen, -1, 1), test::uniform(gen, -1, 1),
                     test::uniform(gen, 0.05, 1));
    const Vector3d level = thrust_acceleration(d, std::nullopt, v);
    EXPECT_NEAR(level.z(), 0.0, 1e-12);
    EXPECT_LT(((level + g * Vector3d::UnitZ()).normalized() - d.normalized()).norm(), 1e-12);
    const double u1 = test::uniform(gen, 0.5, 12.0);
    const Vector3d given = thrust_acceleration(d, u1, v);
    const Vector3d t = given + g * Vector3d::UnitZ();
    EXPECT_NEAR(m * t.norm(), u1, 1e-12);
    EXPECT_LT((t.normalized() - d.normalized()).norm(), 1e-12);
  }
  // Downward needs the thrust; with it, it is an acceleration below -g.
  EXPECT_LT(thrust_acceleration(Vector3d(0, 0, -1), 2.0, v).z(), -g);
}

TEST(ThrustDirection, ErrorsNameTheField) {
  const model::Vehicle v = model::preset("crazyflie");
  const auto field = [&](const Vector3d& d, std::optional<double> u1) {
    return test::input_error([&] { thrust_acceleration(d, u1, v, "waypoints[2]"); }).field;
  };
  EXPECT_EQ(field(Vector3d(0, 0, 0), std::nullopt), "waypoints[2].thrust_direction");
  EXPECT_EQ(field(Vector3d(1, 0, 0), std::nullopt), "waypoints[2].thrust_direction");
  EXPECT_EQ(field(Vector3d(1, 0, -0.1), std::nullopt), "waypoints[2].thrust_direction");
  EXPECT_EQ(field(Vector3d(0, 0, 1), -1.0), "waypoints[2].thrust");
  EXPECT_EQ(field(Vector3d(0, 0, 1), std::numeric_limits<double>::infinity()),
            "waypoints[2].thrust");
  EXPECT_EQ(field(Vector3d(1, 0, 0), 0.5), "");
  trajectory::MinimumDerivativeProblem acc(2, Eigen::MatrixXd::Random(3, 3), {1.0, 1.0});
  EXPECT_EQ(test::input_error([&] {
              fix_thrust_direction(acc, 1, Vector3d(0, 0, 1), std::nullopt, v, "waypoints[1]");
            }).field,
            "waypoints[1].thrust_direction");
}

// Solved minimum snap and minimum jerk problems meet the direction to 1e-9 at the waypoint.
TEST(ThrustDirection, SolvedTrajectoryMeetsIt) {
  const model::Vehicle v = model::preset("hummingbird");
  std::mt19937 gen(8);
  for (int order : {3, 4}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd w(3, 5);
      for (int j = 0; j < 5; ++j) {
        w.col(j) = Vector3d(2.0 * j, test::uniform(gen, -1, 1), 1.0 + test::uniform(gen, 0, 1));
      }
      trajectory::MinimumDerivativeProblem problem(order, w, {1.0, 0.8, 1.3, 1.1});
      const Vector3d d(test::uniform(gen, -1, 1), test::uniform(gen, -1, 1),
                       test::uniform(gen, 0.2, 1));
      const std::optional<double> u1 =
          trial % 2 ? std::optional<double>(test::uniform(gen, 3.0, 9.0)) : std::nullopt;
      fix_thrust_direction(problem, 2, d, u1, v);
      const auto solution = trajectory::solve_minimum_derivative(problem);
      const double t = solution.trajectory.start_time(2);
      const Eigen::VectorXd a = solution.trajectory.evaluate(t, 2);
      const Vector3d thrust = Vector3d(a[0], a[1], a[2]) + v.gravity() * Vector3d::UnitZ();
      EXPECT_LT((thrust.normalized() - d.normalized()).norm(), 1e-9) << order << " " << trial;
      if (u1) {
        EXPECT_NEAR(v.mass() * thrust.norm(), *u1, 1e-9 * *u1);
      }
      // The piece before ends with the same acceleration (continuity at the waypoint).
      const Eigen::VectorXd left = solution.trajectory.evaluate(t - 1e-12, 2);
      EXPECT_LT((left - a).norm(), 1e-6 * (1.0 + a.norm()));
    }
  }
}

}  // namespace
}  // namespace flatflight::planning

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/time_allocation.hpp"
#include "flatflight/trajectory/yaw.hpp"

namespace ft = flatflight::trajectory;

namespace {

constexpr double kPi = std::numbers::pi;

TEST(Yaw, UnwrapKeepsStepsWithinPi) {
  const auto u = ft::unwrap_angles({3.0, -3.0, 3.1, -3.1, 0.0});
  for (std::size_t i = 1; i < u.size(); ++i) EXPECT_LE(std::abs(u[i] - u[i - 1]), kPi);
  EXPECT_NEAR(u[1], -3.0 + 2 * kPi, 1e-15);
  EXPECT_NEAR(std::fmod(u[4], 2 * kPi), 0.0, 1e-12);
}

TEST(Yaw, PassesThroughFixedYawTheShortWayRound) {
  ft::YawProblem p;
  p.order = 3;
  p.durations = {1.0, 2.0, 1.5};
  p.yaw = {3.0, std::nullopt, -3.0, 0.5};
  const auto yaw = ft::plan_yaw(p);
  ASSERT_EQ(yaw.dimension(), 1);
  EXPECT_EQ(yaw.degree(), 5);
  EXPECT_NEAR(yaw.evaluate(0.0, 0)[0], 3.0, 1e-12);
  // -3 is reached as -3 + 2 pi (0.28 rad away from 3, not 6).
  EXPECT_NEAR(yaw.evaluate(3.0, 0)[0], -3.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(std::remainder(yaw.evaluate(4.5, 0)[0] - 0.5, 2 * kPi), 0.0, 1e-12);
  EXPECT_NEAR(yaw.evaluate(0.0, 1)[0], 0.0, 1e-12);
  EXPECT_NEAR(yaw.evaluate(4.5, 2)[0], 0.0, 1e-9);
  // No jump anywhere: sampled steps are small.
  double previous = yaw.evaluate(0.0, 0)[0];
  for (double t = 0.01; t <= 4.5; t += 0.01) {
    const double v = yaw.evaluate(t, 0)[0];
    EXPECT_LT(std::abs(v - previous), 0.1);
    previous = v;
  }
  p.order = 4;
  EXPECT_THROW(ft::plan_yaw(p), flatflight::InputError);
}

TEST(Yaw, FacesTheDirectionOfTravel) {
  // A quarter circle-ish path: east, then north.
  Eigen::MatrixXd w(3, 4);
  w << 0, 5, 10, 10, 0, 0, 5, 10, 1, 1, 1, 1;
  const ft::MinimumDerivativeProblem problem(4, w, {2.0, 2.0, 2.0});
  const auto position = ft::solve_minimum_derivative(problem).trajectory;
  const auto yaw = ft::plan_yaw_facing_travel(position);
  for (int j = 1; j < 3; ++j) {
    const double t = position.start_time(j);
    const Eigen::VectorXd v = position.evaluate(t, 1);
    const double heading = std::atan2(v[1], v[0]);
    EXPECT_NEAR(std::remainder(yaw.evaluate(t, 0)[0] - heading, 2 * kPi), 0.0, 1e-9);
    // Yaw rate equals the heading rate d/dt atan2(vy, vx), by finite differences.
    const double h = 1e-5;
    const Eigen::VectorXd vp = position.evaluate(t + h, 1), vm = position.evaluate(t - h, 1);
    const double fd =
        std::remainder(std::atan2(vp[1], vp[0]) - std::atan2(vm[1], vm[0]), 2 * kPi) / (2 * h);
    EXPECT_NEAR(yaw.evaluate(t, 1)[0], fd, 1e-5);
  }
  // At rest at the start: faces the first chord (east); at the end the last chord (north).
  EXPECT_NEAR(yaw.evaluate(0.0, 0)[0], 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(yaw.evaluate(6.0, 0)[0] - kPi / 2, 2 * kPi), 0.0, 1e-12);
}

TEST(TimeAllocation, TrapezoidalProfileTimes) {
  Eigen::MatrixXd w(3, 3);
  w << 0, 1, 11, 0, 0, 0, 0, 0, 0;
  const auto T = ft::trapezoidal_durations(w, 2.0, 1.0);
  // 1 m < v^2/a = 4 m: triangular, 2 sqrt(d/a) = 2 s. 10 m: d/v + v/a = 5 + 2 = 7 s.
  EXPECT_NEAR(T[0], 2.0, 1e-15);
  EXPECT_NEAR(T[1], 7.0, 1e-15);
  EXPECT_THROW(ft::trapezoidal_durations(w, 0.0, 1.0), flatflight::InputError);
}

TEST(TimeAllocation, AnalyticDurationGradientMatchesFiniteDifferences) {
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0), ut(0.5, 2.0);
  for (int K = 2; K <= 4; ++K) {
    for (bool standard : {true, false}) {
      const int N = 6;
      Eigen::MatrixXd w(3, N + 1);
      for (int j = 0; j <= N; ++j)
        for (int d = 0; d < 3; ++d) w(d, j) = u(gen);
      std::vector<double> T(N);
      for (double& t : T) t = ut(gen);
      ft::MinimumDerivativeProblem p(K, w, T);
      if (!standard) {
        p.fix(2, 1, Eigen::Vector3d(1.0, -0.5, 0.2));
        p.set_free(N, 1);
      }
      const auto s = ft::solve_minimum_derivative(p, {.duration_gradient = true});
      ASSERT_EQ(s.duration_gradient.size(), static_cast<std::size_t>(N));
      for (int i = 0; i < N; ++i) {
        const double h = 1e-5 * T[i];
        auto Tp = T, Tm = T;
        Tp[i] += h;
        Tm[i] -= h;
        p.set_durations(Tp);
        const double Jp = ft::solve_minimum_derivative(p).cost;
        p.set_durations(Tm);
        const double Jm = ft::solve_minimum_derivative(p).cost;
        p.set_durations(T);
        const double fd = (Jp - Jm) / (2 * h);
        EXPECT_NEAR(s.duration_gradient[i], fd, 1e-6 * (std::abs(fd) + s.cost / T[i]))
            << "K=" << K << " piece " << i;
      }
    }
  }
}

TEST(TimeAllocation, TimeWeightedOptimumIsStationaryAndBeatsTheStart) {
  ft::MinimumDerivativeProblem p = ft::reference_problem(8);
  const double rho = 1e4;
  double start = ft::solve_minimum_derivative(p).cost + rho * 8.0;
  const auto r = ft::optimize_durations(p, rho);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GE(r.solves, r.iterations);
  EXPECT_GE(r.seconds, 0.0);
  EXPECT_LT(r.objective, start);
  // Stationarity in T: dJ/dT_i = -rho.
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(r.solution.duration_gradient[i], -rho, 1e-5 * rho) << i;
  // For rest-to-rest min-snap, J scales as T^-7: the optimum balances 7 J = rho sum T.
  double sum = 0.0;
  for (double T : r.durations) sum += T;
  EXPECT_NEAR(7.0 * r.solution.cost, rho * sum, 1e-5 * rho * sum);
}

TEST(TimeAllocation, FixedTotalTimeOptimumEqualisesTheGradient) {
  ft::MinimumDerivativeProblem p = ft::reference_problem(8);
  const auto r = ft::optimize_durations_fixed_total(p, 12.0);
  EXPECT_TRUE(r.converged);
  double sum = 0.0;
  for (double T : r.durations) sum += T;
  EXPECT_NEAR(sum, 12.0, 1e-12);
  // KKT: dJ/dT_i equal for all i (the multiplier of sum T = total).
  double mean = 0.0;
  for (double g : r.solution.duration_gradient) mean += g / 8.0;
  for (double g : r.solution.duration_gradient) EXPECT_NEAR(g, mean, 1e-5 * std::abs(mean));
  // Never worse than the uniform allocation.
  p.set_durations(std::vector<double>(8, 1.5));
  EXPECT_LE(r.objective, ft::solve_minimum_derivative(p).cost);
}

}  // namespace

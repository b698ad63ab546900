// Inputs the fuzz targets found (fuzz/corpus/<target>/regression-*), replayed as tests with
// the property that failed, checked against an independent answer.
#include <gtest/gtest.h>

#include <cmath>

#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::hardening {
namespace {

// fuzz_min_derivative, regression-constant-rest: six waypoints at the same place, rest to
// rest, one axis. The optimum is the constant (zero cost); the solver returns coefficients
// of ~1e-12 (rounding), and the end velocity is 4e-12 instead of 0: rounding relative to
// the problem's scale |p| / T = 87 m/s, not an error, but it showed that a check relative
// to the coefficients' own size is wrong for trajectories that stay put.
TEST(FuzzRegressions, ConstantRestToRestStaysPut) {
  const double p = -20.8;
  Eigen::MatrixXd points = Eigen::MatrixXd::Constant(1, 6, p);
  std::vector<double> durations(5, 0.23794171540153961);
  durations[4] = 0.23794171540092574;
  const trajectory::MinimumDerivativeProblem problem(4, points, durations);
  const auto s = trajectory::solve_minimum_derivative(problem);
  EXPECT_LT(std::abs(s.cost), 1e-18);
  const double scale = std::abs(p);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j <= 7; ++j) {
      const double c = s.trajectory.coefficient(i, 0, j);
      const double want = j == 0 ? p : 0.0;
      EXPECT_NEAR(c * std::pow(durations[i], j), want, 1e-12 * scale) << i << " " << j;
    }
  }
  for (int r = 1; r <= 3; ++r) {
    const double end = s.trajectory.evaluate(s.trajectory.total_duration(), r)[0];
    // Measured: 1.8e-9 m/s^3 for r = 3, 1.2e-12 of the scale |p| / T^3.
    EXPECT_NEAR(end, 0.0, 1e-10 * scale / std::pow(durations[4], r)) << r;
  }
}

}  // namespace
}  // namespace flatflight::hardening

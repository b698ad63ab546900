// Re-fitting into few degree-7 pieces, and exact maxima of derivative norms: checked against
// dense sampling, analytic maxima and continuity computed from the coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/trajectory/refit.hpp"

namespace fs = std::filesystem;
using flatflight::trajectory::PiecewisePolynomial;
namespace tr = flatflight::trajectory;

namespace {

const fs::path kTraj0 = fs::path(FLATFLIGHT_TEST_DATA_DIR) / "crazyswarm-traj0.csv";

// Derivative r of axis d of piece i at local time tau, straight from the coefficients.
double local(const PiecewisePolynomial& p, int i, int d, int r, double tau) {
  double v = 0.0;
  for (int j = p.degree(); j >= r; --j) {
    double f = 1.0;
    for (int m = j - r + 1; m <= j; ++m) f *= m;
    v = v * tau + f * p.coefficient(i, d, j);
  }
  return v;
}

double dense_max_norm(const PiecewisePolynomial& p, int derivative, int first, int count,
                      int samples) {
  double worst = 0.0;
  const double T = p.total_duration();
  for (int k = 0; k <= samples; ++k) {
    const Eigen::VectorXd v = p.evaluate(T * k / samples, derivative);
    worst = std::max(worst, v.segment(first, count).norm());
  }
  return worst;
}

double dense_position_error(const PiecewisePolynomial& a, const PiecewisePolynomial& b,
                            int samples) {
  double worst = 0.0;
  const double T = a.total_duration();
  for (int k = 0; k <= samples; ++k) {
    const double t = T * k / samples;
    worst = std::max(worst, (a.evaluate(t).head(3) - b.evaluate(t).head(3)).norm());
  }
  return worst;
}

PiecewisePolynomial smooth_random(int degree, int pieces, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> durations, coeffs;
  for (int i = 0; i < pieces; ++i) durations.push_back(0.5 + std::abs(u(gen)));
  for (int i = 0; i < pieces * 4; ++i) {
    double f = 1.0;
    for (int j = 0; j <= degree; ++j, f *= j) coeffs.push_back(u(gen) / f);
  }
  return PiecewisePolynomial(4, degree, durations, coeffs);
}

}  // namespace

TEST(TrajectoryMaxNorm, AgreesWithAnalyticInteriorMaximum) {
  // x = t^2 (1 - t)^2 on [0, 1]: |x'| = |2t(1-t)(1-2t)| peaks at t = (3 - sqrt 3)/6 with
  // value sqrt(3)/9.
  const PiecewisePolynomial p(1, 4, {1.0}, {0.0, 0.0, 1.0, -2.0, 1.0});
  const auto m = tr::max_norm(p, 1, 0, 1, 1e-12);
  EXPECT_NEAR(m.value, std::sqrt(3.0) / 9.0, 1e-12);
  EXPECT_NEAR(std::min(std::abs(m.time - (3 - std::sqrt(3.0)) / 6),
                       std::abs(m.time - (3 + std::sqrt(3.0)) / 6)),
              0.0, 1e-5);
  EXPECT_GE(m.upper_bound, m.value);
  EXPECT_LE(m.upper_bound, m.value * (1 + 1e-12) + 1e-14);
  // A circle x = cos, y = sin is not a polynomial; a helix-like cubic speed: |v| of
  // (t, t^2) on [0, 2] is sqrt(1 + 4t^2), max sqrt(17) at the end.
  const PiecewisePolynomial q(2, 2, {2.0}, {0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  EXPECT_NEAR(tr::max_norm(q, 1, 0, 2).value, std::sqrt(17.0), 1e-12);
}

TEST(TrajectoryMaxNorm, BoundsDenseSamplingOfRandomTrajectories) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto p = smooth_random(7, 6, seed);
    for (int r = 0; r <= 3; ++r) {
      const auto m = tr::max_norm(p, r, 0, 3, 1e-9);
      const double dense = dense_max_norm(p, r, 0, 3, 20000);
      EXPECT_GE(m.upper_bound, dense * (1 - 1e-15));
      EXPECT_GE(m.value, dense * (1 - 1e-6));  // the maximiser lies between samples
      EXPECT_LE(m.upper_bound, m.value * (1 + 1e-9) + 1e-14);
      // Attained at m.time: from the right, or (these random pieces do not join) from the left.
      const double right = std::abs(p.evaluate(m.time, r).head(3).norm() - m.value);
      const double left = std::abs(p.evaluate(m.time - 1e-10, r).head(3).norm() - m.value);
      EXPECT_LT(std::min(right, left * 1e-3), 1e-11 * (1 + m.value))
          << "seed " << seed << " r " << r << " t " << m.time;
    }
  }
  EXPECT_THROW(tr::max_norm(smooth_random(3, 2, 1), 1, 2, 3), flatflight::InputError);
}

TEST(TrajectoryMaxNorm, StaysExactForMillisecondPiecesAndRefusesOverflow) {
  // 1 mm in 1 ms pieces: speeds of order 1 m/s, coefficients up to 1e18; and kilosecond
  // pieces (coefficients down to 1e-21). The maximum must not overflow, underflow or loop.
  for (const double T : {1e-3, 1e3}) {
    const auto p = smooth_random(7, 4, 6).time_scaled(T);
    const auto m = tr::max_norm(p, 1, 0, 3);
    const double dense = dense_max_norm(p, 1, 0, 3, 20000);
    EXPECT_GE(m.upper_bound, dense * (1 - 1e-12)) << T;
    EXPECT_GE(m.value, dense * (1 - 1e-6)) << T;
  }
  // 1e300 t^7 over 1e10 s: its derivative reaches 7e360, beyond a double.
  const PiecewisePolynomial huge(1, 7, {1e10}, {0, 1, 0, 0, 0, 0, 0, 1e300});
  EXPECT_THROW(tr::max_norm(huge, 1, 0, 1), flatflight::InputError);
}

TEST(TrajectoryRefit, DifferenceMatchesPointwiseSubtraction) {
  const auto a = smooth_random(7, 5, 3);
  auto durations = a.durations();
  // Same total, other breakpoints.
  const double T = a.total_duration();
  const auto b = smooth_random(5, 3, 4).time_scaled(T / smooth_random(5, 3, 4).total_duration());
  const auto diff = tr::difference(a, b);
  EXPECT_GE(diff.piece_count(), 7);
  for (int k = 0; k <= 1000; ++k) {
    const double t = T * k / 1000;
    for (int r = 0; r <= 3; ++r) {
      const Eigen::VectorXd expected = a.evaluate(t, r) - b.evaluate(t, r);
      EXPECT_LE((diff.evaluate(t, r) - expected).norm(), 1e-9 * (1 + expected.norm()))
          << "t " << t << " r " << r;
    }
  }
}

TEST(TrajectoryRefit, CrazyswarmTrajectoryFitsThirtyOnePiecesWithASmallBoundedError) {
  const auto original = flatflight::io::read_crazyflie_csv(kTraj0);
  ASSERT_EQ(original.piece_count(), 32);
  const auto r = tr::refit(original);
  const auto& p = r.trajectory;
  EXPECT_EQ(p.piece_count(), 31);
  EXPECT_EQ(p.degree(), 7);
  EXPECT_EQ(p.dimension(), 4);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(p.total_duration(), original.total_duration(), 1e-12);
  // The reported figures against an independent dense sampling (10^5 points).
  const double dense = dense_position_error(p, original, 100000);
  EXPECT_LE(dense, r.position_error_bound * (1 + 1e-9));
  EXPECT_GE(r.position_error_bound, r.max_position_error);
  EXPECT_NEAR(dense, r.max_position_error, 0.05 * r.max_position_error + 1e-6);
  // Merging two of 32 pieces costs little: the published pieces themselves only join to
  // about 2e-4 m. (Measured: see docs/formats.md.)
  EXPECT_LT(r.position_error_bound, 0.02);
  std::printf("traj0 refit: max error %.3e m at t = %.3f s, bound %.3e m, %d grid points\n",
              r.max_position_error, r.max_position_error_time, r.position_error_bound,
              r.grid_points);
  // C^3 at every new breakpoint, from the coefficients on both sides.
  for (int i = 0; i + 1 < p.piece_count(); ++i) {
    for (int d = 0; d < 4; ++d) {
      for (int k = 0; k <= 3; ++k) {
        const double left = local(p, i, d, k, p.duration(i));
        const double right = local(p, i + 1, d, k, 0.0);
        EXPECT_NEAR(left, right, 1e-9 * (1 + std::abs(left)))
            << "piece " << i << " d " << d << " k " << k;
      }
    }
  }
  // The ends keep the original's derivatives 0..3 (a rest-to-rest flight stays one).
  const int last = p.piece_count() - 1;
  const int olast = original.piece_count() - 1;
  for (int d = 0; d < 4; ++d) {
    for (int k = 0; k <= 3; ++k) {
      EXPECT_NEAR(local(p, 0, d, k, 0.0), local(original, 0, d, k, 0.0), 1e-12);
      EXPECT_NEAR(local(p, last, d, k, p.duration(last)),
                  local(original, olast, d, k, original.duration(olast)), 1e-9);
    }
  }
}

TEST(TrajectoryRefit, ErrorFallsWithMorePiecesAndFittingTrajectoriesAreCopied) {
  const auto original = flatflight::io::read_crazyflie_csv(kTraj0);
  tr::RefitOptions few;
  few.max_pieces = 12;
  tr::RefitOptions more;
  more.max_pieces = 24;
  const auto a = tr::refit(original, few);
  const auto b = tr::refit(original, more);
  EXPECT_EQ(a.trajectory.piece_count(), 12);
  EXPECT_EQ(b.trajectory.piece_count(), 24);
  EXPECT_LT(b.position_error_bound, a.position_error_bound);
  EXPECT_LE(dense_position_error(a.trajectory, original, 20000),
            a.position_error_bound * (1 + 1e-9));

  // 31 or fewer pieces of degree <= 7: copied exactly.
  const auto small = smooth_random(5, 4, 9);
  const auto c = tr::refit(small);
  EXPECT_TRUE(c.exact);
  EXPECT_EQ(c.position_error_bound, 0.0);
  EXPECT_EQ(c.trajectory.degree(), 7);
  for (int k = 0; k <= 100; ++k) {
    const double t = small.total_duration() * k / 100;
    EXPECT_EQ(c.trajectory.evaluate(t), small.evaluate(t));
  }
}

// One polynomial of degree 7 per axis, cut into 40 pieces: every merged span is again a
// degree-7 polynomial, so the Hermite interpolants, the least-squares fit and the emitted
// coefficients must all give it back to round-off. (A wrong entry in the Hermite tables would
// show here as an error of the size of the trajectory.)
TEST(TrajectoryRefit, GivesBackADegreeSevenPolynomialCutIntoPieces) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), length(0.5, 2.0);
  const int pieces = 40;
  std::vector<double> durations(pieces), global(4 * 8);
  for (double& T : durations) T = length(gen);
  double total = 0.0;
  for (double T : durations) total += T;
  // Coefficients scaled so every derivative stays of order 1 over [0, total].
  for (int d = 0; d < 4; ++d)
    for (int j = 0; j <= 7; ++j) global[d * 8 + j] = u(gen) / std::pow(total, j);
  std::vector<double> coefficients;
  double start = 0.0;
  for (int i = 0; i < pieces; ++i) {
    for (int d = 0; d < 4; ++d)  // Taylor shift to the piece's start: sum_j C(j, m) c_j t0^(j-m)
      for (int m = 0; m <= 7; ++m) {
        double c = 0.0, binomial = 1.0;
        for (int j = m; j <= 7; ++j) {
          c += binomial * global[d * 8 + j] * std::pow(start, j - m);
          binomial = binomial * (j + 1) / (j + 1 - m);
        }
        coefficients.push_back(c);
      }
    start += durations[i];
  }
  const PiecewisePolynomial original(4, 7, durations, coefficients);
  const auto r = tr::refit(original);
  EXPECT_EQ(r.trajectory.piece_count(), 31);
  EXPECT_FALSE(r.exact);
  EXPECT_LT(r.position_error_bound, 1e-11);
  EXPECT_LT(dense_position_error(r.trajectory, original, 20000), 1e-11);
  for (int k = 0; k <= 200; ++k) {
    const double t = total * k / 200;
    for (int rr = 1; rr <= 3; ++rr)
      EXPECT_LT((r.trajectory.evaluate(t, rr) - original.evaluate(t, rr)).norm(), 1e-9) << t;
  }
}

TEST(TrajectoryRefit, HigherDegreeTrajectoriesAreSplitUntilTheToleranceHolds) {
  const auto high = smooth_random(9, 1, 5).time_scaled(3.0);  // one piece: no jumps to fit
  tr::RefitOptions loose;
  loose.max_pieces = 31;
  loose.tolerance = 1e-6;
  const auto r = tr::refit(high, loose);
  EXPECT_LE(r.position_error_bound, 1e-6);
  EXPECT_LE(r.trajectory.piece_count(), 31);
  EXPECT_GT(r.trajectory.piece_count(), 1);
  EXPECT_LE(dense_position_error(r.trajectory, high, 20000),
            r.position_error_bound * (1 + 1e-9) + 1e-15);
  EXPECT_THROW(tr::refit(high, tr::RefitOptions{0, 0.0, 48}), flatflight::InputError);
}

TEST(TrajectoryRefit, CrazyswarmTrajectoryAndItsRefitAreWithinTheCrazyflieLimits) {
  // The published file, read and evaluated, through the flatness map against
  // the crazyflie preset (every rotor force, body rates, tilt, speed; pieces enclosed
  // exactly), and the same for its 31-piece re-fit that the firmware can hold.
  const auto original = flatflight::io::read_crazyflie_csv(kTraj0);
  const auto vehicle = flatflight::model::preset("crazyflie");
  const auto report = flatflight::flatness::check_feasibility(original, vehicle);
  EXPECT_TRUE(report.complete);
  EXPECT_TRUE(report.feasible) << report.describe();
  const auto refitted = tr::refit(original).trajectory;
  const auto after = flatflight::flatness::check_feasibility(refitted, vehicle);
  EXPECT_TRUE(after.feasible) << after.describe();
  // Four times faster it is not: the check must be able to fail.
  const auto fast = flatflight::flatness::check_feasibility(original, vehicle, {}, 0.25);
  EXPECT_FALSE(fast.feasible);
}

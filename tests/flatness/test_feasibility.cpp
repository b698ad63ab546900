// Feasibility against the vehicle's limits: between-sample violations, agreement with dense
// sampling, time scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/time_scaling.hpp"
#include "flatflight/model/presets.hpp"
#include "sinusoid_trajectory.hpp"

namespace flatflight::flatness {
namespace {

using trajectory::PiecewisePolynomial;

// Hover for 1 s, a vertical dip z = -c tau^4 (d - tau)^4 lasting d, hover for 1 s: degree 8
// pieces, 3 dimensions. c is chosen so that the peak (upward, at the centre) acceleration is
// peak_acc; the flanks reach -0.63 peak_acc.
PiecewisePolynomial bump_trajectory(double d, double peak_acc) {
  // (tau^4 (d - tau)^4)'' peaks at tau = d/2 with value ... found numerically below.
  std::vector<double> poly(9, 0.0);  // tau^4 (d - tau)^4 = sum_k C(4,k) d^(4-k) (-1)^k tau^(4+k)
  const double binom[5] = {1, 4, 6, 4, 1};
  for (int k = 0; k <= 4; ++k) {
    // A dip (minus the bump), so that the largest upward acceleration is at its centre.
    poly[static_cast<std::size_t>(4 + k)] = -binom[k] * std::pow(d, 4 - k) * (k % 2 ? -1.0 : 1.0);
  }
  double max_acc = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double tau = d * i / 1000.0;
    double acc = 0.0;
    for (int p = 2; p <= 8; ++p)
      acc += p * (p - 1) * poly[static_cast<std::size_t>(p)] * std::pow(tau, p - 2);
    max_acc = std::max(max_acc, acc);
  }
  const double c = peak_acc / max_acc;
  std::vector<double> coefficients(3 * 3 * 9, 0.0);
  for (int p = 0; p <= 8; ++p) {
    coefficients[static_cast<std::size_t>((1 * 3 + 2) * 9 + p)] =
        c * poly[static_cast<std::size_t>(p)];
  }
  for (int piece = 0; piece < 3; ++piece)
    coefficients[static_cast<std::size_t>((piece * 3 + 2) * 9)] += 1.0;
  return PiecewisePolynomial(3, 8, {1.0, d, 1.0}, coefficients);
}

TEST(Feasibility, CatchesARotorViolationBetweenTwoCoarseSamples) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const double peak = 12.0;  // m/s^2: m (g + 12) / 4 = 0.1636 N > force_max 0.14375 N
  const PiecewisePolynomial traj = bump_trajectory(0.02, peak);
  // A sampler at 10 Hz sees nothing wrong.
  for (int k = 0; k <= 20; ++k) {
    const FlatState s = flat_state(sample_flat_output(traj, 0.1 * k), vehicle);
    EXPECT_LE(s.rotor_forces.maxCoeff(), vehicle.force_max().maxCoeff()) << k;
  }
  FeasibilityOptions options;
  options.time_resolution = 1e-4;
  options.stop_at_first = false;
  const FeasibilityReport r = check_feasibility(traj, vehicle, options);
  std::printf("  %s\n", r.describe().c_str());
  ASSERT_FALSE(r.feasible);
  ASSERT_TRUE(r.first && r.worst);
  EXPECT_EQ(r.first->limit, Limit::kRotorForceMax);
  EXPECT_GT(r.first->time, 1.0);
  EXPECT_LT(r.first->time, 1.01);
  // The worst excess is the analytic one at the peak, to within the sampling resolution.
  const double expected =
      vehicle.mass() * (vehicle.gravity() + peak) / 4.0 - vehicle.force_max()[0];
  EXPECT_NEAR(r.worst->excess, expected, 2e-3 * expected);
  EXPECT_NEAR(r.worst->time, 1.01, 2e-4);
  // Below the rotors' capacity (g + 9 < 19.17, flanks -5.7 > -g) the dip is certified.
  const FeasibilityReport ok = check_feasibility(bump_trajectory(0.02, 9.0), vehicle, options);
  std::printf("  %s\n", ok.describe().c_str());
  EXPECT_TRUE(ok.feasible);
  EXPECT_TRUE(ok.complete);
  EXPECT_EQ(ok.unresolved_excess, 0.0);
  // At peak 17 the flanks fall below -g: the dip passes through free fall (b3 turns over
  // between two samples), which is a violation even though no sample lands on it.
  const FeasibilityReport flip = check_feasibility(bump_trajectory(0.02, 17.0), vehicle, options);
  std::printf("  %s\n", flip.describe().c_str());
  ASSERT_FALSE(flip.feasible);
  EXPECT_EQ(flip.first->limit, Limit::kSingular);
  EXPECT_EQ(flip.first->singularity, Singularity::kFreeFall);
}

// The first violation agrees with a dense sampling of a random trajectory with yaw,
// given only as a callable with bounds on its crackle and yaw jerk (dense: 20 us).
TEST(Feasibility, FirstViolationOfACallableMatchesDenseSampling) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  std::mt19937_64 gen(5);
  int violated = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const testing::SinusoidTrajectory traj =
        testing::SinusoidTrajectory::random(gen, 0.3 + 0.25 * trial, 4.0, 1.0);
    DerivativeBounds bounds;
    for (int d = 0; d < 4; ++d) {
      double sum = 0.0;
      for (int k = 0; k < testing::SinusoidTrajectory::kTerms; ++k) {
        sum += std::abs(traj.amplitude[d][k]) * std::pow(traj.frequency[d][k], d < 3 ? 5 : 3);
      }
      if (d < 3)
        bounds.max_crackle = std::max(bounds.max_crackle, sum);
      else
        bounds.max_yaw_jerk = sum;
    }
    const double duration = 3.0;
    FeasibilityOptions options;
    options.time_resolution = 1e-4;
    const FeasibilityReport r =
        check_feasibility([&](double t) { return traj.at(t); }, duration, bounds, vehicle, options);
    // Dense reference.
    double t_ref = -1.0;
    for (int i = 0; i <= 150000 && t_ref < 0; ++i) {
      const double t = duration * i / 150000.0;
      const FlatState s = flat_state(traj.at(t), vehicle);
      if ((s.rotor_forces - vehicle.force_max()).maxCoeff() > 0.0 ||
          (vehicle.force_min() - s.rotor_forces).maxCoeff() > 0.0)
        t_ref = t;
    }
    std::printf("  trial %d: %s; dense first violation %.6f\n", trial, r.describe().c_str(), t_ref);
    EXPECT_EQ(r.feasible, t_ref < 0.0);
    if (t_ref >= 0.0) {
      ++violated;
      ASSERT_TRUE(r.first);
      EXPECT_NEAR(r.first->time, t_ref, 1.2e-4);
    }
  }
  EXPECT_GE(violated, 2);
}

TEST(Feasibility, SingularPointIsAViolation) {
  const model::Vehicle vehicle = model::preset("plus");
  // Free fall from t = 0.5 s: z'' = -g there (a single piece z = 1 - g/2 (t - 0.5)^2 ...).
  const double g = vehicle.gravity();
  const FlatTrajectory f = [g](double t) {
    FlatOutput o;
    o.acceleration.z() = -g * std::min(1.0, t);  // reaches -g at t = 1
    o.jerk.z() = t < 1.0 ? -g : 0.0;
    return o;
  };
  const FeasibilityReport r = check_feasibility(f, 2.0, {}, vehicle);
  ASSERT_FALSE(r.feasible);
  // The rotors (minimum force 0) run out before free fall itself.
  EXPECT_LE(r.first->time, 1.0 + 1e-3);
}

TEST(TimeScaling, SmallestFeasibleAlphaSitsOnTheRotorLimit) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const PiecewisePolynomial traj = bump_trajectory(0.2, 30.0);
  TimeScaleOptions options;
  options.relative_precision = 1e-5;
  options.feasibility.time_resolution = 1e-5;
  const TimeScaleResult r = smallest_feasible_time_scale(traj, vehicle, options);
  std::printf("  alpha* = %.6f (speed-up %.4f) after %d checks; below: %s\n", r.alpha, r.speedup,
              r.iterations, r.below ? r.below->describe().c_str() : "-");
  ASSERT_TRUE(r.found);
  EXPECT_GT(r.alpha, 1.0);
  // Independent: a purely vertical bump scaled by alpha has peak acceleration 30 / alpha^2,
  // and feasibility ends where m (g + 30 / alpha^2) / 4 = force_max.
  const double a_max = 4.0 * vehicle.force_max()[0] / vehicle.mass() - vehicle.gravity();
  const double alpha_exact = std::sqrt(30.0 / a_max);
  EXPECT_NEAR(r.alpha, alpha_exact, 3e-5 * alpha_exact);
  // A trajectory with slack can be sped up.
  const TimeScaleResult fast =
      smallest_feasible_time_scale(bump_trajectory(0.2, 3.0), vehicle, options);
  EXPECT_NEAR(fast.speedup, std::sqrt(a_max / 3.0), 1e-4 * fast.speedup);
}

// Where bisection's monotonicity fails: a_z in [-1.5 g, -1.2 g] is flown inverted at
// alpha = 1; for alpha in (sqrt(1.2), sqrt(1.5)) the thrust passes through zero mid-flight;
// large alphas are upright again. The feasible set is [alpha_min, 1.095] U [1.225, inf).
TEST(TimeScaling, DetectsANonMonotoneFeasibleSet) {
  const model::Vehicle vehicle = model::preset("plus");
  const double g = vehicle.gravity();
  std::vector<double> c(3 * 4, 0.0);
  c[2 * 4 + 2] = -0.75 * g;  // z = -0.75 g t^2 + 0.05 g t^3: z'' = -1.5 g + 0.3 g t
  c[2 * 4 + 3] = 0.05 * g;
  const PiecewisePolynomial traj(3, 3, {1.0}, c);
  EXPECT_TRUE(check_feasibility(traj, vehicle).feasible);
  const FeasibilityReport mid = check_feasibility(traj, vehicle, {}, 1.15);
  ASSERT_FALSE(mid.feasible);
  EXPECT_EQ(mid.first->limit, Limit::kSingular);
  EXPECT_TRUE(check_feasibility(traj, vehicle, {}, 1.3).feasible);
  TimeScaleOptions options;
  options.relative_precision = 1e-5;
  options.monotonicity_samples = 16;
  const TimeScaleResult r = smallest_feasible_time_scale(traj, vehicle, options);
  const double thrust_per_mass = 4.0 * vehicle.force_max()[0] / vehicle.mass();
  EXPECT_NEAR(r.alpha, std::sqrt(1.5 * g / (thrust_per_mass + g)), 1e-4);
  EXPECT_FALSE(r.monotone);
}

}  // namespace
}  // namespace flatflight::flatness

// Monte Carlo basin estimation: uniform sampling on SO(3), determinism independent of the
// thread count, and the guarantee's counter-example count on a small batch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "flatflight/control/geometric.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/monte_carlo.hpp"

namespace flatflight::sim {
namespace {

TEST(MonteCarlo, InitialAttitudesAreUniformOnSO3) {
  MonteCarloOptions o;
  o.trials = 4000;
  o.seed = 11;
  const auto init = sample_initial_conditions(o);
  // Haar measure: the rotation angle has CDF (theta - sin theta) / pi. Kolmogorov-Smirnov.
  std::vector<double> a;
  for (const auto& t : init) a.push_back(math::rotation_angle(t.R_WB));
  std::sort(a.begin(), a.end());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double F = (a[i] - std::sin(a[i])) / std::numbers::pi;
    d = std::max({d, std::abs(F - static_cast<double>(i) / static_cast<double>(a.size())),
                  std::abs(F - static_cast<double>(i + 1) / static_cast<double>(a.size()))});
  }
  EXPECT_LT(d, 1.63 / std::sqrt(4000.0));  // 1% level
  // |w(0)| uniform on [0, max]: mean max/2.
  double mean = 0.0;
  for (const auto& t : init) mean += t.omega_B.norm() / o.max_body_rate;
  EXPECT_NEAR(mean / 4000.0, 0.5, 0.015);
}

TEST(MonteCarlo, ResultsDependOnTheSeedNotOnTheThreadCount) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::AnyController c = control::GeometricController(v);
  MonteCarloOptions o;
  o.trials = 8;
  o.duration = 1.0;
  o.seed = 5;
  const auto init = sample_initial_conditions(o);
  const auto again = sample_initial_conditions(o);
  for (std::size_t i = 0; i < init.size(); ++i) {
    EXPECT_EQ(init[i].R_WB, again[i].R_WB);
    EXPECT_EQ(init[i].omega_B, again[i].omega_B);
  }
  o.threads = 1;
  const auto one = run_trials(v, c, init, control::GeometricGains{}, o);
  o.threads = 3;
  const auto three = run_trials(v, c, init, control::GeometricGains{}, o);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].converged, three[i].converged);
    EXPECT_EQ(one[i].final_attitude_error, three[i].final_attitude_error);  // bitwise
    EXPECT_EQ(one[i].final_position_error, three[i].final_position_error);
  }
  o.seed = 6;
  EXPECT_NE(sample_initial_conditions(o)[0].R_WB, init[0].R_WB);
}

TEST(MonteCarlo, NoCounterExampleToTheTrackingGuaranteeOnASmallBatch) {
  const model::Vehicle v = model::preset("hummingbird");
  MonteCarloOptions o;
  o.trials = 24;
  const control::AnyController c = control::GeometricController(v);
  o.max_body_rate = 8.0;
  o.duration = 4.0;
  const auto out = run_trials(v, c, sample_initial_conditions(o), control::GeometricGains{}, o);
  const BasinCounts n = count(out);
  EXPECT_EQ(n.trials, 24);
  EXPECT_GT(n.tracking_guaranteed, 0);
  EXPECT_EQ(n.tracking_counterexamples, 0);
  EXPECT_GE(n.converged, n.tracking_guaranteed);
  const auto by_angle = fraction_by_angle(out, 6);
  long total = 0;
  for (const auto& b : by_angle) total += b.trials;
  EXPECT_EQ(total, 24);
}

TEST(MonteCarlo, RateAtFractionInterpolatesBetweenBinCentres) {
  // Bins of 1 rad/s on [0, 4]: fractions 1, 1, 0.6, 0.2 -> crosses 0.5 at 2.5 + 0.25 = 2.75.
  std::vector<TrialOutcome> out;
  const int converged[4] = {5, 5, 3, 1};
  for (int bin = 0; bin < 4; ++bin) {
    for (int k = 0; k < 5; ++k) {
      TrialOutcome t;
      t.omega_norm = bin + 0.5;
      t.converged = k < converged[bin];
      out.push_back(t);
    }
  }
  EXPECT_NEAR(rate_at_fraction(out, 4, 4.0, 0.5), 2.75, 1e-15);
  EXPECT_NEAR(rate_at_fraction(out, 4, 4.0, 0.1), 4.0, 1e-15);
}

TEST(MonteCarlo, RejectsBadOptions) {
  MonteCarloOptions o;
  o.trials = 0;
  EXPECT_THROW(sample_initial_conditions(o), InputError);
  o.trials = 1;
  o.physics_dt = 3e-4;  // 2 ms is not a whole number of 0.3 ms steps
  EXPECT_THROW(sample_initial_conditions(o), InputError);
}

}  // namespace
}  // namespace flatflight::sim

namespace flatflight::sim {
namespace {

// The margins logged at every control step through the simulator: a recovery from 150
// degrees starts outside the guarantee and enters it for good once the attitude is back.
TEST(BasinDiagnostics, LoggedAtEveryControlStepShowWhenRecoveryIsGuaranteed) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController geo(v);
  std::vector<Agent> agents(1, Agent{v, model::hover_state(v), geo, {}, 500.0, {}, {}, {}, {}});
  agents[0].initial.R_WB = math::exp_so3(Eigen::Vector3d(150.0 * std::numbers::pi / 180.0, 0, 0));
  agents[0].diagnostic_names = basin_diagnostic_names();
  agents[0].diagnostics =
      basin_diagnostics(geo, [](double) { return control::Reference::hover(); });
  Options o;
  o.duration = 3.0;
  o.log_rate = 500.0;
  const Result r = simulate(agents, o);
  ASSERT_FALSE(r.diverged) << r.message;
  const Log& log = r.logs[0];
  const std::size_t n = log.diagnostic_names.size();
  ASSERT_EQ(n, 7u);
  ASSERT_EQ(log.diagnostics.size(), log.samples.size() * n);
  EXPECT_EQ(log.diagnostics[3], 0.0);  // not guaranteed at t = 0 (Psi = 1.87)
  EXPECT_NEAR(log.diagnostics[0], 1.0 - std::cos(150.0 * std::numbers::pi / 180.0), 1e-9);
  // The last time it is not guaranteed, and from then on guaranteed until the end.
  std::size_t last_out = 0;
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    if (log.diagnostics[k * n + 3] == 0.0) last_out = k;
  }
  EXPECT_LT(log.samples[last_out].t, 1.5);
  EXPECT_GT(log.samples[last_out].t, 0.05);
  EXPECT_EQ(log.diagnostics[(log.samples.size() - 1) * n + 3], 1.0);
}

}  // namespace
}  // namespace flatflight::sim

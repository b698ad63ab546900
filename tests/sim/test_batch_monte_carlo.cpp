// The Monte Carlo study on the batched simulator against the single-vehicle study
// (run_trials with a control::AnyController): the same outcomes, for any thread count, and a
// gain and parameter sweep against per-vehicle single-vehicle runs.
#include <gtest/gtest.h>

#include <random>

#include "batch_fixtures.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/monte_carlo.hpp"

namespace flatflight::sim {
namespace {

// The single-vehicle study's controller: the geometric one, type-erased.
control::AnyController law_of(const control::GeometricController& geo) {
  return geo;
}

void expect_same_outcome(const TrialOutcome& a, const TrialOutcome& b, std::size_t i) {
  EXPECT_EQ(a.converged, b.converged) << "trial " << i;
  EXPECT_EQ(a.diverged, b.diverged) << "trial " << i;
  EXPECT_EQ(a.angle, b.angle) << "trial " << i;
  EXPECT_EQ(a.omega_norm, b.omega_norm) << "trial " << i;
  EXPECT_EQ(a.margins.psi, b.margins.psi) << "trial " << i;
  EXPECT_EQ(a.margins.tracking_guaranteed, b.margins.tracking_guaranteed) << "trial " << i;
  EXPECT_EQ(a.margins.tracking_energy_margin, b.margins.tracking_energy_margin) << "trial " << i;
  // The final errors are computed from the flown states: equal to 1e-12 at least (the
  // batch reproduces the single-vehicle path's arithmetic, so in practice bit for bit).
  EXPECT_NEAR(a.final_attitude_error, b.final_attitude_error, 1e-12) << "trial " << i;
  EXPECT_NEAR(a.final_position_error, b.final_position_error, 1e-12) << "trial " << i;
}

TEST(BatchMonteCarlo, SameOutcomesAsTheSingleVehicleStudy) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController geo(v);
  const control::AnyController law = law_of(geo);
  MonteCarloOptions o;
  o.trials = 150;  // two full blocks and a partial one
  o.duration = 3.0;
  o.max_body_rate = 20.0;
  o.criterion.window = 0.5;
  o.seed = 4;
  const auto init = sample_initial_conditions(o);
  const auto single = run_trials(v, law, init, control::GeometricGains{}, o);
  const auto batched = run_trials(v, geo, init, control::GeometricGains{}, o);
  ASSERT_EQ(batched.size(), single.size());
  long converged = 0, failed = 0;
  for (std::size_t i = 0; i < single.size(); ++i) {
    expect_same_outcome(batched[i], single[i], i);
    converged += single[i].converged ? 1 : 0;
    failed += single[i].converged ? 0 : 1;
  }
  // Both verdicts occur, so the comparison covers both.
  RecordProperty("converged", std::to_string(converged));
  EXPECT_GT(converged, 10);
  EXPECT_GT(failed, 10);
}

TEST(BatchMonteCarlo, DivergenceIsDetectedAsInTheSingleVehicleStudy) {
  // Weak rotors, strong initial rates and a tight bound: most trials leave the bounds.
  model::VehicleParams p = model::preset_params("crazyflie");
  const model::Vehicle v(p);
  const control::GeometricController geo(v);
  const control::AnyController law = law_of(geo);
  MonteCarloOptions o;
  o.trials = 40;
  o.duration = 1.0;
  o.max_body_rate = 60.0;
  o.max_body_rate_bound = 40.0;
  o.max_position_error = 0.5;
  const auto init = sample_initial_conditions(o);
  const auto single = run_trials(v, law, init, control::GeometricGains{}, o);
  const auto batched = run_trials(v, geo, init, control::GeometricGains{}, o);
  long diverged = 0;
  for (std::size_t i = 0; i < single.size(); ++i) {
    expect_same_outcome(batched[i], single[i], i);
    diverged += single[i].diverged ? 1 : 0;
  }
  EXPECT_GT(diverged, 5);
}

TEST(BatchMonteCarlo, BitIdenticalForAnyThreadCount) {
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController geo(v);
  MonteCarloOptions o;
  o.trials = 200;
  o.duration = 1.0;
  o.criterion.window = 0.2;
  const auto init = sample_initial_conditions(o);
  const auto with_threads = [&](int threads) {
    MonteCarloOptions t = o;
    t.threads = threads;
    return run_trials(v, geo, init, control::GeometricGains{}, t);
  };
  const auto one = with_threads(1);
  for (const int threads : {2, 3}) {
    const auto other = with_threads(threads);
    for (std::size_t i = 0; i < one.size(); ++i) {
      ASSERT_EQ(other[i].converged, one[i].converged) << threads << " threads, trial " << i;
      ASSERT_EQ(other[i].final_attitude_error, one[i].final_attitude_error);  // bitwise
      ASSERT_EQ(other[i].final_position_error, one[i].final_position_error);
    }
  }
  // A shard of the study (trials 70..129) gives the same outcomes for its trials.
  const std::vector<TrialInitial> shard(init.begin() + 70, init.begin() + 130);
  const auto part = run_trials(v, geo, shard, control::GeometricGains{}, o);
  for (std::size_t i = 0; i < shard.size(); ++i) {
    EXPECT_EQ(part[i].final_attitude_error, one[70 + i].final_attitude_error);
    EXPECT_EQ(part[i].converged, one[70 + i].converged);
  }
  for (long i = 0; i < o.trials; i += 37) {
    const TrialInitial t = sample_initial_condition(o, i);
    EXPECT_EQ(t.R_WB, init[static_cast<std::size_t>(i)].R_WB);
    EXPECT_EQ(t.omega_B, init[static_cast<std::size_t>(i)].omega_B);
  }
}

TEST(BatchMonteCarlo, SweepMatchesEachVehicleFlownAlone) {
  std::mt19937_64 gen(8);
  std::vector<BatchVehicle> vehicles;
  for (int k = 0; k < 5; ++k) vehicles.push_back(testing::random_batch_vehicle(gen));
  MonteCarloOptions o;
  o.trials = 60;
  o.duration = 1.0;
  o.criterion.window = 0.2;
  o.max_body_rate = 10.0;
  const auto init = sample_initial_conditions(o);
  std::vector<int> trial_vehicle(init.size());
  for (std::size_t j = 0; j < init.size(); ++j) trial_vehicle[j] = static_cast<int>(j * 7 % 5);
  const auto sweep = run_trials(vehicles, trial_vehicle, init, o);
  for (std::size_t j = 0; j < init.size(); ++j) {
    const BatchVehicle& b = vehicles[static_cast<std::size_t>(trial_vehicle[j])];
    const control::GeometricController geo(b.vehicle, b.gains, b.options);
    const TrialOutcome alone =
        run_trial(b.vehicle, law_of(geo), init[j], control::Reference::hover(), b.gains, o);
    expect_same_outcome(sweep[j], alone, j);
  }
  EXPECT_THROW(run_trials(vehicles, std::vector<int>(init.size(), 5), init, o), InputError);
  EXPECT_THROW(run_trials(vehicles, std::vector<int>(3, 0), init, o), InputError);
}

TEST(BatchMonteCarlo, RefusesAControllerBuiltForAnotherVehicle) {
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController other(model::preset("hummingbird"));
  MonteCarloOptions o;
  o.trials = 2;
  EXPECT_THROW(run_trials(v, other, sample_initial_conditions(o), control::GeometricGains{}, o),
               InputError);
}

}  // namespace
}  // namespace flatflight::sim

#pragma once
// Monte Carlo estimation of a controller's basin of attraction about hover.
//
// Each trial starts at the hover position with zero velocity, its rotors at hover speed, an
// attitude drawn uniformly on SO(3) (math::random_rotation) and a body rate of magnitude
// uniform in [0, max_body_rate] about a uniformly drawn axis; the closed loop (hover
// reference, controller at control_rate with a zero-order hold, model::Integrator at
// physics_dt, rotor saturation and motor lag as the vehicle has them) flies for `duration`.
//
// Convergence criterion (ConvergenceCriterion): the run never diverged, and at every control
// step in the last `window` seconds the attitude is within `attitude` rad of the hover
// attitude Rz(yaw_T), |w| <= body_rate, |v| <= speed and |p - p_T| <= position.
//
// Determinism: trial i draws from its own mt19937_64 seeded from (seed, i) by splitmix64, and
// trials are independent, so results depend on MonteCarloOptions::seed only, not on the thread count.
#include <cstdint>
#include <functional>
#include <vector>

#include "flatflight/control/basin.hpp"
#include "flatflight/control/controller.hpp"
#include "flatflight/control/reference.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/sim/batch.hpp"
#include "flatflight/sim/simulator.hpp"

namespace flatflight::sim {

struct ConvergenceCriterion {
  double attitude = 0.05;  // rad
  double body_rate = 0.1;  // rad/s
  double speed = 0.1;      // m/s
  double position = 0.1;   // m
  double window = 0.5;     // s, at the end of the run
};

// Caps checked by validate(): seconds per trial, and physics steps over all trials.
inline constexpr double kMaxTrialDuration = 1e4;
inline constexpr double kMaxMonteCarloSteps = 2e10;

struct MonteCarloOptions {
  long trials = 1000;
  std::uint64_t seed = 1;
  int threads = 0;              // 0: std::thread::hardware_concurrency()
  double max_body_rate = 20.0;  // rad/s, |w(0)| ~ U[0, max]
  double duration = 5.0;        // s
  double control_rate = kDefaultControlRate;  // Hz
  double physics_dt = kDefaultPhysicsDt;      // s
  ConvergenceCriterion criterion;
  // Divergence: a non-finite state or one beyond these stops the trial (not converged).
  double max_position_error = 1e3;   // m
  double max_body_rate_bound = 1e4;  // rad/s
};

struct TrialInitial {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
};

struct TrialOutcome {
  double angle = 0.0;             // rad, rotation angle between R(0) and the hover attitude
  double omega_norm = 0.0;        // rad/s, |w(0)|
  control::BasinMargins margins;  // at t = 0, against R_des(0) = hover attitude, e_w = w(0)
  bool converged = false;
  bool diverged = false;
  double final_attitude_error = 0.0;  // rad
  double final_position_error = 0.0;  // m
};

// Throws InputError naming the option for a bad one (trials < 1, non-positive rates, ...).
void validate(const MonteCarloOptions& options);

// The initial conditions of trials [0, options.trials), deterministic for options.seed.
std::vector<TrialInitial> sample_initial_conditions(const MonteCarloOptions& options);

// One trial; `basin_gains` only feed the margins (the inequalities are the geometric
// controller's).
TrialOutcome run_trial(const model::Vehicle& vehicle, const control::AnyController& controller,
                       const TrialInitial& initial, const control::Reference& reference,
                       const control::GeometricGains& basin_gains,
                       const MonteCarloOptions& options);

// All trials, on options.threads threads; outcome i belongs to initial condition i.
std::vector<TrialOutcome> run_trials(const model::Vehicle& vehicle,
                                     const control::AnyController& controller,
                                     const std::vector<TrialInitial>& initial,
                                     const control::GeometricGains& basin_gains,
                                     const MonteCarloOptions& options);

// Trial i's initial condition: sample_initial_conditions(options)[i], drawn alone (a shard
// of a study draws only its own trials).
TrialInitial sample_initial_condition(const MonteCarloOptions& options, long i);

// The trials flown by the geometric controller on the batched simulator (sim/batch.hpp):
// the same outcomes as run_trials with that controller behind a control::AnyController,
// several times faster. `controller` must have been built for `vehicle`.
std::vector<TrialOutcome> run_trials(const model::Vehicle& vehicle,
                                     const control::GeometricController& controller,
                                     const std::vector<TrialInitial>& initial,
                                     const control::GeometricGains& basin_gains,
                                     const MonteCarloOptions& options);

// A parameter or gain sweep on the batched simulator: trial j flies
// vehicles[trial_vehicle[j]] (its own parameters, gains and options) from initial[j]; its
// margins use that vehicle's gains.
std::vector<TrialOutcome> run_trials(const std::vector<BatchVehicle>& vehicles,
                                     const std::vector<int>& trial_vehicle,
                                     const std::vector<TrialInitial>& initial,
                                     const MonteCarloOptions& options);

// Converged fraction per bin of a quantity (angle or |w(0)|), bins of equal width on
// [0, upper].
struct BinnedFraction {
  double lower = 0.0, upper = 0.0;
  long trials = 0, converged = 0;
  double fraction() const {
    return trials ? static_cast<double>(converged) / static_cast<double>(trials) : 0.0;
  }
};
std::vector<BinnedFraction> fraction_by_angle(const std::vector<TrialOutcome>& outcomes, int bins);
std::vector<BinnedFraction> fraction_by_rate(const std::vector<TrialOutcome>& outcomes, int bins,
                                             double max_rate);

// The |w(0)| at which the converged fraction, in `bins` equal bins on [0, max_rate], first
// falls below `fraction`, interpolated linearly between bin centres; half the first bin's
// width if the first bin is already below; max_rate if no bin is. rad/s.
double rate_at_fraction(const std::vector<TrialOutcome>& outcomes, int bins, double max_rate,
                        double fraction);

struct BasinCounts {
  long trials = 0, converged = 0, diverged = 0;
  long tracking_guaranteed = 0, attitude_guaranteed = 0;
  // Counter-examples: guaranteed by the inequality but not converged.
  long tracking_counterexamples = 0, attitude_counterexamples = 0;
  long energy_tracking_guaranteed = 0, energy_tracking_counterexamples = 0;
  // The smallest initial attitude error (rad) of a trial that did not converge; pi if none.
  double smallest_failed_angle = 0.0;
};
BasinCounts count(const std::vector<TrialOutcome>& outcomes);

// Basin margins as simulator log columns (Agent::diagnostic_names / Agent::diagnostics), so a
// log shows from when on recovery is guaranteed. At each log sample it evaluates the
// geometric controller on reference(t) for R_des and e_w, then basin_margins. Columns:
// psi, e_omega_squared, tracking_rate_margin, tracking_guaranteed (0/1),
// attitude_rate_margin, attitude_guaranteed (0/1), tracking_energy_margin.
std::vector<std::string> basin_diagnostic_names();
DiagnosticsFn basin_diagnostics(const control::GeometricController& controller,
                                ReferenceSource reference);

}  // namespace flatflight::sim

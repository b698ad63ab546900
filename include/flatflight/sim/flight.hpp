#pragma once
// Flying a trajectory, the last stage of the main job (plan -> check -> fly; flatflight.hpp):
// the trajectory is checked against the vehicle's limits through the flatness map
// (flatness::check_feasibility), then flown in the simulator, its flatness reference (with
// the body-rate and rotor-rate feed-forward) tracked by the geometric or the hover
// controller, then held at the final point for `settle` seconds.
//
// FlightSettings is the one definition of a flight's settings and their defaults; the CLI
// (`flatflight fly`), the library and the Python module all start from it.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/control/controller.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::sim {

enum class ControllerKind { kGeometric, kHover };
// "geometric", "hover".
const char* to_string(ControllerKind kind);
// The inverse of to_string; InputError(field, "expected geometric or hover, got '...'").
ControllerKind controller_kind_from_name(std::string_view name,
                                         const std::string& field = "controller");

// What a flight must meet to count as flown (exit 0 of `flatflight fly` and of a scenario).
// Windows: the trajectory window is 0 <= t <= T (T the trajectory's duration), where the
// vehicle tracks the moving reference; the run is 0 <= t <= T + settle. Every figure is taken
// over the logged samples of its window.
struct FlightCriteria {
  double max_rms_position_error = 0.25;   // m, RMS over the trajectory window
  double max_position_error = 0.5;        // m, maximum over the trajectory window
  double max_final_position_error = 0.1;  // m, at the last sample of the run (t = T + settle)
  double max_tilt = 1.5707963267948966;   // rad, angle of b3 from e3 over the run (pi/2: b3
                                          // never points below the horizon)
  // Fraction of the run's samples with a rotor's setpoint at its minimum or maximum speed.
  double max_saturated_fraction = 0.25;
  // The run must not stop early (a non-finite state, or beyond the simulator's bounds).
  bool require_not_diverged = true;
};
// InputError naming the bound ("max_tilt", ...) for a negative or non-finite one.
void validate(const FlightCriteria& criteria);

struct FlightSettings {
  ControllerKind controller = ControllerKind::kGeometric;
  control::GeometricGains geometric_gains;
  control::GeometricOptions geometric_options;  // feed_forward on by default
  control::HoverGains hover_gains;
  bool motor_lag_compensation = false;        // w_cmd = w_des + tau dw_des/dt (control/motor_lag)
  double control_rate = kDefaultControlRate;  // Hz
  double physics_dt = kDefaultPhysicsDt;      // s
  double log_rate = kDefaultLogRate;          // Hz
  double settle = 1.0;  // s flown after the trajectory ends, holding its end point
  // Default: at rest at the trajectory's start, level, headed along its initial yaw, rotors
  // at hover speed.
  std::optional<model::State> initial;
  flatness::FeasibilityOptions feasibility;
  FlightCriteria criteria;
  ProgressFn progress;  // physics steps of the run (Options::progress); empty: not called
};

// The ranges FlightSettings' numbers must lie in (docs/cli.md lists them with the options).
inline constexpr double kMinControlRate = 1e-3, kMaxControlRate = 1e5;  // Hz
inline constexpr double kMinPhysicsDt = 1e-7, kMaxPhysicsDt = 1.0;      // s
inline constexpr double kMaxLogRate = 1e5;                              // Hz, and > 0
inline constexpr double kMaxSettle = 1e5;                               // s
// Work and memory caps, checked before a flight starts: physics steps of the whole run and
// logged samples (each about 0.5 KB in memory and in log.csv).
inline constexpr double kMaxPhysicsSteps = 2e8;
inline constexpr double kMaxLogSamples = 2e7;

// InputError naming the setting ("control_rate", "physics_dt", "log_rate", "settle") for a
// value that is not finite or outside its range above. fly() calls it.
void validate(const FlightSettings& settings);

// The work a flight of `trajectory_duration` seconds asks for, computed in long double so that
// no product overflows: physics steps of the run (trajectory + settle) and logged samples.
struct FlightWork {
  long double physics_steps = 0;
  long double log_samples = 0;
};
FlightWork estimate_work(double trajectory_duration, const FlightSettings& settings);
// InputError("physics_dt", "... physics steps ... exceeds the cap ...") or ("log_rate", ...)
// beyond kMaxPhysicsSteps / kMaxLogSamples; also for a log rate that leaves the trajectory
// window without a sample (a figure is never computed from zero samples). fly() calls it.
void check_work(double trajectory_duration, const FlightSettings& settings);

// How far the vehicle's initial state is from the trajectory's start (t = 0): a trajectory
// that starts moving while the vehicle starts at rest is flown from a jump in the reference.
struct StartMismatch {
  double position = 0.0;  // m, |p(0) - p_ref(0)|
  double velocity = 0.0;  // m/s, |v(0) - v_ref(0)|
  // Acceptable below these (a printed start point, an integrator's rounding).
  static constexpr double kPositionTolerance = 0.05, kVelocityTolerance = 0.1;
  bool acceptable() const {
    return position <= kPositionTolerance && velocity <= kVelocityTolerance;
  }
  std::string describe() const;  // "the vehicle starts 0 m and 10 m/s from the trajectory's start"
};
// The vehicle's initial state fly() uses: settings.initial, or at rest at the trajectory's
// start, level, headed along its initial yaw, rotors at hover speed.
model::State initial_state(const model::Vehicle& vehicle,
                           const trajectory::PiecewisePolynomial& trajectory,
                           const FlightSettings& settings);
StartMismatch start_mismatch(const model::Vehicle& vehicle,
                             const trajectory::PiecewisePolynomial& trajectory,
                             const FlightSettings& settings);

struct CriterionResult {
  std::string name;    // "rms_position_error", "max_position_error", "final_position_error",
                       // "max_tilt", "saturated_fraction", "diverged"
  std::string window;  // "trajectory", "run", "end"
  double value = 0.0;  // measured (for "diverged": 1 if it did, 0 if not)
  double bound = 0.0;  // value <= bound passes
  std::string unit;    // "m", "rad", "", ...
  bool pass = false;
};

// The controller the settings choose: geometric or hover, wrapped in
// control::MotorLagCompensated when motor_lag_compensation is set.
control::AnyController make_controller(const model::Vehicle& vehicle,
                                       const FlightSettings& settings);

// What a flight measured. Pass criteria (final and maximum position error, tilt, rotor
// saturation, divergence) are to be evaluated from these numbers, not from the log.
struct FlightMetrics {
  double duration = 0.0;          // s, of the trajectory (the run lasts + settle)
  double max_speed = 0.0;         // m/s, of the trajectory (exact maximum)
  double max_acceleration = 0.0;  // m/s^2, of the trajectory (exact maximum)
  // Over the trajectory window (the logged samples with t <= duration): RMS and maximum.
  double rms_position_error = 0.0;       // m
  double max_position_error = 0.0;       // m
  double max_position_error_time = 0.0;  // s
  double final_position_error = 0.0;     // m, last logged sample (t = duration + settle)
  // Over the run (every logged sample).
  double max_tilt = 0.0;            // rad, angle of b3 from e3
  double saturated_fraction = 0.0;  // of samples with a rotor setpoint at a speed limit
  std::size_t trajectory_samples = 0, run_samples = 0;
};

struct FlightResult {
  std::string vehicle;                         // the vehicle's name
  FlightSettings settings;                     // as flown
  trajectory::PiecewisePolynomial trajectory;  // the reference, as given
  flatness::FeasibilityReport feasibility;     // of the trajectory against the vehicle
  // logs[0] has the diagnostics x_ref, y_ref, z_ref, yaw_ref, position_error (m) and
  // attitude_error (rad, to the reference's own attitude).
  Result simulation;
  FlightMetrics metrics;
  StartMismatch start;                    // of the initial state to the trajectory's start
  std::vector<CriterionResult> criteria;  // evaluated against FlightSettings' criteria

  bool passed() const;  // every criterion passed

  const Log& log() const { return simulation.logs[0]; }
  bool diverged() const { return simulation.diverged; }
};

// InputError("trajectory", ...) for a trajectory of dimension other than 3 or 4, or one whose
// position or speed (exact maxima) is beyond the simulator's divergence bounds
// (Options::max_position, max_speed) or not finite. fly() calls it.
void check_flyable(const trajectory::PiecewisePolynomial& trajectory);

// Evaluates the criteria from the metrics and the simulation's outcome.
std::vector<CriterionResult> evaluate(const FlightCriteria& criteria, const FlightMetrics& metrics,
                                      bool diverged);

// Throws InputError for bad settings or criteria, work beyond the caps, or a trajectory of
// dimension other than 3 or 4 (or one that is empty). An infeasible trajectory is flown anyway (the
// log shows what the limits did); divergence is reported in simulation.diverged / message, not
// thrown.
FlightResult fly(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& trajectory,
                 const FlightSettings& settings = {});

}  // namespace flatflight::sim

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
};

// InputError naming the setting ("control_rate", "physics_dt", "log_rate", "settle") for a
// value that is not finite or out of range. fly() calls it.
void validate(const FlightSettings& settings);

// The controller the settings choose: geometric or hover, wrapped in
// control::MotorLagCompensated when motor_lag_compensation is set.
control::AnyController make_controller(const model::Vehicle& vehicle,
                                       const FlightSettings& settings);

// What a flight measured. Pass criteria (final and maximum position error, tilt, rotor
// saturation, divergence) are to be evaluated from these numbers, not from the log.
struct FlightMetrics {
  double duration = 0.0;                 // s, of the trajectory (the run lasts + settle)
  double max_speed = 0.0;                // m/s, of the trajectory (exact maximum)
  double max_acceleration = 0.0;         // m/s^2, of the trajectory (exact maximum)
  double rms_position_error = 0.0;       // m, over the logged samples with t <= duration
  double max_position_error = 0.0;       // m, over all logged samples
  double max_position_error_time = 0.0;  // s
  double final_position_error = 0.0;     // m, last logged sample
  double max_tilt = 0.0;                 // rad, angle of b3 from e3 over the logged samples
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

  const Log& log() const { return simulation.logs[0]; }
  bool diverged() const { return simulation.diverged; }
};

// Throws InputError for bad settings or a trajectory of dimension other than 3 or 4 (or one
// that is empty). An infeasible trajectory is flown anyway (the log shows what the limits
// did); divergence is reported in simulation.diverged / message, not thrown.
FlightResult fly(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& trajectory,
                 const FlightSettings& settings = {});

}  // namespace flatflight::sim

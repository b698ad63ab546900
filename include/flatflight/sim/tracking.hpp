#pragma once
// Fly a trajectory in the simulator: the flatness reference (with its body-rate and
// rotor-rate feed-forward) tracked by the geometric or the hover controller, then held at
// the final point. The seed's experiments and `flatflight fly` are built on it.
#include <optional>

#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::sim {

enum class TrackingController { kGeometric, kHover };

struct TrackingOptions {
  TrackingController controller = TrackingController::kGeometric;
  control::GeometricGains geometric_gains;
  control::GeometricOptions geometric_options;  // feed_forward on by default
  control::HoverGains hover_gains;
  bool motor_lag_compensation = false;  // w_cmd = w_des + tau dw_des/dt (control/motor_lag)
  double control_rate = 500.0;          // Hz
  double physics_dt = 5e-4;             // s
  double log_rate = 100.0;              // Hz
  double settle = 1.0;                  // s flown after the trajectory ends, holding its end
  // Default: at rest at the trajectory's start, level, headed along its initial yaw, rotors
  // at hover speed.
  std::optional<model::State> initial;
};

struct TrackingResult {
  Result simulation;  // logs[0] has diagnostics x_ref, y_ref, z_ref, yaw_ref,
                      // position_error (m) and attitude_error (rad, to the reference's R_des)
  double rms_position_error = 0.0;  // m, over the logged samples with t <= duration
  double max_position_error = 0.0;  // m, over all samples
  double max_position_error_time = 0.0;
  double final_position_error = 0.0;  // m, last sample
  double max_tilt = 0.0;              // rad, angle of b3 from e3
};

// Throws InputError for bad options (as simulate) or a trajectory of dimension other than 3 or
// 4. Divergence is reported in simulation.diverged / message.
TrackingResult track_trajectory(const model::Vehicle& vehicle,
                                const trajectory::PiecewisePolynomial& trajectory,
                                const TrackingOptions& options = {});

}  // namespace flatflight::sim

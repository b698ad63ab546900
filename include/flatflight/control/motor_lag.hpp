#pragma once
// Motor-lag compensation. With a first-order lag w' = (w_cmd - w) / tau, commanding
//   w_cmd = w_des + tau w'_des
// makes w = w_des an exact solution (w' = w'_des), so the rotors follow the desired speeds
// instead of trailing them by tau. w_des are the rotor speeds of the controller's wrench
// (through the saturating mixer), w'_des the rate of the desired rotor speeds that the
// reference carries (Reference::rotor_speed_rates, from the flatness map).
#include <utility>

#include "flatflight/control/controller.hpp"
#include "flatflight/control/reference.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::control {

// A kRotorSpeeds command. Without reference rates (has_rotor_rates false) it returns the
// uncompensated speeds of `command`. Speeds are clamped later by rotor_speed_setpoints.
model::Command compensate_motor_lag(const model::Vehicle& vehicle, const model::Command& command,
                                    const Reference& reference);

// The feed-forward rotor speeds of a reference (no feedback): u1 = m |a + g e3|,
// u2 = J w' + w x J w with w, w' from feed_forward_rates (geometric.hpp), through the exact inverse
// allocation, negative forces giving speed 0. Differentiate it in time for w'_des when no
// flatness map is at hand.
model::RotorVector feedforward_rotor_speeds(const model::Vehicle& vehicle,
                                            const Reference& reference);

// Wraps a controller: its command, compensated with the reference's rotor-speed rates. Holds
// its own copy of the vehicle and of the controller, so it is a Controller that owns all it
// uses.
template <Controller C>
class MotorLagCompensated {
 public:
  MotorLagCompensated(model::Vehicle vehicle, C controller)
      : vehicle_(std::move(vehicle)), controller_(std::move(controller)) {}
  model::Command compute(const model::State& state, const Reference& reference) const {
    return compensate_motor_lag(vehicle_, controller_.compute(state, reference), reference);
  }
  const C& controller() const { return controller_; }

 private:
  model::Vehicle vehicle_;
  C controller_;
};

}  // namespace flatflight::control

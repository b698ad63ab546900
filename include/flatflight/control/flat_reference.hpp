#pragma once
// The bridge from the flatness map to what a controller tracks: a Reference with the
// feed-forward body rates, angular accelerations and rotor-speed rates of the trajectory.
#include "flatflight/control/reference.hpp"
#include "flatflight/flatness/flatness_map.hpp"

namespace flatflight::control {

// Everything the flatness map knows at one instant, as a Reference (has_body_rates and
// has_rotor_rates set; rotor rates need the trajectory's crackle and yaw jerk).
Reference reference_from_flat_state(const flatness::FlatState& state);

// The Reference of a trajectory at time t: sample, forward map, bridge. At a singular point
// of the map the flat outputs alone are returned (has_body_rates false), so the controller
// falls back to its own handling of that point.
Reference reference_at(const trajectory::PiecewisePolynomial& trajectory, double t,
                       const model::Vehicle& vehicle);

}  // namespace flatflight::control

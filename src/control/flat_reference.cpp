#include "flatflight/control/flat_reference.hpp"

#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::control {

Reference reference_from_flat_state(const flatness::FlatState& s) {
  Reference r = Reference::from_flat(s.flat);
  r.has_body_rates = true;
  r.omega_des = s.omega_B;
  r.omega_dot_des = s.omega_dot_B;
  r.has_rotor_rates = !s.negative_rotor_force;
  r.rotor_speeds = s.rotor_speeds;
  r.rotor_speed_rates = s.rotor_speed_rates;
  return r;
}

Reference reference_at(const trajectory::PiecewisePolynomial& trajectory, double t,
                       const model::Vehicle& vehicle) {
  const flatness::FlatOutput f = flatness::sample_flat_output(trajectory, t);
  flatness::FlatState s;
  if (flatness::flat_state(f, vehicle, s) != flatness::Singularity::kNone) {
    return Reference::from_flat(f);
  }
  return reference_from_flat_state(s);
}

}  // namespace flatflight::control

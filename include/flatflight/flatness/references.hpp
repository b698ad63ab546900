#pragma once
// Built-in reference trajectories with analytic derivatives of every order, for the CLI, the
// tests and the benchmarks. Each axis (x, y, z, yaw) is offset + sum_k A_k sin(w_k t + phi_k):
//   circle:    radius 1 m at 1 m height, period 4 s, yaw turning with the heading (w t)
//   figure8:   x = 1.5 sin(w t), y = 0.75 sin(2 w t), period 6 s, yaw = 0.5 sin(w t)
//   lissajous: x = 1.2 sin(3 w t), y = 1.2 sin(2 w t + pi/2), z = 1 + 0.3 sin(w t),
//              period 10 s, yaw = 0.8 sin(w t)
// The circle's yaw grows without bound (w t); its derivatives are constant.
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::flatness {

struct SinusoidTerm {
  double amplitude = 0.0, frequency = 0.0, phase = 0.0;  // A, w (rad/s), phi
};

struct SinusoidalReference {
  std::string name;
  double period = 0.0;    // s: the default duration
  double offset[4] = {};  // x, y, z, yaw at their mean
  double yaw_rate = 0.0;  // rad/s, a linear yaw term (the circle)
  std::vector<SinusoidTerm> terms[4];

  FlatOutput at(double t) const;
  // |crackle_d| and |psi'''| bounds: sum_k |A_k| w_k^5 (and w_k^3).
  DerivativeBounds bounds() const;
};

std::vector<std::string> builtin_reference_names();  // "circle", "figure8", "lissajous"
// Throws InputError("reference", ...) listing the names for an unknown one.
SinusoidalReference builtin_reference(std::string_view name);

}  // namespace flatflight::flatness

#pragma once
// A smooth test trajectory with analytic derivatives of every order: each of x, y, z, psi is
// offset + sum_k A_k sin(w_k t + phi_k), drawn at random.
#include <cmath>
#include <random>

#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::flatness::testing {

struct SinusoidTrajectory {
  static constexpr int kTerms = 3;
  double offset[4] = {};
  double amplitude[4][kTerms] = {};
  double frequency[4][kTerms] = {};
  double phase[4][kTerms] = {};

  // d^n/dt^n of axis d at t.
  double derivative(int d, int n, double t) const {
    double sum = n == 0 ? offset[d] : 0.0;
    for (int k = 0; k < kTerms; ++k) {
      const double w = frequency[d][k];
      // d^n sin(w t + phi) = w^n sin(w t + phi + n pi / 2).
      sum +=
          amplitude[d][k] * std::pow(w, n) * std::sin(w * t + phase[d][k] + n * 1.5707963267948966);
    }
    return sum;
  }

  FlatOutput at(double t) const {
    // d^n sin(theta) = sin(theta + n pi / 2): sin, cos, -sin, -cos, ...
    double d[4][6] = {};
    for (int axis = 0; axis < 4; ++axis) {
      d[axis][0] = offset[axis];
      for (int k = 0; k < kTerms; ++k) {
        const double w = frequency[axis][k], theta = w * t + phase[axis][k];
        const double sn = std::sin(theta), cs = std::cos(theta);
        const double cycle[4] = {sn, cs, -sn, -cs};
        double scale = amplitude[axis][k];
        for (int n = 0; n < 6; ++n, scale *= w) d[axis][n] += scale * cycle[n % 4];
      }
    }
    FlatOutput f;
    f.time = t;
    Vector3d* const v[6] = {&f.position, &f.velocity, &f.acceleration,
                            &f.jerk,     &f.snap,     &f.crackle};
    for (int n = 0; n < 6; ++n) *v[n] = Vector3d(d[0][n], d[1][n], d[2][n]);
    f.yaw = d[3][0];
    f.yaw_rate = d[3][1];
    f.yaw_acceleration = d[3][2];
    f.yaw_jerk = d[3][3];
    return f;
  }

  // Position amplitudes up to `position_amplitude` m at up to `max_frequency` rad/s, yaw
  // swinging by up to `yaw_amplitude` rad.
  static SinusoidTrajectory random(std::mt19937_64& gen, double position_amplitude = 0.5,
                                   double max_frequency = 3.0, double yaw_amplitude = 2.0) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
    SinusoidTrajectory s;
    for (int d = 0; d < 4; ++d) {
      s.offset[d] = u(gen);
      for (int k = 0; k < kTerms; ++k) {
        s.amplitude[d][k] = (d < 3 ? position_amplitude : yaw_amplitude) * u(gen) / kTerms;
        s.frequency[d][k] = 0.3 + (max_frequency - 0.3) * pos(gen);
        s.phase[d][k] = 3.14159 * u(gen);
      }
    }
    return s;
  }
};

// Eighth-order central difference of f at t with step h: error O(h^8 f^(9)) + O(eps |f| / h).
template <class F>
auto central_difference(const F& f, double t, double h) {
  static constexpr double c[4] = {4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0};
  auto sum = (c[0] * (f(t + h) - f(t - h))).eval();
  for (int k = 1; k < 4; ++k) sum += c[k] * (f(t + (k + 1) * h) - f(t - (k + 1) * h));
  return (sum / h).eval();
}

}  // namespace flatflight::flatness::testing

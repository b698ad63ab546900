#pragma once
// Test helpers: a closed loop on model::Integrator (controller at 500 Hz with a zero-order
// hold, physics at 2 kHz) and analytic reference trajectories.
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "flatflight/control/reference.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"

namespace flatflight::control::testing {

using ReferenceAt = std::function<Reference(double t)>;

// The reference's own attitude and rates (flatness::attitude_from_flat); it must be regular.
inline flatness::FlatAttitude attitude_of(const Reference& r, double gravity) {
  flatness::FlatAttitude a;
  if (flatness::attitude_from_flat(r.flat, gravity, a) != flatness::Singularity::kNone) {
    throw std::runtime_error("singular reference");
  }
  return a;
}
using Law = std::function<model::Command(double t, const model::State&, const Reference&)>;

struct Sample {
  double t;
  model::State state;
  Reference reference;
};

inline std::vector<Sample> fly(const model::Vehicle& vehicle, model::State s,
                               const ReferenceAt& reference, const Law& law, double duration,
                               double control_rate = 500.0, double physics_dt = 5e-4) {
  const model::Integrator integrator(vehicle, physics_dt);
  const long substeps = std::lround(1.0 / (control_rate * physics_dt));
  const long steps = std::lround(duration * control_rate);
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(steps + 1));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / control_rate;
    const Reference r = reference(t);
    out.push_back({t, s, r});
    if (k == steps || !s.position.allFinite() || s.position.norm() > 1e3) break;
    model::RotorSpeedCommand c{model::rotor_speed_setpoints(vehicle, law(t, s, r))};
    for (long j = 0; j < substeps; ++j) s = integrator.step(s, c);
  }
  return out;
}

// A horizontal circle of radius `radius` at height 0 about the origin, speed `speed`,
// yaw 0: position, velocity, acceleration, jerk and snap exactly.
inline Reference circle(double t, double radius, double speed) {
  const double w = speed / radius;
  const double c = std::cos(w * t), s = std::sin(w * t);
  Reference r;
  r.flat.position = radius * Eigen::Vector3d(c, s, 0.0);
  r.flat.velocity = radius * w * Eigen::Vector3d(-s, c, 0.0);
  r.flat.acceleration = -radius * w * w * Eigen::Vector3d(c, s, 0.0);
  r.flat.jerk = radius * w * w * w * Eigen::Vector3d(s, -c, 0.0);
  r.flat.snap = radius * w * w * w * w * Eigen::Vector3d(c, s, 0.0);
  return r;
}

// A 3D Lissajous-like curve with a yaw profile: every derivative non-zero, for rate checks.
inline Reference wobble(double t) {
  Reference r;
  const double a = 1.3, b = 0.9, c = 2.1;
  r.flat.position = Eigen::Vector3d(std::sin(a * t), 0.5 * std::cos(b * t), 0.3 * std::sin(c * t));
  r.flat.velocity =
      Eigen::Vector3d(a * std::cos(a * t), -0.5 * b * std::sin(b * t), 0.3 * c * std::cos(c * t));
  r.flat.acceleration = Eigen::Vector3d(-a * a * std::sin(a * t), -0.5 * b * b * std::cos(b * t),
                                        -0.3 * c * c * std::sin(c * t));
  r.flat.jerk = Eigen::Vector3d(-a * a * a * std::cos(a * t), 0.5 * b * b * b * std::sin(b * t),
                                -0.3 * c * c * c * std::cos(c * t));
  r.flat.snap =
      Eigen::Vector3d(a * a * a * a * std::sin(a * t), 0.5 * b * b * b * b * std::cos(b * t),
                      0.3 * c * c * c * c * std::sin(c * t));
  const double k = 0.7;
  r.flat.yaw = 0.4 * std::sin(k * t) + 0.2;
  r.flat.yaw_rate = 0.4 * k * std::cos(k * t);
  r.flat.yaw_acceleration = -0.4 * k * k * std::sin(k * t);
  return r;
}

inline double rms_position_error(const std::vector<Sample>& samples, double from) {
  double sum = 0.0;
  long n = 0;
  for (const Sample& s : samples) {
    if (s.t < from) continue;
    sum += (s.state.position - s.reference.flat.position).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace flatflight::control::testing

#pragma once
// Random vehicles, controllers, states and references for the batch tests: every member of
// a test batch differs from the others in parameters, gains and options.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/batch.hpp"

namespace flatflight::testing {

inline double uniform(std::mt19937_64& gen, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(gen);
}

// A preset, scaled, with its mass, inertia (made non-diagonal), rotor positions and
// coefficients, motor lag and drag perturbed, and gains and options drawn at random.
inline sim::BatchVehicle random_batch_vehicle(std::mt19937_64& gen) {
  const std::vector<std::string> names = model::preset_names();
  const std::string name =
      names[std::uniform_int_distribution<std::size_t>(0, names.size() - 1)(gen)];
  model::VehicleParams p =
      model::scale_geometrically(model::preset_params(name), uniform(gen, 0.6, 1.6));
  p.mass *= uniform(gen, 0.8, 1.2);
  const Eigen::Matrix3d Q = math::random_rotation(gen);
  const Eigen::Vector3d principal = p.inertia.diagonal().cwiseProduct(
      Eigen::Vector3d(uniform(gen, 0.9, 1.1), uniform(gen, 0.9, 1.1), uniform(gen, 0.95, 1.0)));
  // A small rotation of the principal axes: a non-diagonal, exactly symmetric J.
  const Eigen::Matrix3d tilt = math::exp_so3(0.2 * Q.col(0));
  Eigen::Matrix3d J = tilt * principal.asDiagonal() * tilt.transpose();
  p.inertia = 0.5 * (J + J.transpose());
  const bool lag = uniform(gen, 0.0, 1.0) < 0.7;
  for (model::Rotor& r : p.rotors) {
    r.position_B *= uniform(gen, 0.9, 1.1);
    r.thrust_coefficient *= uniform(gen, 0.9, 1.1);
    r.moment_coefficient *= uniform(gen, 0.9, 1.1);
    r.motor_time_constant = lag ? uniform(gen, 0.005, 0.08) : 0.0;
    r.min_speed = uniform(gen, 0.0, 0.2) * r.max_speed;
  }
  if (uniform(gen, 0.0, 1.0) < 0.4) {
    p.linear_drag =
        Eigen::Vector3d(uniform(gen, 0.0, 0.05), uniform(gen, 0.0, 0.05), uniform(gen, 0.0, 0.1)) *
        p.mass;
    p.quadratic_drag =
        Eigen::Vector3d(uniform(gen, 0.0, 0.02), uniform(gen, 0.0, 0.02), uniform(gen, 0.0, 0.04)) *
        p.mass;
  }
  sim::BatchVehicle b{model::Vehicle(p), {}, {}};
  const auto scale = [&](Eigen::Vector3d& g) {
    g = g.cwiseProduct(
        Eigen::Vector3d(uniform(gen, 0.5, 1.5), uniform(gen, 0.5, 1.5), uniform(gen, 0.5, 1.5)));
  };
  scale(b.gains.position);
  scale(b.gains.velocity);
  scale(b.gains.attitude);
  scale(b.gains.rate);
  if (uniform(gen, 0.0, 1.0) < 0.3) {
    // Unscaled gains in N m: the J-scaled numbers times a typical inertia.
    b.gains.scaling = control::AttitudeGainScaling::kUnscaled;
    b.gains.attitude *= p.inertia(0, 0);
    b.gains.rate *= p.inertia(0, 0);
  }
  b.options.feed_forward = uniform(gen, 0.0, 1.0) < 0.7;
  b.options.attitude_priority = uniform(gen, 0.0, 1.0) < 0.7;
  b.options.min_thrust_ratio = uniform(gen, 0.0, 1.0) < 0.3 ? uniform(gen, 0.0, 0.4) : 0.0;
  return b;
}

// A state anywhere near the origin: any attitude, body rates up to `max_rate`, rotors
// anywhere in their range.
inline model::State random_state(std::mt19937_64& gen, const model::Vehicle& v, double max_rate) {
  model::State s = model::hover_state(v);
  s.position = Eigen::Vector3d(uniform(gen, -1, 1), uniform(gen, -1, 1), uniform(gen, -1, 1));
  s.velocity = Eigen::Vector3d(uniform(gen, -2, 2), uniform(gen, -2, 2), uniform(gen, -2, 2));
  s.R_WB = math::random_rotation(gen);
  s.omega_B = max_rate * uniform(gen, 0.0, 1.0) * math::random_rotation(gen).col(0);
  for (int r = 0; r < v.rotor_count(); ++r) {
    s.rotor_speeds[r] = uniform(gen, v.rotor(r).min_speed, v.rotor(r).max_speed);
  }
  return s;
}

// A reference with every flat output set; with body rates given or not.
inline control::Reference random_reference(std::mt19937_64& gen) {
  control::Reference r;
  const auto vec = [&](double a) {
    return Eigen::Vector3d(uniform(gen, -a, a), uniform(gen, -a, a), uniform(gen, -a, a));
  };
  r.flat.position = vec(1.0);
  r.flat.velocity = vec(2.0);
  r.flat.acceleration = vec(3.0);
  r.flat.jerk = vec(5.0);
  r.flat.snap = vec(20.0);
  r.flat.yaw = uniform(gen, -std::numbers::pi, std::numbers::pi);
  r.flat.yaw_rate = uniform(gen, -1.0, 1.0);
  r.flat.yaw_acceleration = uniform(gen, -2.0, 2.0);
  if (uniform(gen, 0.0, 1.0) < 0.3) {
    r.has_body_rates = true;
    r.omega_des = vec(2.0);
    r.omega_dot_des = vec(10.0);
  }
  return r;
}

}  // namespace flatflight::testing

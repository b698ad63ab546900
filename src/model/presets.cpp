#include "flatflight/model/presets.hpp"

#include <cmath>
#include <numbers>

#include "flatflight/error.hpp"

namespace flatflight::model {

std::vector<Rotor> plus_rotors(const PlusLayout& l) {
  const double L = l.arm_length;
  const Vector3d positions[4] = {{L, 0, 0}, {0, L, 0}, {-L, 0, 0}, {0, -L, 0}};
  const int spins[4] = {1, -1, 1, -1};
  std::vector<Rotor> rotors(4);
  for (int i = 0; i < 4; ++i) {
    Rotor& r = rotors[static_cast<std::size_t>(i)];
    r.position_B = positions[i];
    r.spin = spins[i];
    r.thrust_coefficient = l.thrust_coefficient;
    r.moment_coefficient = l.gamma * l.thrust_coefficient;
    r.min_speed = l.min_speed;
    r.max_speed = l.max_speed;
    r.motor_time_constant = l.motor_time_constant;
  }
  return rotors;
}

std::vector<Rotor> x_rotors(double arm_length, double kF, double kM, double min_speed,
                            double max_speed, double tau) {
  const double d = arm_length * std::numbers::sqrt2 / 2.0;
  const Vector3d positions[4] = {{d, d, 0}, {d, -d, 0}, {-d, -d, 0}, {-d, d, 0}};
  const int spins[4] = {1, -1, 1, -1};
  std::vector<Rotor> rotors(4);
  for (int i = 0; i < 4; ++i) {
    Rotor& r = rotors[static_cast<std::size_t>(i)];
    r.position_B = positions[i];
    r.spin = spins[i];
    r.thrust_coefficient = kF;
    r.moment_coefficient = kM;
    r.min_speed = min_speed;
    r.max_speed = max_speed;
    r.motor_time_constant = tau;
  }
  return rotors;
}

VehicleParams scale_geometrically(const VehicleParams& p, double s) {
  if (!(s > 0.0) || !std::isfinite(s)) throw InputError("scale", "must be positive and finite");
  VehicleParams q = p;
  q.mass *= s * s * s;
  q.inertia *= std::pow(s, 5);
  for (Rotor& r : q.rotors) {
    r.position_B *= s;
    r.thrust_coefficient *= std::pow(s, 4);
    r.moment_coefficient *= std::pow(s, 5);
    r.min_speed /= std::sqrt(s);
    r.max_speed /= std::sqrt(s);
    r.motor_time_constant *= std::sqrt(s);
  }
  q.linear_drag *= s * s;
  q.quadratic_drag *= s * s;
  q.radius *= s;
  q.tip_to_tip *= s;
  q.body_height *= s;
  q.rotor_radius *= s;
  if (q.limits.max_speed < 1e299) q.limits.max_speed *= std::sqrt(s);
  return q;
}

namespace {

// Crazyflie 2: rotorpy's crazyflie parameters (mass, arm 0.043 m on an X, kF 2.3e-8,
// kM 7.8e-10, 0-2500 rad/s, tau 0.072 s), with the inertia diag(1.657e-5, 1.666e-5,
// 2.926e-5) kg m^2 identified for the Crazyflie (Landry 2015, MIT thesis; Foerster 2015,
// ETH) and used by the firmware's Lee controller. rotorpy's diag(1.43e-5, 1.43e-5, 2.89e-5)
// violates Izz <= Ixx + Iyy and is rejected by validate().
VehicleParams crazyflie() {
  VehicleParams p;
  p.name = "crazyflie";
  p.mass = 0.03;
  p.inertia = Eigen::Vector3d(1.657e-5, 1.666e-5, 2.926e-5).asDiagonal();
  p.rotors = x_rotors(0.043, 2.3e-8, 7.8e-10, 0.0, 2500.0, 0.072);
  p.tip_to_tip = 2.0 * 0.043 + 0.046;  // arm span plus one 46 mm propeller
  p.radius = 0.5 * p.tip_to_tip;
  p.rotor_radius = 0.023;
  p.body_height = 0.029;  // Bitcraze's Crazyflie 2.1 datasheet: 92 x 92 x 29 mm
  return p;
}

// AscTec Hummingbird as in the GRASP testbed (Michael, Mellinger, Lindsey, Kumar, IEEE RAM
// 2010) and [MK11, MMK12]: m = 0.5 kg, L = 0.17 m plus layout, Ixx = Iyy = 2.32e-3,
// Izz = 4.00e-3 kg m^2, kF = 6.11e-8 N/rpm^2 = 5.572e-6 N/(rad/s)^2, kM = 1.5e-9 N m/rpm^2 =
// 1.368e-7 N m/(rad/s)^2, motor gain 20 1/s (tau = 0.05 s), 1200-7800 rpm.
VehicleParams hummingbird() {
  VehicleParams p;
  p.name = "hummingbird";
  p.mass = 0.5;
  p.inertia = Eigen::Vector3d(2.32e-3, 2.32e-3, 4.00e-3).asDiagonal();
  const double rpm = 2.0 * std::numbers::pi / 60.0;
  PlusLayout l;
  l.arm_length = 0.17;
  l.thrust_coefficient = 6.11e-8 / (rpm * rpm);
  l.gamma = 1.5e-9 / 6.11e-8;
  l.min_speed = 1200.0 * rpm;
  l.max_speed = 7800.0 * rpm;
  l.motor_time_constant = 0.05;
  p.rotors = plus_rotors(l);
  p.tip_to_tip = 2.0 * 0.17 + 0.2032;  // arms plus one 8-inch propeller
  p.radius = 0.5 * p.tip_to_tip;
  p.rotor_radius = 0.1016;
  p.body_height = 0.085;  // AscTec's Hummingbird datasheet: 54 x 54 x 8.5 cm
  return p;
}

// The lecture's plus layout with the Hummingbird's mass, inertia and rotors, no motor lag and
// no lower speed limit: the idealised vehicle of the lecture's equations.
VehicleParams plus() {
  VehicleParams p = hummingbird();
  p.name = "plus";
  for (Rotor& r : p.rotors) {
    r.min_speed = 0.0;
    r.motor_time_constant = 0.0;
  }
  return p;
}

// The lecture's Pico quadrotor: 11 cm tip to tip, 20 g, 6 m/s top speed. Only those three
// figures are published; the rest follows a stated scaling model from the Crazyflie
// (length ratio s = 0.11 / 0.132): arm x s; inertia ~ m L^2, so x (0.020/0.030) s^2;
// propeller diameter x s, so kF x s^4 and kM/kF x s; motor time constant x s^(1/2)
// (Froude time); top rotor speed chosen to keep the Crazyflie's thrust-to-weight ratio.
VehicleParams pico() {
  const VehicleParams cf = crazyflie();
  const double s = 0.11 / cf.tip_to_tip;
  VehicleParams p;
  p.name = "pico";
  p.mass = 0.020;
  p.inertia = cf.inertia * (p.mass / cf.mass) * s * s;
  const Rotor& r0 = cf.rotors[0];
  const double kF = r0.thrust_coefficient * std::pow(s, 4);
  const double kM = kF * (r0.moment_coefficient / r0.thrust_coefficient) * s;
  const double cf_thrust_to_weight =
      4.0 * r0.thrust_coefficient * r0.max_speed * r0.max_speed / (cf.mass * cf.gravity);
  const double w_max = std::sqrt(cf_thrust_to_weight * p.mass * p.gravity / (4.0 * kF));
  p.rotors = x_rotors(0.043 * s, kF, kM, 0.0, w_max, r0.motor_time_constant * std::sqrt(s));
  p.tip_to_tip = 0.11;
  p.radius = 0.055;
  // Not published: the Crazyflie's propeller and height scaled by the same length ratio.
  p.rotor_radius = cf.rotor_radius * s;
  p.body_height = cf.body_height * s;
  p.limits.max_speed = 6.0;
  return p;
}

}  // namespace

std::vector<std::string> preset_names() { return {"crazyflie", "hummingbird", "plus", "pico"}; }

VehicleParams preset_params(std::string_view name) {
  if (name == "crazyflie") return crazyflie();
  if (name == "hummingbird") return hummingbird();
  if (name == "plus") return plus();
  if (name == "pico") return pico();
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("vehicle", "unknown preset '" + std::string(name) + "' (known: " + known + ")");
}

Vehicle preset(std::string_view name) { return Vehicle(preset_params(name)); }

}  // namespace flatflight::model

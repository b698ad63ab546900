// The bad-input catalogue (docs/errors.md), vehicle parameters and the simulator:
// each case checks the exact message (field first) and that it is an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../support/expect_error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/model/vehicle.hpp"
#include "flatflight/sim/simulator.hpp"

namespace flatflight::hardening {
namespace {

using flatflight::testing::input_error;
using flatflight::testing::Thrown;
using flatflight::testing::thrown_by;

using model::Vehicle;
using model::VehicleParams;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

VehicleParams crazyflie() {
  return model::preset_params("crazyflie");
}

std::string vehicle_error(const VehicleParams& p) {
  return input_error([&] { Vehicle v(p); });
}

sim::Agent hover_agent() {
  const Vehicle v = model::preset("crazyflie");
  const model::State s = model::hover_state(v);
  return sim::open_loop_agent(v, s, v.hover_rotor_speeds(), 500.0);
}

TEST(BadVehicle, NaNAndInfinityAnywhere) {
  auto p = crazyflie();
  p.mass = kNaN;
  EXPECT_EQ(vehicle_error(p), "mass: must be a finite number");
  p = crazyflie();
  p.inertia(1, 1) = kInf;
  EXPECT_EQ(vehicle_error(p), "inertia: must be a finite number");
  p = crazyflie();
  p.gravity = -kInf;
  EXPECT_EQ(vehicle_error(p), "gravity: must be a finite number");
  p = crazyflie();
  p.rotors[2].position_B.x() = kNaN;
  EXPECT_EQ(vehicle_error(p), "rotors[2].position: must be a finite number");
  p = crazyflie();
  p.rotors[3].max_speed = kInf;
  EXPECT_EQ(vehicle_error(p), "rotors[3].max_speed: must be a finite number");
  p = crazyflie();
  p.rotors[0].motor_time_constant = kNaN;
  EXPECT_EQ(vehicle_error(p), "rotors[0].motor_time_constant: must be a finite number");
  p = crazyflie();
  p.linear_drag.z() = kNaN;
  EXPECT_EQ(vehicle_error(p), "linear_drag: must be a finite number");
}

TEST(BadVehicle, ZeroOrNegativeMass) {
  auto p = crazyflie();
  p.mass = 0.0;
  EXPECT_EQ(vehicle_error(p), "mass: must be positive, got 0");
  p.mass = -0.03;
  EXPECT_EQ(vehicle_error(p), "mass: must be positive, got -0.03");
}

// Numbers in messages follow one rule (format_number, %.6g): a tiny value is never "0.000000".
TEST(BadVehicle, NumbersInMessagesKeepTheirMagnitude) {
  auto p = crazyflie();
  p.mass = -1e-300;
  EXPECT_EQ(vehicle_error(p), "mass: must be positive, got -1e-300");
  p = crazyflie();
  p.inertia = Eigen::Vector3d(1e-100, 1e-100, 3e-100).asDiagonal();
  EXPECT_EQ(vehicle_error(p),
            "inertia: principal moments violate the triangle inequality (3e-100 > 2e-100): no "
            "rigid body has this inertia");
  std::vector<sim::Agent> agents{hover_agent()};
  sim::Options o;
  o.physics_dt = 1e-300;
  EXPECT_EQ(input_error([&] { sim::simulate(agents, o); }),
            "duration: asks for more than 1e12 physics steps of 1e-300 s");
}

TEST(BadVehicle, InertiaNotPositiveDefinite) {
  auto p = crazyflie();
  p.inertia = Eigen::Matrix3d::Zero();
  EXPECT_EQ(vehicle_error(p), "inertia: must be positive definite, got zero");
  p = crazyflie();
  p.inertia(2, 2) = -p.inertia(2, 2);
  EXPECT_EQ(
      vehicle_error(p).rfind("inertia: must be positive definite (smallest principal moment -", 0),
      0u)
      << vehicle_error(p);
  p = crazyflie();
  p.inertia(0, 1) = 1e-6;  // not symmetric
  EXPECT_EQ(vehicle_error(p), "inertia: must be symmetric");
  p = crazyflie();
  p.inertia = Eigen::Vector3d(1.0, 1.0, 3.0).asDiagonal();  // 3 > 1 + 1: no rigid body
  EXPECT_EQ(vehicle_error(p),
            "inertia: principal moments violate the triangle inequality (3 > 2): no rigid "
            "body has this inertia");
}

TEST(BadVehicle, RotorLayoutWithoutFullRank) {
  auto p = crazyflie();
  for (auto& r : p.rotors) r.position_B.y() = 0.0;  // all on the x axis: no roll moment
  EXPECT_EQ(vehicle_error(p),
            "rotors: the allocation matrix does not have full rank: the rotors cannot produce "
            "independent thrust, roll, pitch and yaw");
  p = crazyflie();
  for (auto& r : p.rotors) r.spin = 1;  // every drag moment the same way: yaw dependent
  p.rotors[0].position_B = -p.rotors[2].position_B;
  EXPECT_EQ(vehicle_error(p).rfind("rotors: the allocation matrix does not have full rank", 0), 0u)
      << vehicle_error(p);
  p = crazyflie();
  p.rotors.pop_back();
  EXPECT_EQ(vehicle_error(p), "rotors: needs at least 4 rotors, got 3");
  p = crazyflie();
  p.rotors[1].spin = 0;
  EXPECT_EQ(vehicle_error(p), "rotors[1].spin: must be +1 or -1");
  p = crazyflie();
  p.rotors[1].max_speed = p.rotors[1].min_speed;
  EXPECT_EQ(vehicle_error(p), "rotors[1].max_speed: must be positive, got 0");
}

TEST(BadVehicle, UnknownPreset) {
  EXPECT_EQ(input_error([] { model::preset("mavic"); }),
            "vehicle: unknown preset 'mavic' (known: crazyflie, hummingbird, plus, pico)");
}

TEST(BadSimulation, NaNOptionsAndSteps) {
  std::vector<sim::Agent> agents{hover_agent()};
  sim::Options o;
  o.duration = kNaN;
  EXPECT_EQ(input_error([&] { sim::simulate(agents, o); }), "duration: must be a finite number");
  o = {};
  o.physics_dt = -1e-3;
  EXPECT_EQ(input_error([&] { sim::simulate(agents, o); }), "physics_dt: must be positive");
  o = {};
  o.physics_dt = 3e-4;  // 500 Hz control is not a whole number of 0.3 ms steps
  EXPECT_EQ(input_error([&] { sim::simulate(agents, o); }),
            "agents[0].control_rate: period 0.002 s is not a whole number of physics steps of "
            "0.0003 s");
}

// A simulation that diverges is reported with the time (not thrown, not NaN in the log).
TEST(BadSimulation, DivergenceReportedWithTime) {
  sim::Agent a = hover_agent();
  // Rotors 1 and 3 (one diagonal) at full speed, 2 and 4 stopped: a pure yaw moment that
  // spins the vehicle up until |omega| passes the divergence bound.
  model::RotorVector w = a.vehicle.hover_rotor_speeds();
  for (int i = 0; i < 4; ++i) w[i] = i % 2 == 0 ? a.vehicle.rotor(i).max_speed : 0.0;
  a.controller = control::RotorSpeedHold(w);
  std::vector<sim::Agent> agents{a};
  sim::Options o;
  o.duration = 10.0;
  o.physics_dt = 1e-3;
  o.log_rate = 100.0;
  o.max_body_rate = 100.0;
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_TRUE(r.diverged);
  // Yaw acceleration is constant here: |r''| = 2 kM wmax^2 / Jzz about b3 (two rotors, the
  // others at 0), plus the motor lag; so the time is about 100 / |r''|.
  const auto& v = a.vehicle;
  const double yaw_moment =
      2.0 * v.rotor(0).moment_coefficient * v.rotor(0).max_speed * v.rotor(0).max_speed;
  const double t_expected = 100.0 / (yaw_moment / v.inertia()(2, 2));
  EXPECT_GT(r.divergence_time, t_expected);  // the lag only delays it
  EXPECT_LT(r.divergence_time, t_expected + 0.5);
  EXPECT_EQ(r.message.rfind("vehicle 0 (crazyflie) diverged at t = ", 0), 0u) << r.message;
  EXPECT_NE(r.message.find(" s: |omega| = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("rad/s exceeds 100 rad/s"), std::string::npos) << r.message;
  for (const auto& s : r.logs[0].samples) {
    ASSERT_TRUE(s.state.omega_B.allFinite() && s.state.position.allFinite());
  }
}

}  // namespace
}  // namespace flatflight::hardening

#pragma once
// The rigid-body state of one vehicle, and what a controller sends it.
#include <Eigen/Core>

#include "flatflight/model/vehicle.hpp"

namespace flatflight::model {

struct State {
  Vector3d position = Vector3d::Zero();   // m, world frame, z up
  Vector3d velocity = Vector3d::Zero();   // m/s, world frame
  Matrix3d R_WB = Matrix3d::Identity();   // body to world
  Vector3d omega_B = Vector3d::Zero();    // rad/s, body frame
  RotorVector rotor_speeds;               // rad/s, one per rotor (actual, after motor lag)
};

// What a controller sends the vehicle, held until the next control step.
struct Command {
  enum class Kind { kThrustMoment, kRotorSpeeds };
  Kind kind = Kind::kThrustMoment;
  double thrust = 0.0;                     // N, collective, along b3 (kThrustMoment)
  Vector3d moment_B = Vector3d::Zero();    // N m, body frame (kThrustMoment)
  RotorVector rotor_speeds;                // rad/s (kRotorSpeeds)

  static Command thrust_moment(double thrust, const Vector3d& moment_B) {
    Command c;
    c.thrust = thrust;
    c.moment_B = moment_B;
    return c;
  }
  static Command speeds(const RotorVector& w) {
    Command c;
    c.kind = Kind::kRotorSpeeds;
    c.rotor_speeds = w;
    return c;
  }
};

// The vehicle at rest at `position`, level, its rotors spinning at hover speed.
State hover_state(const Vehicle& vehicle, const Vector3d& position = Vector3d::Zero());

// Rotor speed set-points for a command: a thrust/moment command goes through the saturating
// mixer (Vehicle::mix); a rotor-speed command is clamped to each rotor's [min, max].
RotorVector rotor_speed_setpoints(const Vehicle& vehicle, const Command& command);

}  // namespace flatflight::model

#pragma once
// What a controller is asked to track: the flat outputs (flatness::FlatOutput: position
// through crackle, yaw through its third derivative) and, optionally, what the flatness map
// derives from them.
//
// Optional parts carry a flag rather than std::optional so that a Reference stays a plain
// fixed-size value (no heap, trivially copyable apart from the RotorVector).
#include <Eigen/Core>

#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/model/vehicle.hpp"

namespace flatflight::control {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Reference {
  // The flat outputs, world frame (psi_T is flat.yaw).
  flatness::FlatOutput flat;

  // Body rates of the desired attitude, in the desired body frame (from the flatness map).
  // Without them the geometric controller derives omega_des from flat's jerk, snap and yaw
  // derivatives (flatness::attitude_from_flat).
  bool has_body_rates = false;
  Vector3d omega_des = Vector3d::Zero();      // rad/s
  Vector3d omega_dot_des = Vector3d::Zero();  // rad/s^2

  // Attitude target for the attitude controller (flips, the window manoeuvre): R_des, the
  // collective thrust to hold meanwhile, and omega_des / omega_dot_des above if given.
  bool has_attitude = false;
  Matrix3d attitude = Matrix3d::Identity();  // R_des, body to world
  double thrust = 0.0;                       // N

  // Rotor-speed set-points and their rates (flatness map), for motor-lag compensation.
  bool has_rotor_rates = false;
  model::RotorVector rotor_speeds;       // rad/s, w_des
  model::RotorVector rotor_speed_rates;  // rad/s^2, d(w_des)/dt

  // Hold still at `position` with heading `yaw`.
  static Reference hover(const Vector3d& position = Vector3d::Zero(), double yaw = 0.0) {
    Reference r;
    r.flat.position = position;
    r.flat.yaw = yaw;
    return r;
  }
  // Track these flat outputs, nothing else given.
  static Reference from_flat(const flatness::FlatOutput& flat) {
    Reference r;
    r.flat = flat;
    return r;
  }
};

}  // namespace flatflight::control

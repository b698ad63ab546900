#pragma once
// Vehicle parameters, their validation, and the rotor allocation (mixer).
//
// A Vehicle is VehicleParams that passed validation, with what every step needs precomputed
// (J^-1, the allocation matrix and its inverse, force bounds). Rotor i exerts the force
// F_i = kF_i w_i^2 along b3 at position r_i, and the drag moment spin_i kM_i w_i^2 about b3.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace flatflight::model {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

inline constexpr int kMaxRotors = 8;
// Per-rotor quantities; fixed capacity, so no heap allocation in a step.
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

struct Rotor {
  Vector3d position_B = Vector3d::Zero();  // m, hub in the body frame
  // +1: the rotor's drag moment on the body is +kM w^2 about b3; -1: the opposite.
  // In the lecture's plus layout rotors 1 and 3 are +1, rotors 2 and 4 are -1 (docs/math.md).
  int spin = 1;
  double thrust_coefficient = 0.0;   // kF, N/(rad/s)^2
  double moment_coefficient = 0.0;   // kM, N m/(rad/s)^2
  double min_speed = 0.0;            // rad/s
  double max_speed = 0.0;            // rad/s
  double motor_time_constant = 0.0;  // s, first-order lag w' = (w_cmd - w)/tau; 0: none
};

// Flight-envelope limits that feasibility checks use; the default 1e300 means unlimited.
struct Limits {
  double max_speed = 1e300;      // m/s
  double max_body_rate = 1e300;  // rad/s, |omega|
  double max_tilt = 1e300;       // rad, angle between b3 and e3
};

struct VehicleParams {
  std::string name;
  double mass = 0.0;                        // kg
  Matrix3d inertia = Matrix3d::Zero();      // kg m^2, about the centre of mass, body frame
  double gravity = 9.81;                    // m/s^2, along -e3
  std::vector<Rotor> rotors;
  Vector3d linear_drag = Vector3d::Zero();     // N/(m/s), per body axis: F_B = -D v_B
  Vector3d quadratic_drag = Vector3d::Zero();  // N/(m/s)^2, per body axis: -C |v_B| v_B
  // Airframe geometry, body frame, centred on the centre of mass. Collision shapes and the
  // planner's clearance are built from these: a sphere of `radius` (planning, broad phase),
  // the rotor discs of `rotor_radius` about each Rotor::position_B, and the oriented box
  // (arm span x arm span x body_height) for passing a window.
  double radius = 0.0;        // m, radius of a sphere enclosing the airframe
  double tip_to_tip = 0.0;    // m, characteristic length L of the scaling laws
  double body_height = 0.0;   // m, height of the airframe with its rotors (box along b3)
  double rotor_radius = 0.0;  // m, propeller radius
  Limits limits;
};

// [u1; u2] = A F, F the rotor forces: u1 the collective thrust (N), u2 the body moments (N m).
using AllocationMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>;
using AllocationInverse = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>;

struct MixResult {
  RotorVector forces;          // N, within [force_min, force_max]
  Vector4d achieved;           // [u1; u2] that the forces produce
  bool saturated = false;      // the request was outside what the rotors can produce
};

class Vehicle {
 public:
  // Throws InputError naming the field (e.g. "inertia", "rotors[2].max_speed").
  explicit Vehicle(VehicleParams params);

  const VehicleParams& params() const { return params_; }
  const std::string& name() const { return params_.name; }
  double mass() const { return params_.mass; }
  double gravity() const { return params_.gravity; }
  const Matrix3d& inertia() const { return params_.inertia; }
  const Matrix3d& inertia_inverse() const { return inertia_inverse_; }
  int rotor_count() const { return static_cast<int>(params_.rotors.size()); }
  const Rotor& rotor(int i) const { return params_.rotors[static_cast<std::size_t>(i)]; }

  const AllocationMatrix& allocation() const { return allocation_; }
  // Minimum-norm inverse (the exact inverse for four rotors).
  const AllocationInverse& allocation_inverse() const { return allocation_inverse_; }
  const RotorVector& force_min() const { return force_min_; }
  const RotorVector& force_max() const { return force_max_; }

  // Total thrust (N) at which the rotors hold hover, and the rotor speeds that give it.
  double hover_thrust() const { return params_.mass * params_.gravity; }
  RotorVector hover_rotor_speeds() const;

  // [u1; u2] produced by rotor forces / rotor speeds.
  Vector4d wrench_from_forces(const RotorVector& forces) const { return allocation_ * forces; }
  Vector4d wrench_from_speeds(const RotorVector& speeds) const;
  RotorVector forces_from_speeds(const RotorVector& speeds) const;
  // Rotor speeds for forces; negative forces give speed 0 (rotors do not reverse).
  RotorVector speeds_from_forces(const RotorVector& forces) const;

  // The exact inverse allocation, unsaturated (forces may leave the rotors' range).
  RotorVector forces_from_wrench(double u1, const Vector3d& u2) const;
  // The inverse allocation with saturation. Priority, highest first: collective thrust
  // (clamped to what the rotors can give), then the roll/pitch moment (scaled down along
  // its own direction), then the yaw moment (scaled down). Each lower priority gets the
  // largest fraction of its request that keeps every rotor within [force_min, force_max].
  MixResult mix(double u1, const Vector3d& u2) const;

 private:
  VehicleParams params_;
  Matrix3d inertia_inverse_;
  AllocationMatrix allocation_;
  AllocationInverse allocation_inverse_;
  RotorVector force_min_, force_max_;
};

// Throws InputError naming the first invalid field; Vehicle's constructor calls it.
void validate(const VehicleParams& params);

}  // namespace flatflight::model

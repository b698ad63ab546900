#pragma once
// Flat outputs sigma = (x, y, z, psi) of a quadrotor and their time derivatives [MK11], and
// the singular points of the map from them to the full state (docs/math.md).
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::flatness {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

// One sample of the flat outputs, world frame, SI units, radians. crackle (d^5 r/dt^5) and
// yaw_jerk are needed only for omega_ddot and the rate of change of the moments, rotor
// forces and rotor speeds (motor-lag compensation); leave them zero when unknown and those
// rates are exact only for a trajectory whose crackle and yaw jerk are zero.
struct FlatOutput {
  double time = 0.0;                         // s, reported with singular points
  Vector3d position = Vector3d::Zero();      // m
  Vector3d velocity = Vector3d::Zero();      // m/s
  Vector3d acceleration = Vector3d::Zero();  // m/s^2
  Vector3d jerk = Vector3d::Zero();          // m/s^3
  Vector3d snap = Vector3d::Zero();          // m/s^4
  Vector3d crackle = Vector3d::Zero();       // m/s^5
  double yaw = 0.0;                          // rad, psi
  double yaw_rate = 0.0;                     // rad/s
  double yaw_acceleration = 0.0;             // rad/s^2
  double yaw_jerk = 0.0;                     // rad/s^3
};

// The flat outputs of a trajectory at global time t (clamped as PiecewisePolynomial
// clamps). Dimension 3: x, y, z with yaw 0; dimension 4: yaw from the fourth dimension.
// Throws InputError("trajectory", ...) for any other dimension or an empty trajectory.
FlatOutput sample_flat_output(const trajectory::PiecewisePolynomial& trajectory, double t);

// Where the flatness map has no answer [MK11, docs/math.md]:
//  - kFreeFall: t = a + g e3 = 0, so the thrust direction b3 is undefined;
//  - kThrustParallelToHeading: b3 parallel to c = [cos psi, sin psi, 0], so b2 is undefined;
//  - kYawUnobservable (inverse map only): b3 horizontal, where every heading c in the
//    b1-b3 half-plane yields the same R and psi cannot be recovered.
enum class Singularity { kNone, kFreeFall, kThrustParallelToHeading, kYawUnobservable };
const char* to_string(Singularity s);

// Thrown by the throwing forms of the maps at a singular point; carries the kind and the
// time of the sample (FlatOutput::time, or the state's time for the inverse map).
class SingularityError : public std::runtime_error {
 public:
  SingularityError(Singularity kind, double time);
  Singularity kind() const { return kind_; }
  double time() const { return time_; }

 private:
  Singularity kind_;
  double time_;
};

// How close to a singular point the maps give up: |a + g e3| < thrust (m/s^2) and
// |b3 x c| < heading (dimensionless; |b3 x c| = sin of the angle between b3 and c).
// Near (not at) a singular point the outputs are finite but grow like 1/|t| and 1/|b3 x c|.
struct SingularityTolerance {
  double thrust = 1e-9;
  double heading = 1e-9;
};

}  // namespace flatflight::flatness

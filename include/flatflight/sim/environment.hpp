#pragma once
// The world the vehicles fly in: a ground plane and the wind (a mean wind plus discrete
// gusts), with the drag that lets wind push a vehicle whose parameters carry none.
// Equations, defaults and sources: docs/simulation.md.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace flatflight::sim {

// kAuto: the ground takes part when every vehicle's collision shape starts at or above it,
// and stays out of a run that starts below it (a hover at the origin, as unit tests and
// basin studies fly). kOn: always (a vehicle that starts in it is pushed out); kOff: never.
enum class GroundMode { kAuto, kOn, kOff };

struct Ground {
  GroundMode mode = GroundMode::kAuto;
  double height = 0.0;       // m, the plane z = height, its normal +e3
  double restitution = 0.3;  // Newton's coefficient for a vehicle striking it
  double friction = 0.5;     // Coulomb's coefficient, vehicle on ground
};

// The "1-cosine" discrete gust, uniform in space, as a function of time. With hold = false
// the velocity rises from zero at `start` to `peak_W` at start + duration / 2 and is back to
// zero at start + duration: v = peak/2 (1 - cos(2 pi tau / duration)), tau = t - start
// (the certification gust of CS-25.341, U = U_ds/2 (1 - cos(pi s / H)) over 0 <= s <= 2H,
// with s = airspeed x tau). With hold = true it reaches the peak at start + duration and
// stays there: v = peak/2 (1 - cos(pi tau / duration)) (MIL-F-8785C's discrete gust, the
// duration being its length d_m over the airspeed).
struct Gust {
  double start = 0.0;                                // s
  double duration = 0.0;                             // s, positive
  Eigen::Vector3d peak_W = Eigen::Vector3d::Zero();  // m/s, world frame
  bool hold = false;
};

// Isotropic drag on the air-relative velocity v_a = v - v_wind:
// F = -(linear + quadratic |v_a|) v_a, world frame, through the centre of mass.
struct AirDrag {
  double linear = 0.0;     // N/(m/s)
  double quadratic = 0.0;  // N/(m/s)^2
};

// The air: v_wind(t) = velocity_W + sum of the gusts. It acts through each vehicle's own drag
// (VehicleParams::linear_drag, quadratic_drag) and through `drag`, here for vehicles whose
// presets carry no drag coefficients.
struct Wind {
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  // m/s, the mean wind
  std::vector<Gust> gusts;
  AirDrag drag;                       // for every vehicle ...
  std::vector<AirDrag> vehicle_drag;  // ... unless given per vehicle (one per agent)

  bool calm() const { return velocity_W.isZero() && gusts.empty(); }
};

// v_wind(t), m/s.
Eigen::Vector3d wind_velocity(const Wind& wind, double t);
// The drag parameters for vehicle `agent`.
const AirDrag& air_drag(const Wind& wind, std::size_t agent);

// Throw InputError naming the field ("wind.gusts[1].duration", "ground.friction", ...).
void validate(const Wind& wind, std::size_t agents);
void validate(const Ground& ground);

}  // namespace flatflight::sim

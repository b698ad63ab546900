#pragma once
// Vehicle presets and the layouts and scaling laws they are built from. Sources are given
// per preset in src/model/presets.cpp and docs/vehicles.md.
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/model/vehicle.hpp"

namespace flatflight::model {

// The lecture's plus layout (docs/math.md): rotor 1 on +x, 2 on +y, 3 on -x, 4 on -y at arm length
// L; rotors 1 and 3 have spin +1, 2 and 4 spin -1; gamma = kM / kF.
struct PlusLayout {
  double arm_length = 0.17;             // L, m
  double gamma = 0.02455;               // kM / kF, m
  double thrust_coefficient = 5.572e-6; // kF, N/(rad/s)^2
  double min_speed = 0.0, max_speed = 1e3;  // rad/s
  double motor_time_constant = 0.0;     // s
};
std::vector<Rotor> plus_rotors(const PlusLayout& layout);

// An "X" layout: rotors at +-45 degrees, at `arm_length` from the centre, in the order
// front-left... as rotorpy orders them: r1 (+x,+y), r2 (+x,-y), r3 (-x,-y), r4 (-x,+y), with
// spins +1, -1, +1, -1.
std::vector<Rotor> x_rotors(double arm_length, double thrust_coefficient,
                            double moment_coefficient, double min_speed, double max_speed,
                            double motor_time_constant);

// Geometric (Froude) scaling by a length factor s: lengths x s, mass x s^3, inertia x s^5,
// kF x s^4 (propeller diameter x s), kM x s^5, rotor speeds x s^(-1/2), motor time constant
// x s^(1/2), drag coefficients x s^2, speed limit x s^(1/2). Thrust-to-weight and the
// dimensionless dynamics are unchanged; angular accelerations grow like 1/s.
VehicleParams scale_geometrically(const VehicleParams& params, double s);

// Names: "crazyflie", "hummingbird", "plus", "pico".
std::vector<std::string> preset_names();
// Throws InputError("vehicle", ...) listing the known names for an unknown one.
VehicleParams preset_params(std::string_view name);
Vehicle preset(std::string_view name);

}  // namespace flatflight::model

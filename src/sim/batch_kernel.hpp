#pragma once
// The batched kernels behind sim::BatchSimulator: the geometric controller with the
// saturating mixer, and one RK4 physics step with exact motor lag, each a plain loop over
// the members of a batch in structure-of-arrays form (one contiguous array per component).
//
// They mirror control::GeometricController::evaluate + model::Vehicle::mix +
// Vehicle::speeds_from_forces and model::Integrator::step formula by formula, in the same
// order of operations, for the regular case. What the loop cannot do branch-free is left to
// the single-vehicle code: a member whose commanded force is in free fall, whose heading is
// singular, whose mixer request is non-finite or beyond the mixer's reach, gets its
// control flag set; one whose attitude drifted too far for the Newton-Schulz step gets its
// physics flag set (its attitude array then holds the unprojected RK4 update). The caller
// redoes flagged members with the single-vehicle code.
#include <cstddef>
#include <cstdint>

namespace flatflight::sim::detail {

inline constexpr int kRotors = 4;

// Array indices. Rotation matrices are row-major: R(r, c) is kAttitude + 3 r + c.
// The order groups what each kernel writes first: see docs/performance.md on 4 KiB offsets.
enum Field : int {
  // State, written by the physics kernel.
  kPosition = 0,
  kVelocity = kPosition + 3,
  kAttitude = kVelocity + 3,
  kOmega = kAttitude + 9,
  kRotorSpeed = kOmega + 3,
  kPhysicsFlag = kRotorSpeed + kRotors,
  // Rotor-speed set-points, written by the control kernel.
  kRotorCommand,
  kControlFlag = kRotorCommand + kRotors,
  // What the control kernel saw: |p - p_T|, |v|, |w|, and 1 if p, v, R, w are finite.
  kCheckPositionError,
  kCheckSpeed,
  kCheckBodyRate,
  kCheckFinite,
  // Reference: position, velocity, acceleration, cos / sin of the yaw, w_des, w'_des.
  kRefPosition = kCheckFinite + 1,
  kRefVelocity = kRefPosition + 3,
  kRefAcceleration = kRefVelocity + 3,
  kRefCosYaw = kRefAcceleration + 3,
  kRefSinYaw,
  kRefOmega,
  kRefOmegaDot = kRefOmega + 3,
  // Vehicle.
  kMass = kRefOmegaDot + 3,
  kGravity,
  kInertia,                           // J, row-major
  kInertiaInverse = kInertia + 9,     // J^-1, row-major
  kAllocation = kInertiaInverse + 9,  // rows 1..3 of A: kAllocation + 4 (row - 1) + rotor
  kThrustCoefficient = kAllocation + 3 * kRotors,
  kDecayStart = kThrustCoefficient + kRotors,  // 1, or 0 without lag
  kDecayHalf = kDecayStart + kRotors,          // exp(-h / (2 tau))
  kDecayFull = kDecayHalf + kRotors,           // exp(-h / tau)
  kLinearDrag = kDecayFull + kRotors,
  kQuadraticDrag = kLinearDrag + 3,
  // Controller.
  kGainPosition = kQuadraticDrag + 3,
  kGainVelocity = kGainPosition + 3,
  kGainAttitude = kGainVelocity + 3,
  kGainRate = kGainAttitude + 3,
  kInertiaScaled = kGainRate + 3,  // 1: moment -J (K_R e_R + K_w e_w); 0: -(K_R e_R + K_w e_w)
  kFeedForward,                    // 1 or 0
  kAttitudePriority,               // 1 or 0
  kMinThrust,                      // min_thrust_ratio m g
  kThrustTolerance,                // singularity.thrust m: free fall below this |t|, N
  kHeadingTolerance,               // singularity.heading: b3 parallel to c below this
  // Mixer.
  kAllocationInverse,  // P, rotors x 4, row-major: kAllocationInverse + 4 rotor + column
  kForceMin = kAllocationInverse + 4 * kRotors,
  kForceMax = kForceMin + kRotors,
  kInversePerNewton = kForceMax + kRotors,  // 1 / P(i, 0), ThrustRange
  kMixerReach = kInversePerNewton + kRotors,
  kThrustLow,  // the mixer's pure-thrust range [lo, max(lo, hi)]
  kThrustHigh,
  kFieldCount
};

// The arrays of a batch: field f of member i is lanes[f][i]. Every array holds a whole
// number of vector blocks (kLaneBlock members), so the loops never run a scalar remainder.
using Lanes = double* const*;
inline constexpr std::size_t kLaneBlock = 16;

enum class Isa { kPortable, kAvx2, kAvx512 };
// The widest instruction set this processor runs that the kernels were built for.
Isa detect_isa();
const char* isa_name(Isa isa);

// Members [begin, end), multiples of kLaneBlock. lean_blocks[b] != 0: every member of block
// b (members kLaneBlock b ...) has a diagonal inertia and no drag, and the block runs the
// loop that leaves those terms out (same bits). physics_dt: h. Both return whether any
// member's flag was set.
bool control_kernel(Isa isa, Lanes lanes, const std::uint8_t* lean_blocks, std::size_t begin,
                    std::size_t end);
bool physics_kernel(Isa isa, Lanes lanes, const std::uint8_t* lean_blocks, std::size_t begin,
                    std::size_t end, double physics_dt);

}  // namespace flatflight::sim::detail

#pragma once
// The attitude that flat outputs imply, written once [MK11] (docs/math.md, "Differential
// flatness"): with the thrust vector per unit mass t = a + g e3 and the heading
// c = [cos psi, sin psi, 0],
//   b3 = t / |t|,   b2 = b3 x c / |b3 x c|,   b1 = b2 x b3,   R_WB = [b1 b2 b3],
// and the body rates and angular accelerations of that frame along a flat trajectory, in
// the body frame, in closed form ([MK11] h vector, exact yaw rate from d(b2.c)/dt = 0, no
// r ~ psi' e3.b3 shortcut):
//   q = b1.j/|t|,  p = -b2.j/|t|,  r = (p b3.c + psi' b2.cp) / |b3 x c|     (cp = dc/dpsi)
// and omega' by differentiating the same three relations once more (with the snap and
// psi''). The flatness map (flatness_map.hpp) and the geometric controller (its desired
// attitude from its commanded force, its feed-forward rates from the reference) both use
// these functions; the interval form for certified feasibility and the third derivatives of
// the full map carry the same relations to higher order (src/flatness/core.hpp).
//
// Singular points, one convention (SingularityTolerance, flat_output.hpp): free fall when
// |t| < tolerance.thrust, heading undefined when |b3 x c| < tolerance.heading. The map
// reports them (Singularity); body_frame_or_limit is the one policy for a caller that must
// still produce an attitude (a controller).
#include <cmath>

#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::flatness {

// cos psi and sin psi, computed once and shared by the frame and its rates.
struct Heading {
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  Heading() = default;
  explicit Heading(double yaw) : cos_yaw(std::cos(yaw)), sin_yaw(std::sin(yaw)) {}
};

// R_WB = [b1 b2 b3] for a thrust vector t and a heading. `t` may be any positive multiple of
// the thrust per unit mass (a force, say) when tolerance.thrust is scaled alike. Returns
// kFreeFall or kThrustParallelToHeading (R left as it was) at a singular point.
Singularity body_frame(const Vector3d& t, const Heading& heading, Matrix3d& R,
                       const SingularityTolerance& tolerance = {});

// The same with the policy at singular points, so that an attitude is always defined:
//  - free fall: b3 = fallback_b3 / |fallback_b3| (a controller passes its current thrust
//    axis R e3: no attitude is demanded that a zero thrust could use; e3 if it is zero);
//  - b3 parallel to c: b2 = y_c - (y_c.b3) b3 normalised, y_c = e3 x c = [-sin psi, cos psi,
//    0]: the limit of b3 x c / |b3 x c| as b3 tilts towards c from above.
// Returns the singularity met (kNone where the regular formula was used).
Singularity body_frame_or_limit(const Vector3d& t, const Heading& heading,
                                const Vector3d& fallback_b3, Matrix3d& R,
                                const SingularityTolerance& tolerance = {});

// The attitude along a flat trajectory at one instant.
struct FlatAttitude {
  Matrix3d R_WB = Matrix3d::Identity();       // body to world
  Vector3d omega_B = Vector3d::Zero();        // rad/s, body frame
  Vector3d omega_dot_B = Vector3d::Zero();    // rad/s^2, body frame
  double thrust_per_mass = 0.0;               // |t| = u1 / m, m/s^2
  double thrust_per_mass_rate = 0.0;          // |t|', m/s^3
  double thrust_per_mass_acceleration = 0.0;  // |t|'', m/s^4
};

// R, omega, omega' and |t| with two derivatives from position derivatives through snap and
// yaw through psi''. Returns the singularity (out left as it was) or kNone. No allocation;
// finite for finite input.
Singularity attitude_from_flat(const FlatOutput& flat, double gravity, FlatAttitude& out,
                               const SingularityTolerance& tolerance = {});
// The same with cos/sin of flat.yaw already computed.
Singularity attitude_from_flat(const FlatOutput& flat, double gravity, const Heading& heading,
                               FlatAttitude& out, const SingularityTolerance& tolerance = {});

}  // namespace flatflight::flatness

#include "flatflight/flatness/attitude.hpp"

#include "lean_attitude.hpp"

namespace flatflight::flatness {

using detail::Frame;
using detail::frame;
using detail::store;

Singularity body_frame(const Vector3d& t, const Heading& heading, Matrix3d& R,
                       const SingularityTolerance& tolerance) {
  Frame f;
  const Singularity kind = frame(t, heading, tolerance, f);
  if (kind == Singularity::kNone) store(f, R);
  return kind;
}

Singularity body_frame_or_limit(const Vector3d& t, const Heading& heading,
                                const Vector3d& fallback_b3, Matrix3d& R,
                                const SingularityTolerance& tolerance) {
  Frame f;
  Singularity kind = frame(t, heading, tolerance, f);
  if (kind == Singularity::kNone) {
    store(f, R);
    return kind;
  }
  if (kind == Singularity::kFreeFall) {
    const double n3 = fallback_b3.norm();
    f.b3 = n3 > 0.0 ? Vector3d(fallback_b3 / n3) : Vector3d::UnitZ();
    const Vector3d n = f.b3.cross(Vector3d(heading.cos_yaw, heading.sin_yaw, 0.0));
    f.nu = n.norm();
    if (f.nu >= tolerance.heading && f.nu > 0.0) {
      f.b2 = n / f.nu;
      f.b1 = f.b2.cross(f.b3);
      store(f, R);
      return kind;
    }
  }
  // The limit of b3 x c / |b3 x c| as b3 tilts towards c from above: y_c, made normal to b3.
  const Vector3d y_c(-heading.sin_yaw, heading.cos_yaw, 0.0);
  f.b2 = (y_c - y_c.dot(f.b3) * f.b3).normalized();
  f.b1 = f.b2.cross(f.b3);
  store(f, R);
  return kind;
}

Singularity attitude_from_flat(const FlatOutput& flat, double gravity, FlatAttitude& out,
                               const SingularityTolerance& tolerance) {
  return attitude_from_flat(flat, gravity, Heading(flat.yaw), out, tolerance);
}

Singularity attitude_from_flat(const FlatOutput& flat, double gravity, const Heading& heading,
                               FlatAttitude& out, const SingularityTolerance& tolerance) {
  double thrust[3];
  const Singularity kind = detail::lean_attitude(flat, gravity, heading, tolerance, out.R_WB,
                                                 out.omega_B, out.omega_dot_B, thrust);
  if (kind == Singularity::kNone) {
    out.thrust_per_mass = thrust[0];
    out.thrust_per_mass_rate = thrust[1];
    out.thrust_per_mass_acceleration = thrust[2];
  }
  return kind;
}

}  // namespace flatflight::flatness

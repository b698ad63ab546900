#include "flatflight/flatness/flat_output.hpp"

#include <array>
#include <cstdio>

#include "flatflight/error.hpp"

namespace flatflight::flatness {

FlatOutput sample_flat_output(const trajectory::PiecewisePolynomial& trajectory, double t) {
  const int dim = trajectory.dimension();
  if (trajectory.empty()) throw InputError("trajectory", "has no pieces");
  if (dim != 3 && dim != 4) {
    throw InputError("trajectory", "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                                       std::to_string(dim));
  }
  std::array<double, 6 * 4> d{};  // derivatives 0..5, dim numbers each
  trajectory.evaluate_derivatives(t, 5, d.data());
  FlatOutput f;
  f.time = t;
  Vector3d* const v[6] = {&f.position, &f.velocity, &f.acceleration, &f.jerk, &f.snap, &f.crackle};
  for (int k = 0; k < 6; ++k) {
    const std::size_t base = static_cast<std::size_t>(k * dim);
    *v[k] = Vector3d(d[base], d[base + 1], d[base + 2]);
  }
  if (dim == 4) {
    f.yaw = d[3];
    f.yaw_rate = d[4 + 3];
    f.yaw_acceleration = d[8 + 3];
    f.yaw_jerk = d[12 + 3];
  }
  return f;
}

const char* to_string(Singularity s) {
  switch (s) {
    case Singularity::kNone:
      return "none";
    case Singularity::kFreeFall:
      return "free fall (a + g e3 = 0: thrust direction undefined)";
    case Singularity::kThrustParallelToHeading:
      return "thrust direction parallel to the heading vector [cos psi, sin psi, 0]";
    case Singularity::kYawUnobservable:
      return "thrust direction horizontal: yaw cannot be recovered from the attitude";
  }
  return "unknown";
}

namespace {
std::string singularity_message(Singularity kind, double time) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", time);
  return std::string("flatness map singular at t = ") + buf + " s: " + to_string(kind);
}
}  // namespace

SingularityError::SingularityError(Singularity kind, double time)
    : std::runtime_error(singularity_message(kind, time)), kind_(kind), time_(time) {}

}  // namespace flatflight::flatness

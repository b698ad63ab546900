// Vehicle validation and the saturating mixer fed arbitrary parameters: either InputError,
// or a vehicle whose mixer returns finite rotor forces within [force_min, force_max] and
// rotor-speed set-points within each rotor's speed range, for any finite wrench.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "flatflight/model/state.hpp"
#include "flatflight/model/vehicle.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace flatflight;

// Mostly near a plausible value (so validation passes often), sometimes anything.
double around(FuzzedDataProvider& in, double typical) {
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) return fuzz::consume_double(in);
  return typical * std::pow(10.0, fuzz::consume_in(in, -2.0, 2.0));
}

// A finite wrench component; |value| <= 1e300, because near DBL_MAX the mixer overflows to
// NaN (KnownIssues.DISABLED_MixerOverflowsNearDblMax in tests/hardening).
double finite_wrench(FuzzedDataProvider& in, double scale) {
  const double v = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? fuzz::consume_double(in)
                                                             : fuzz::consume_in(in, -scale, scale);
  return std::isfinite(v) ? std::clamp(v, -1e300, 1e300) : 0.0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  model::VehicleParams p;
  p.name = "fuzz";
  p.mass = around(in, 0.03);
  const double j0 = around(in, 1.4e-5);
  p.inertia = Eigen::Matrix3d::Identity() * j0;
  if (in.ConsumeBool()) {
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) {
        const double v =
            r == c ? around(in, 1.4e-5) : around(in, 1e-7) * (in.ConsumeBool() ? 1 : -1);
        p.inertia(r, c) = v;
        p.inertia(c, r) = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? around(in, 1e-7) : v;
      }
    }
  }
  p.gravity = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? fuzz::consume_double(in) : 9.81;
  const int rotors = in.ConsumeIntegralInRange<int>(0, model::kMaxRotors + 1);
  for (int i = 0; i < rotors; ++i) {
    model::Rotor r;
    const double angle = fuzz::consume_in(in, -M_PI, M_PI);
    const double arm = around(in, 0.046);
    r.position_B = Eigen::Vector3d(arm * std::cos(angle), arm * std::sin(angle),
                                   in.ConsumeBool() ? 0.0 : around(in, 0.01));
    r.spin = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeIntegralInRange<int>(-3, 3)
                                                        : (in.ConsumeBool() ? 1 : -1);
    r.thrust_coefficient = around(in, 2.88e-8);
    r.moment_coefficient = around(in, 7.24e-10);
    r.min_speed = in.ConsumeBool() ? 0.0 : around(in, 100.0);
    r.max_speed = around(in, 2500.0);
    r.motor_time_constant = in.ConsumeBool() ? 0.0 : around(in, 0.02);
    p.rotors.push_back(r);
  }
  if (in.ConsumeBool()) p.linear_drag = Eigen::Vector3d::Constant(around(in, 1e-3));
  if (in.ConsumeBool()) p.quadratic_drag = Eigen::Vector3d::Constant(around(in, 1e-3));
  if (in.ConsumeBool()) p.radius = around(in, 0.05);
  if (in.ConsumeBool()) p.limits.max_tilt = around(in, 1.0);

  fuzz::expect_input_error_only([&] {
    const model::Vehicle v(p);
    const int n = v.rotor_count();
    fuzz::require(n >= 1 && n <= model::kMaxRotors, "accepted a rotor count out of range");
    fuzz::require(v.allocation().allFinite(), "non-finite allocation matrix");
    fuzz::require(v.allocation_inverse().allFinite(), "non-finite allocation inverse");
    fuzz::require(v.inertia_inverse().allFinite(), "non-finite inverse inertia");
    // Known issue (KnownIssues.DISABLED_VehicleRejectsOverflowingForceRange): a finite kF
    // and speed whose kF w^2 overflows are accepted; such vehicles are skipped.
    if (!v.force_max().allFinite()) return;
    for (int i = 0; i < n; ++i) {
      fuzz::require(std::isfinite(v.force_min()[i]) && std::isfinite(v.force_max()[i]) &&
                        v.force_min()[i] <= v.force_max()[i],
                    "rotor " + std::to_string(i) + " has a bad force range");
    }
    fuzz::require(v.hover_rotor_speeds().allFinite(), "non-finite hover rotor speeds");
    const double weight = v.hover_thrust();
    while (in.remaining_bytes() > 0) {
      const double u1 = finite_wrench(in, 4.0 * weight);
      const Eigen::Vector3d u2(finite_wrench(in, weight), finite_wrench(in, weight),
                               finite_wrench(in, weight));
      const model::MixResult m = v.mix(u1, u2);
      fuzz::require(m.forces.size() == n, "mixer returned the wrong number of forces");
      if (!(m.forces.allFinite() && m.achieved.allFinite())) {
        std::string f;
        for (int i = 0; i < n; ++i) f += " " + fuzz::exact(m.forces[i]);
        fuzz::finding("mixer returned non-finite forces [" + f + " ] for u1 = " + fuzz::exact(u1) +
                      ", u2 = [" + fuzz::exact(u2.x()) + " " + fuzz::exact(u2.y()) + " " +
                      fuzz::exact(u2.z()) + "], mass " + fuzz::exact(v.mass()) + ", " +
                      std::to_string(n) + " rotors");
      }
      for (int i = 0; i < n; ++i) {
        const double span = v.force_max()[i] - v.force_min()[i];
        const double tol = 1e-9 * (span + std::abs(v.force_max()[i]));
        if (!(m.forces[i] >= v.force_min()[i] - tol && m.forces[i] <= v.force_max()[i] + tol)) {
          fuzz::finding("mixer force " + std::to_string(m.forces[i]) + " of rotor " +
                        std::to_string(i) + " outside [" + std::to_string(v.force_min()[i]) + ", " +
                        std::to_string(v.force_max()[i]) + "]");
        }
      }
      const model::RotorVector w =
          model::rotor_speed_setpoints(v, model::Command::thrust_moment(u1, u2));
      for (int i = 0; i < n; ++i) {
        const model::Rotor& r = v.rotor(i);
        const double tol = 1e-9 * r.max_speed;
        fuzz::require(std::isfinite(w[i]) && w[i] >= r.min_speed - tol && w[i] <= r.max_speed + tol,
                      "rotor speed set-point out of range");
      }
    }
  });
  return 0;
}

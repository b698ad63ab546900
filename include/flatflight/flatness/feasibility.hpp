#pragma once
// Dynamic feasibility of a flat trajectory against a vehicle's limits. The searches built on
// it (uniform time scaling, the fastest feasible allocation) are in time_scaling.hpp.
//
// Why no violation between samples is missed: the check does not rely on samples alone.
// On a time interval it ENCLOSES the flat outputs (position derivatives and yaw) in boxes,
// exactly for polynomials (Taylor expansion at the interval's midpoint, finite since the
// pieces are polynomials) or from a stated bound on crackle and yaw jerk for any other
// trajectory (Taylor's remainder), and evaluates the flatness map in interval arithmetic
// (src/flatness/interval.hpp). Interval arithmetic has the inclusion property, so the
// result encloses every rotor force, body rate, tilt and speed the trajectory takes on that
// interval. An interval whose enclosure is inside every limit is certified; otherwise it is
// bisected (depth first, earliest half first). When an interval is no longer than
// time_resolution the map is also evaluated at its ends and midpoint: a sample outside a
// limit is a violation, and the first one found is the first in time up to time_resolution.
// Enclosures shrink linearly with the interval, so the bisection ends; an interval that
// still straddles a limit below time_resolution / 1024 without a violating sample is
// accepted and its possible excess is reported (FeasibilityReport::unresolved_excess).
// Rounding is to nearest (not outward): enclosures can be off by ulps, far below tolerance.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/model/vehicle.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::flatness {

// The limits checked: each rotor's force range [force_min_i, force_max_i] (from its speed
// range), |omega| <= max_body_rate, angle(b3, e3) <= max_tilt, |v| <= max_speed (the last
// three from model::Limits; 1e300 means unlimited). A singular point is a violation too.
enum class Limit { kRotorForceMax, kRotorForceMin, kBodyRate, kTilt, kSpeed, kSingular };
const char* to_string(Limit limit);

struct Violation {
  double time = 0.0;  // s
  Limit limit = Limit::kSingular;
  int rotor = -1;       // 0-based rotor index for the rotor limits, else -1
  double value = 0.0;   // the quantity there: N, rad/s, rad or m/s
  double bound = 0.0;   // the limit it crosses, same unit
  double excess = 0.0;  // how far beyond the bound, same unit (> 0)
  Singularity singularity = Singularity::kNone;  // for Limit::kSingular
  std::string describe() const;  // "t = 1.2 s: rotor 3 force 7.1 N above its maximum 6.9 N"
};

struct FeasibilityOptions {
  double time_resolution = 1e-3;  // s: the first violation is located to within this
  // A limit is met when the quantity is within tolerance x (the limit's scale) of it: the
  // force range for rotors, the limit itself otherwise, 1 rad for tilt.
  double tolerance = 1e-9;
  bool stop_at_first = true;         // false: keep scanning for the worst violation
  long max_enclosures = 20'000'000;  // a safety stop (reported as unresolved)
  SingularityTolerance singularity;
};

struct FeasibilityReport {
  bool feasible = true;
  std::optional<Violation> first;
  std::optional<Violation> worst;  // the largest relative excess sampled (stop_at_first=false)
  // Largest relative excess (in units of each limit's scale) that the enclosures could not
  // exclude on intervals accepted at the finest resolution; 0 when everything is certified.
  double unresolved_excess = 0.0;
  bool complete = true;  // false: max_enclosures ran out before the end was reached
  long enclosures = 0;   // interval evaluations of the map
  long samples = 0;      // point evaluations
  std::string describe() const;
};

// A trajectory given as a callable t -> FlatOutput (velocity through snap, yaw through
// psi'') on [0, duration], with bounds that hold on the whole interval: |crackle_d| <=
// max_crackle for each axis d and |psi'''| <= max_yaw_jerk. The bounds are the stated
// argument that makes the check complete (see above).
struct DerivativeBounds {
  double max_crackle = 0.0;   // m/s^5
  double max_yaw_jerk = 0.0;  // rad/s^3
};
using FlatTrajectory = std::function<FlatOutput(double t)>;

FeasibilityReport check_feasibility(const FlatTrajectory& trajectory, double duration,
                                    const DerivativeBounds& bounds, const model::Vehicle& vehicle,
                                    const FeasibilityOptions& options = {});

// A 3- (x, y, z; yaw 0) or 4-dimensional (x, y, z, yaw) piecewise polynomial, traversed
// time_scale times slower (alpha: velocities / alpha, accelerations / alpha^2, ...; reported
// times are on the scaled clock). Pieces are enclosed exactly.
FeasibilityReport check_feasibility(const trajectory::PiecewisePolynomial& trajectory,
                                    const model::Vehicle& vehicle,
                                    const FeasibilityOptions& options = {},
                                    double time_scale = 1.0);

}  // namespace flatflight::flatness

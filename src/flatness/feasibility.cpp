#include "flatflight/flatness/feasibility.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "interval.hpp"

namespace flatflight::flatness {

const char* to_string(Limit limit) {
  switch (limit) {
    case Limit::kRotorForceMax:
      return "rotor force maximum";
    case Limit::kRotorForceMin:
      return "rotor force minimum";
    case Limit::kBodyRate:
      return "body rate";
    case Limit::kTilt:
      return "tilt";
    case Limit::kSpeed:
      return "speed";
    case Limit::kSingular:
      return "singular point";
  }
  return "unknown";
}

std::string Violation::describe() const {
  char buf[256];
  switch (limit) {
    case Limit::kRotorForceMax:
    case Limit::kRotorForceMin:
      std::snprintf(buf, sizeof buf, "t = %.6g s: rotor %d force %.6g N %s %.6g N by %.3g N", time,
                    rotor + 1, value,
                    limit == Limit::kRotorForceMax ? "above its maximum" : "below its minimum",
                    bound, excess);
      break;
    case Limit::kBodyRate:
      std::snprintf(buf, sizeof buf, "t = %.6g s: body rate %.6g rad/s above %.6g by %.3g", time,
                    value, bound, excess);
      break;
    case Limit::kTilt:
      std::snprintf(buf, sizeof buf, "t = %.6g s: tilt %.6g rad above %.6g by %.3g", time, value,
                    bound, excess);
      break;
    case Limit::kSpeed:
      std::snprintf(buf, sizeof buf, "t = %.6g s: speed %.6g m/s above %.6g by %.3g", time, value,
                    bound, excess);
      break;
    case Limit::kSingular:
      std::snprintf(buf, sizeof buf, "t = %.6g s: %s", time, to_string(singularity));
      break;
  }
  return buf;
}

std::string FeasibilityReport::describe() const {
  std::string s = feasible ? "feasible" : "infeasible: first violation at " + first->describe();
  if (!feasible && worst && worst->time != first->time) s += "; worst at " + worst->describe();
  char buf[160];
  std::snprintf(buf, sizeof buf, " (%ld enclosures, %ld samples%s", enclosures, samples,
                complete ? "" : ", INCOMPLETE: enclosure budget exhausted");
  s += buf;
  if (unresolved_excess > 0.0) {
    std::snprintf(buf, sizeof buf, ", unresolved excess up to %.2g of a limit's scale",
                  unresolved_excess);
    s += buf;
  }
  return s + ")";
}

namespace {

using detail::Interval;
using detail::Vec3;
using IVec = Vec3<Interval>;

// Boxes holding the flat outputs over a time interval (derivatives of the trajectory as
// flown, i.e. already divided by alpha^k).
struct Enclosure {
  IVec velocity, acceleration, jerk, snap;
  std::array<Interval, 3> yaw;  // psi, psi', psi''
};

// The quantities checked, each as "value <= bound" with a scale for relative excesses.
class Limits {
 public:
  Limits(const model::Vehicle& vehicle, const FeasibilityOptions& options)
      : vehicle_(vehicle), options_(options) {
    const model::Limits& l = vehicle.params().limits;
    speed_on_ = l.max_speed < 1e299;
    rate_on_ = l.max_body_rate < 1e299;
    tilt_on_ = l.max_tilt < std::numbers::pi;
    for (int i = 0; i < vehicle.rotor_count(); ++i) {
      force_scale_[static_cast<std::size_t>(i)] =
          std::max(vehicle.force_max()[i] - vehicle.force_min()[i], 1e-300);
    }
  }

  // Largest relative excess the enclosure allows (<= tolerance: certified); infinity, with
  // `singular` set, where the enclosure cannot exclude a singular point.
  double enclosure_excess(const Enclosure& e, Singularity& singular) const {
    singular = Singularity::kNone;
    const double g = vehicle_.gravity();
    detail::CoreInput<Interval, 2> in;
    in.thrust_vector[0] = {e.acceleration.x, e.acceleration.y, e.acceleration.z + g};
    in.thrust_vector[1] = e.jerk;
    in.thrust_vector[2] = e.snap;
    in.cos_yaw = detail::cos(e.yaw[0]);
    in.sin_yaw = detail::sin(e.yaw[0]);
    in.yaw = {e.yaw[0], e.yaw[1], e.yaw[2]};
    detail::CoreOutput<Interval, 2> c;
    const auto positive = [](const Interval& v, double tol) { return v.lo >= tol; };
    const detail::CoreStatus status = detail::flatness_core<Interval, 2>(
        in, options_.singularity.thrust, options_.singularity.heading, positive, c);
    if (status != detail::CoreStatus::kOk) {
      singular = status == detail::CoreStatus::kFreeFall ? Singularity::kFreeFall
                                                         : Singularity::kThrustParallelToHeading;
      return std::numeric_limits<double>::infinity();
    }
    double excess = -std::numeric_limits<double>::infinity();
    const model::Limits& l = vehicle_.params().limits;
    if (speed_on_) {
      const double speed = detail::square_root(detail::norm_squared(e.velocity)).hi;
      excess = std::max(excess, (speed - l.max_speed) / l.max_speed);
    }
    const IVec& w = c.omega[0];
    if (rate_on_) {
      const double rate = detail::square_root(detail::norm_squared(w)).hi;
      excess = std::max(excess, (rate - l.max_body_rate) / l.max_body_rate);
    }
    if (tilt_on_) {
      const double tilt = std::acos(std::clamp(c.b3[0].z.lo, -1.0, 1.0));
      excess = std::max(excess, tilt - l.max_tilt);
    }
    // u2 = J w' + w x J w, forces = P [u1; u2].
    const Eigen::Matrix3d& J = vehicle_.inertia();
    const auto times_J = [&](const IVec& v) {
      return IVec{J(0, 0) * v.x + J(0, 1) * v.y + J(0, 2) * v.z,
                  J(1, 0) * v.x + J(1, 1) * v.y + J(1, 2) * v.z,
                  J(2, 0) * v.x + J(2, 1) * v.y + J(2, 2) * v.z};
    };
    const IVec u2 = times_J(c.omega[1]) + detail::cross(w, times_J(w));
    const Interval u1 = vehicle_.mass() * c.thrust_per_mass[0];
    const model::AllocationInverse& P = vehicle_.allocation_inverse();
    for (int i = 0; i < vehicle_.rotor_count(); ++i) {
      const Interval F = P(i, 0) * u1 + P(i, 1) * u2.x + P(i, 2) * u2.y + P(i, 3) * u2.z;
      const double scale = force_scale_[static_cast<std::size_t>(i)];
      excess = std::max(excess, (F.hi - vehicle_.force_max()[i]) / scale);
      excess = std::max(excess, (vehicle_.force_min()[i] - F.lo) / scale);
    }
    return excess;
  }

  // The worst limit at one sample: its relative excess, and the violation if it is one.
  double sample_excess(const FlatOutput& f, Violation& v) const {
    FlatState s;
    const Singularity kind = flat_state(f, vehicle_, s, options_.singularity);
    v = Violation{};
    v.time = f.time;
    if (kind != Singularity::kNone) {
      v.limit = Limit::kSingular;
      v.singularity = kind;
      return std::numeric_limits<double>::infinity();
    }
    double worst = -std::numeric_limits<double>::infinity();
    const auto consider = [&](double relative, Limit limit, int rotor, double value, double bound) {
      if (relative > worst) {
        worst = relative;
        v.limit = limit;
        v.rotor = rotor;
        v.value = value;
        v.bound = bound;
        v.excess = limit == Limit::kRotorForceMin ? bound - value : value - bound;
      }
    };
    const model::Limits& l = vehicle_.params().limits;
    if (speed_on_) {
      const double speed = f.velocity.norm();
      consider((speed - l.max_speed) / l.max_speed, Limit::kSpeed, -1, speed, l.max_speed);
    }
    if (rate_on_) {
      const double rate = s.omega_B.norm();
      consider((rate - l.max_body_rate) / l.max_body_rate, Limit::kBodyRate, -1, rate,
               l.max_body_rate);
    }
    if (tilt_on_) {
      const double tilt = std::acos(std::clamp(s.R_WB(2, 2), -1.0, 1.0));
      consider(tilt - l.max_tilt, Limit::kTilt, -1, tilt, l.max_tilt);
    }
    for (int i = 0; i < vehicle_.rotor_count(); ++i) {
      const double F = s.rotor_forces[i];
      const double scale = force_scale_[static_cast<std::size_t>(i)];
      consider((F - vehicle_.force_max()[i]) / scale, Limit::kRotorForceMax, i, F,
               vehicle_.force_max()[i]);
      consider((vehicle_.force_min()[i] - F) / scale, Limit::kRotorForceMin, i, F,
               vehicle_.force_min()[i]);
    }
    return worst;
  }

 private:
  const model::Vehicle& vehicle_;
  const FeasibilityOptions& options_;
  bool speed_on_ = false, rate_on_ = false, tilt_on_ = false;
  std::array<double, model::kMaxRotors> force_scale_{};
};

// tau^i over tau in [-h, h].
inline Interval power_box(int i, double h) {
  if (i == 0) return Interval(1.0);
  const double p = std::pow(h, i);
  return (i % 2 == 1) ? Interval{-p, p} : Interval{0.0, p};
}

// Depth-first bisection over one source (see the header for the argument).
template <class Source>
class Search {
 public:
  Search(const Source& source, const Limits& limits, const FeasibilityOptions& options,
         double time_unit, FeasibilityReport& report)
      : source_(source), limits_(limits), options_(options), report_(report) {
    // time_unit: seconds of flight per unit of the source's own clock (alpha).
    resolution_ = options.time_resolution / time_unit;
    floor_ = resolution_ / 1024.0;
  }

  // True when the search must stop (a violation with stop_at_first, or the budget).
  bool visit(int piece, double a, double b) {
    if (report_.enclosures >= options_.max_enclosures) {
      report_.complete = false;
      return true;
    }
    ++report_.enclosures;
    Singularity singular = Singularity::kNone;
    const double excess = limits_.enclosure_excess(source_.enclose(piece, a, b), singular);
    if (excess <= options_.tolerance) return false;
    const double width = b - a;
    if (width <= resolution_) {
      const double ts[3] = {a, 0.5 * (a + b), b};
      bool violated = false;
      for (double t : ts) {
        Violation v;
        ++report_.samples;
        const double e = limits_.sample_excess(source_.point(piece, t), v);
        if (e > options_.tolerance) {
          if (!violated && !report_.first) report_.first = v;
          if (e > worst_) {
            worst_ = e;
            report_.worst = v;
          }
          violated = true;
          report_.feasible = false;
          if (options_.stop_at_first) return true;
        }
      }
      if (violated) return false;
      if (width <= floor_ && singular != Singularity::kNone) {
        // The samples step over a singular point the enclosure cannot exclude: thrust (or
        // b3 x c) comes within the enclosure's width of zero, where the attitude turns over
        // in less than the floor width (body rates ~ |j| / |t| unbounded). A violation.
        Violation v;
        v.time = source_.point(piece, 0.5 * (a + b)).time;
        v.limit = Limit::kSingular;
        v.singularity = singular;
        if (!report_.first) report_.first = v;
        report_.worst = v;
        worst_ = std::numeric_limits<double>::infinity();
        report_.feasible = false;
        return options_.stop_at_first;
      }
      if (width <= floor_) {
        report_.unresolved_excess = std::max(report_.unresolved_excess, excess);
        return false;
      }
    }
    const double m = 0.5 * (a + b);
    return visit(piece, a, m) || visit(piece, m, b);
  }

 private:
  const Source& source_;
  const Limits& limits_;
  const FeasibilityOptions& options_;
  FeasibilityReport& report_;
  double resolution_ = 0.0, floor_ = 0.0;
  double worst_ = -std::numeric_limits<double>::infinity();
};

template <class Source>
FeasibilityReport run_search(const Source& source, const model::Vehicle& vehicle,
                             const FeasibilityOptions& options, double time_unit) {
  if (!(options.time_resolution > 0.0) || !std::isfinite(options.time_resolution)) {
    throw InputError("time_resolution", "must be positive and finite");
  }
  if (!(options.tolerance >= 0.0)) throw InputError("tolerance", "must be non-negative");
  FeasibilityReport report;
  const Limits limits(vehicle, options);
  Search<Source> search(source, limits, options, time_unit, report);
  for (int i = 0; i < source.pieces(); ++i) {
    if (search.visit(i, source.start(i), source.end(i))) break;
  }
  return report;
}

// A piecewise polynomial flown alpha times slower: pieces enclosed exactly by Taylor
// expansion at the midpoint (a polynomial equals its finite Taylor series).
class PolynomialSource {
 public:
  PolynomialSource(const trajectory::PiecewisePolynomial& p, double alpha)
      : p_(p),
        alpha_(alpha),
        dim_(p.dimension()),
        degree_(p.degree()),
        buffer_(static_cast<std::size_t>((std::max(p.degree(), 5) + 1) * p.dimension())) {
    if (p.empty()) throw InputError("trajectory", "has no pieces");
    if (dim_ != 3 && dim_ != 4) {
      throw InputError("trajectory", "must have 3 or 4 dimensions, has " + std::to_string(dim_));
    }
    if (!(alpha > 0.0) || !std::isfinite(alpha)) {
      throw InputError("time_scale", "must be positive and finite");
    }
  }
  int pieces() const { return p_.piece_count(); }
  double start(int i) const { return p_.breakpoints()[static_cast<std::size_t>(i)]; }
  double end(int i) const { return p_.breakpoints()[static_cast<std::size_t>(i) + 1]; }

  Enclosure enclose(int, double a, double b) const {
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    p_.evaluate_derivatives(m, degree_, buffer_.data());
    const auto box = [&](int derivative, int axis) {
      Interval sum(0.0);
      double factorial = 1.0;
      for (int i = 0; derivative + i <= degree_; ++i) {
        if (i > 0) factorial *= i;
        const double c = buffer_[static_cast<std::size_t>((derivative + i) * dim_ + axis)];
        sum = sum + (c / factorial) * power_box(i, h);
      }
      return (1.0 / std::pow(alpha_, derivative)) * sum;
    };
    Enclosure e;
    IVec* const v[4] = {&e.velocity, &e.acceleration, &e.jerk, &e.snap};
    for (int k = 0; k < 4; ++k) *v[k] = IVec{box(k + 1, 0), box(k + 1, 1), box(k + 1, 2)};
    for (int k = 0; k < 3; ++k)
      e.yaw[static_cast<std::size_t>(k)] = dim_ == 4 ? box(k, 3) : Interval(0.0);
    return e;
  }

  FlatOutput point(int i, double u) const {
    // The piece's own polynomial at its end (not the next piece's), for discontinuous
    // higher derivatives at breakpoints.
    const double clamped = std::min(u, std::nextafter(end(i), start(i)));
    FlatOutput f = sample_flat_output(p_, clamped);
    f.time = alpha_ * u;
    double s = 1.0;
    Vector3d* const v[6] = {&f.position, &f.velocity, &f.acceleration,
                            &f.jerk,     &f.snap,     &f.crackle};
    for (int k = 0; k < 6; ++k, s /= alpha_) *v[k] *= s;
    f.yaw_rate /= alpha_;
    f.yaw_acceleration /= alpha_ * alpha_;
    f.yaw_jerk /= alpha_ * alpha_ * alpha_;
    return f;
  }

 private:
  const trajectory::PiecewisePolynomial& p_;
  double alpha_;
  int dim_, degree_;
  mutable std::vector<double> buffer_;
};

// A callable with bounds on crackle and yaw jerk: Taylor polynomials at the midpoint plus
// Lagrange remainders.
class CallableSource {
 public:
  CallableSource(const FlatTrajectory& f, double duration, const DerivativeBounds& bounds)
      : f_(f), duration_(duration), bounds_(bounds) {
    if (!f) throw InputError("trajectory", "is empty");
    if (!(duration > 0.0) || !std::isfinite(duration)) {
      throw InputError("duration", "must be positive and finite");
    }
    if (!(bounds.max_crackle >= 0.0) || !std::isfinite(bounds.max_crackle)) {
      throw InputError("max_crackle", "must be a finite bound >= 0");
    }
    if (!(bounds.max_yaw_jerk >= 0.0) || !std::isfinite(bounds.max_yaw_jerk)) {
      throw InputError("max_yaw_jerk", "must be a finite bound >= 0");
    }
  }
  int pieces() const { return 1; }
  double start(int) const { return 0.0; }
  double end(int) const { return duration_; }

  Enclosure enclose(int, double a, double b) const {
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    const FlatOutput f = f_(m);
    const Interval t1 = power_box(1, h), t2 = power_box(2, h), t3 = power_box(3, h);
    const double M = bounds_.max_crackle, Y = bounds_.max_yaw_jerk;
    const auto remainder = [](double bound, double h_power, double factorial) {
      return Interval{-bound * h_power / factorial, bound * h_power / factorial};
    };
    const auto axis = [&](int d) {
      const double v = f.velocity[d], acc = f.acceleration[d], j = f.jerk[d], s = f.snap[d];
      std::array<Interval, 4> out;
      out[0] =
          Interval(v) + acc * t1 + (j / 2) * t2 + (s / 6) * t3 + remainder(M, h * h * h * h, 24);
      out[1] = Interval(acc) + j * t1 + (s / 2) * t2 + remainder(M, h * h * h, 6);
      out[2] = Interval(j) + s * t1 + remainder(M, h * h, 2);
      out[3] = Interval(s) + remainder(M, h, 1);
      return out;
    };
    const auto x = axis(0), y = axis(1), z = axis(2);
    Enclosure e;
    e.velocity = {x[0], y[0], z[0]};
    e.acceleration = {x[1], y[1], z[1]};
    e.jerk = {x[2], y[2], z[2]};
    e.snap = {x[3], y[3], z[3]};
    e.yaw[0] = Interval(f.yaw) + f.yaw_rate * t1 + (f.yaw_acceleration / 2) * t2 +
               remainder(Y, h * h * h, 6);
    e.yaw[1] = Interval(f.yaw_rate) + f.yaw_acceleration * t1 + remainder(Y, h * h, 2);
    e.yaw[2] = Interval(f.yaw_acceleration) + remainder(Y, h, 1);
    return e;
  }

  FlatOutput point(int, double t) const {
    FlatOutput f = f_(t);
    f.time = t;
    return f;
  }

 private:
  const FlatTrajectory& f_;
  double duration_;
  DerivativeBounds bounds_;
};

}  // namespace

FeasibilityReport check_feasibility(const FlatTrajectory& trajectory, double duration,
                                    const DerivativeBounds& bounds, const model::Vehicle& vehicle,
                                    const FeasibilityOptions& options) {
  const CallableSource source(trajectory, duration, bounds);
  return run_search(source, vehicle, options, 1.0);
}

FeasibilityReport check_feasibility(const trajectory::PiecewisePolynomial& trajectory,
                                    const model::Vehicle& vehicle,
                                    const FeasibilityOptions& options, double time_scale) {
  const PolynomialSource source(trajectory, time_scale);
  return run_search(source, vehicle, options, time_scale);
}

}  // namespace flatflight::flatness

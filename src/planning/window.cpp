#include "flatflight/planning/window.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "text.hpp"

namespace flatflight::planning {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_positive(double v, const std::string& field, bool allow_zero = false) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
    throw InputError(
        field, allow_zero ? "must be a non-negative number (m)" : "must be a positive number (m)");
  }
}

// One attitude for the passage, evaluated: the passage's attitude, thrust and clearances.
struct Candidate {
  bool valid = false;
  double tau = 0.0;   // u1 / m
  double t_m2 = 0.0;  // the largest t^2 the box spends in the frame
  WindowPassage p;
  double score() const { return valid ? p.predicted_clearance : -1e300; }
};

struct Setup {
  WindowFrame frame;
  Vector3d u = Vector3d::UnitZ();  // upright in the window's plane
  double yaw = 0.0;
  double max_tilt = 0.0;
  VehicleShape shape;
};

// Time from the crossing at which the normal coordinate v t + a_n t^2 / 2 reaches `target`
// on the branch through t = 0 (NaN when the vehicle turns back first).
double time_to(double target, double v, double a_n) {
  const double disc = v * v + 2.0 * a_n * target;
  if (!(disc > 0.0)) return kNaN;
  return 2.0 * target / (v + std::sqrt(disc));
}

Setup setup_for(const Window& window, const model::Vehicle& vehicle,
                const WindowPassageOptions& options) {
  Setup s;
  s.frame = window_frame(window);
  s.shape = vehicle_shape(vehicle);
  const Vector3d e3 = Vector3d::UnitZ();
  const Vector3d& n = s.frame.n;
  const Vector3d up = e3 - e3.dot(n) * n;
  if (up.norm() < 1e-3) {
    throw InputError("window.normal",
                     "must not be vertical: the passage rolls the vehicle about the normal");
  }
  s.u = up.normalized();
  s.yaw = std::atan2(n.y(), n.x());
  if (!std::isfinite(options.max_tilt) || !(options.max_tilt > 0.0)) {
    throw InputError("window.max_tilt", "must be a positive angle (rad)");
  }
  s.max_tilt = std::min(options.max_tilt, vehicle.params().limits.max_tilt);
  return s;
}

Candidate evaluate(const Setup& s, const Window& w, const model::Vehicle& vehicle, double phi,
                   bool level, double speed) {
  Candidate c;
  WindowPassage& p = c.p;
  p.speed = speed;
  p.roll = phi;
  p.yaw = s.yaw;
  p.level_thrust = level;
  const WindowFrame& f = s.frame;
  const Vector3d e3 = Vector3d::UnitZ();
  const Vector3d b3 = std::cos(phi) * s.u + std::sin(phi) * f.n.cross(s.u);
  p.thrust_direction = b3;
  p.tilt = std::acos(std::clamp(b3.dot(e3), -1.0, 1.0));
  if (p.tilt > s.max_tilt) return c;
  const double g = vehicle.gravity();
  if (level) {
    c.tau = g / b3.dot(e3);
  } else {
    const double bs = b3.dot(f.s);
    if (std::abs(bs) < 1e-6) return c;
    c.tau = g * e3.dot(f.s) / bs;
  }
  if (!(c.tau > 1e-6 * g) || !std::isfinite(c.tau)) return c;
  p.thrust = vehicle.mass() * c.tau;
  p.acceleration = c.tau * b3 - g * e3;
  // The flatness construction of R_WB from the thrust vector a + g e3 and the yaw.
  if (flatness::body_frame(p.acceleration + g * e3, flatness::Heading(s.yaw), p.attitude) !=
      flatness::Singularity::kNone) {
    return c;
  }
  const OrientedBox box{Vector3d::Zero(), p.attitude, s.shape.box_half_extents};
  p.short_clearance = 0.5 * w.short_side - box.support_radius(f.s);
  p.long_clearance = 0.5 * w.long_side - box.support_radius(f.l);
  const double depth = 0.5 * w.thickness + box.support_radius(f.n);
  const double a_n = p.acceleration.dot(f.n);
  const double t_in = time_to(-depth, speed, a_n), t_out = time_to(depth, speed, a_n);
  if (!std::isfinite(t_in) || !std::isfinite(t_out)) return c;
  c.t_m2 = std::max(t_in * t_in, t_out * t_out);
  p.drift_short = 0.5 * std::abs(p.acceleration.dot(f.s)) * c.t_m2;
  p.drift_long = 0.5 * std::abs(p.acceleration.dot(f.l)) * c.t_m2;
  p.predicted_clearance =
      std::min(p.short_clearance - 0.5 * p.drift_short, p.long_clearance - 0.5 * p.drift_long);
  c.valid = true;
  return c;
}

// The roll (and thrust choice) with the largest predicted clearance at this speed.
Candidate best_roll(const Setup& s, const Window& w, const model::Vehicle& vehicle, double speed) {
  constexpr int kScan = 360;
  const double pi = std::numbers::pi;
  Candidate best;
  for (int level = 0; level <= 1; ++level) {
    Candidate local;
    int best_k = -1;
    for (int k = 0; k <= kScan; ++k) {
      const double phi = -0.5 * pi + pi * k / kScan;
      const Candidate c = evaluate(s, w, vehicle, phi, level != 0, speed);
      if (c.score() > local.score()) {
        local = c;
        best_k = k;
      }
    }
    if (best_k < 0) continue;
    // Golden-section refinement on the bracket around the best sample.
    const double step = pi / kScan;
    double lo = local.p.roll - step, hi = local.p.roll + step;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    const auto value = [&](double phi) {
      return evaluate(s, w, vehicle, phi, level != 0, speed).score();
    };
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = value(x1), f2 = value(x2);
    for (int it = 0; it < 60; ++it) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + r * (hi - lo);
        f2 = value(x2);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - r * (hi - lo);
        f1 = value(x1);
      }
    }
    const Candidate refined = evaluate(s, w, vehicle, 0.5 * (lo + hi), level != 0, speed);
    if (refined.score() > local.score()) local = refined;
    if (local.score() > best.score()) best = local;
  }
  return best;
}

// Throws the impassable errors for the best attitude without drift.
void require_passable(const Setup& s, const Window& w, const model::Vehicle& vehicle,
                      const WindowPassageOptions& options) {
  const double h = 2.0 * s.shape.box_half_extents.z();
  if (w.short_side <= h) {
    throw InputError("window.short_side", "impassable: the opening's short side " +
                                              detail::mm(w.short_side) +
                                              " is not more than the vehicle's body height " +
                                              detail::mm(h) + ", so no attitude passes");
  }
  const Candidate c = best_roll(s, w, vehicle, 1e9);  // no time in the frame: no drift
  if (!c.valid) {
    throw InputError("window.short_side", "impassable: no roll within the tilt limit " +
                                              detail::degrees(s.max_tilt) +
                                              " holds a thrust that passes the opening");
  }
  if (c.p.predicted_clearance < options.gap) {
    const bool short_binds = c.p.short_clearance <= c.p.long_clearance;
    throw InputError(
        short_binds ? "window.short_side" : "window.long_side",
        "impassable: the vehicle's box (" + detail::mm(2.0 * s.shape.box_half_extents.x()) + " x " +
            detail::mm(2.0 * s.shape.box_half_extents.y()) + " x " + detail::mm(h) +
            ") keeps at best " +
            detail::mm(short_binds ? c.p.short_clearance : c.p.long_clearance) + " per side " +
            (short_binds ? "across the short side " + detail::mm(w.short_side)
                         : "along the long side " + detail::mm(w.long_side)) +
            " (rolled " + detail::degrees(c.p.roll) + ", rolls up to a tilt of " +
            detail::degrees(s.max_tilt) + " considered), less than the required gap " +
            detail::mm(options.gap));
  }
}

}  // namespace

WindowFrame window_frame(const Window& window) {
  if (!window.centre.allFinite()) throw InputError("window.centre", "must be finite numbers");
  if (!window.normal.allFinite() || !(window.normal.norm() > 0.0)) {
    throw InputError("window.normal", "must be a non-zero vector");
  }
  if (!window.long_axis.allFinite() || !(window.long_axis.norm() > 0.0)) {
    throw InputError("window.long_axis", "must be a non-zero vector");
  }
  WindowFrame f;
  f.n = window.normal.normalized();
  const Vector3d l = window.long_axis.normalized();
  const double cosine = l.dot(f.n);
  if (std::abs(cosine) > 1e-3) {
    throw InputError("window.long_axis",
                     "must be perpendicular to the normal (they are " +
                         detail::degrees(std::acos(std::clamp(cosine, -1.0, 1.0))) + " apart)");
  }
  f.l = (l - cosine * f.n).normalized();
  f.s = f.n.cross(f.l);
  require_positive(window.short_side, "window.short_side");
  require_positive(window.long_side, "window.long_side");
  if (window.long_side < window.short_side) {
    throw InputError("window.long_side", "must be at least the short side (" +
                                             detail::mm(window.long_side) + " < " +
                                             detail::mm(window.short_side) + ")");
  }
  require_positive(window.thickness, "window.thickness", true);
  require_positive(window.frame_width, "window.frame_width");
  Matrix3d axes;
  axes.col(0) = f.l;
  axes.col(1) = f.s;
  axes.col(2) = f.n;
  const double L = window.long_side, S = window.short_side, w = window.thickness,
               fw = window.frame_width;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    OrientedBox& along = f.bars[static_cast<std::size_t>(side)];
    along.centre = window.centre + sign * (0.5 * S + 0.5 * fw) * f.s;
    along.axes = axes;
    along.half_extents = Vector3d(0.5 * L + fw, 0.5 * fw, 0.5 * w);
    OrientedBox& across = f.bars[static_cast<std::size_t>(2 + side)];
    across.centre = window.centre + sign * (0.5 * L + 0.5 * fw) * f.l;
    across.axes = axes;
    across.half_extents = Vector3d(0.5 * fw, 0.5 * S, 0.5 * w);
  }
  return f;
}

WindowPassage design_window_passage(const Window& window, const model::Vehicle& vehicle,
                                    double speed, double clearance, double handover_extra,
                                    const WindowPassageOptions& options) {
  const Setup s = setup_for(window, vehicle, options);
  if (!std::isfinite(speed) || !(speed > 0.0)) {
    throw InputError("window.speed", "must be a positive number (m/s)");
  }
  require_passable(s, window, vehicle, options);
  const Candidate c = best_roll(s, window, vehicle, speed);
  if (c.score() < options.gap) {
    throw InputError("window.speed",
                     "at " + detail::speed(speed) + " the drift in the frame leaves " +
                         detail::mm(c.valid ? c.p.predicted_clearance : 0.0) +
                         ", less than the gap " + detail::mm(options.gap) + ": pass faster");
  }
  const WindowFrame& f = s.frame;
  WindowPassage p = c.p;
  const Vector3d& a = p.acceleration;
  // Centre the drift a t^2 / 2 (t^2 up to t_m2) in the opening.
  p.crossing = window.centre - 0.25 * c.t_m2 * (a.dot(f.s) * f.s + a.dot(f.l) * f.l);
  p.crossing_velocity = speed * f.n;
  p.handover = std::max(clearance, s.shape.box_circumradius() + options.gap) + handover_extra;
  const double depth = 0.5 * window.thickness + p.handover;
  const double a_n = a.dot(f.n);
  p.entry_time = time_to(-depth, speed, a_n);
  p.exit_time = time_to(depth, speed, a_n);
  if (!std::isfinite(p.entry_time) || !std::isfinite(p.exit_time)) {
    throw InputError("window.speed",
                     detail::speed(speed) + " is too slow to cross a window this steep");
  }
  p.entry = p.position(p.entry_time);
  p.exit = p.position(p.exit_time);
  p.entry_velocity = p.crossing_velocity + a * p.entry_time;
  p.exit_velocity = p.crossing_velocity + a * p.exit_time;
  if (!std::isfinite(options.approach_acceleration) || !(options.approach_acceleration > 0.0)) {
    throw InputError("window.approach_acceleration", "must be a positive number (m/s^2)");
  }
  const auto run = [&](const Vector3d& velocity, double& duration) {
    const double v = velocity.norm();
    const double d = std::max(options.min_approach, v * v / (2.0 * options.approach_acceleration));
    duration = 2.0 * d / v;
    return d * velocity / v;
  };
  p.approach = p.entry - run(p.entry_velocity, p.approach_duration);
  p.recovery = p.exit + run(p.exit_velocity, p.recovery_duration);
  return p;
}

std::vector<double> window_speeds(const Window& window, const model::Vehicle& vehicle,
                                  const WindowPassageOptions& options) {
  const Setup s = setup_for(window, vehicle, options);
  require_passable(s, window, vehicle, options);
  if (options.speed > 0.0) return {options.speed};
  const double fastest = std::min(options.max_speed, vehicle.params().limits.max_speed);
  const double still = best_roll(s, window, vehicle, 1e9).score();
  std::vector<double> good;
  std::vector<std::pair<double, double>> rest;  // (predicted, speed)
  for (double v : {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) {
    if (v > fastest) break;
    const Candidate c = best_roll(s, window, vehicle, v);
    if (c.score() < options.gap) continue;
    if (c.score() >= 0.8 * still) {
      good.push_back(v);
    } else {
      rest.push_back({c.score(), v});
    }
  }
  std::sort(rest.begin(), rest.end(), [](const auto& x, const auto& y) { return x > y; });
  for (const auto& r : rest) good.push_back(r.second);
  if (good.empty()) {
    throw InputError("window.long_side",
                     "impassable: at every speed up to " + detail::speed(fastest) +
                         " the drift along the long side while the vehicle is in the frame "
                         "leaves less than the gap " +
                         detail::mm(options.gap));
  }
  return good;
}

std::vector<ConvexObstacle> window_obstacles(const Window& window, const model::Vehicle& vehicle,
                                             double clearance,
                                             const WindowPassageOptions& options) {
  const WindowFrame f = window_frame(window);
  const VehicleShape shape = vehicle_shape(vehicle);
  const double inflation = std::max(clearance, shape.box_circumradius() + options.gap);
  std::vector<ConvexObstacle> out;
  for (std::size_t i = 0; i < f.bars.size(); ++i) {
    out.push_back(make_obstacle(f.bars[i], inflation, "window.bars[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace flatflight::planning

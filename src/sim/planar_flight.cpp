#include "planar_flight.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "flatflight/control/basin.hpp"
#include "flatflight/control/planar.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/planar.hpp"

namespace flatflight::sim::detail {
namespace {

using Eigen::Vector2d;
using K = ReferenceSpec::Kind;

std::string vehicle_field(std::size_t i) {
  return "vehicles[" + std::to_string(i) + "]";
}

// The y-z part of a flat output; x (required 0) and yaw (planar vehicles have none) dropped.
control::PlanarReference planar_part(const flatness::FlatOutput& f) {
  control::PlanarReference r;
  r.flat.time = f.time;
  r.flat.position = f.position.tail<2>();
  r.flat.velocity = f.velocity.tail<2>();
  r.flat.acceleration = f.acceleration.tail<2>();
  r.flat.jerk = f.jerk.tail<2>();
  r.flat.snap = f.snap.tail<2>();
  return r;
}

// A trajectory's reference at t, held (at rest) at its end, as the 3D runner holds it.
control::PlanarReference trajectory_reference(const trajectory::PiecewisePolynomial& traj,
                                              double t) {
  const double end = traj.total_duration();
  const flatness::FlatOutput f = flatness::sample_flat_output(traj, std::clamp(t, 0.0, end));
  if (t < end) return planar_part(f);
  const control::PlanarReference held = planar_part(f);
  return control::PlanarReference::hover(held.flat.position.x(), held.flat.position.y());
}

std::function<control::PlanarReference(double)> make_reference(const ReferenceSpec& r,
                                                               const planning::Plan* plan) {
  switch (r.kind) {
    case K::kHover: {
      const auto ref = control::PlanarReference::hover(r.position.y(), r.position.z());
      return [ref](double) { return ref; };
    }
    case K::kTrajectory: {
      const trajectory::PiecewisePolynomial traj = r.trajectory;
      return [traj](double t) { return trajectory_reference(traj, t); };
    }
    case K::kPlan: {
      const trajectory::PiecewisePolynomial traj = plan->trajectory;
      return [traj](double t) { return trajectory_reference(traj, t); };
    }
    case K::kAnalytic: {
      const flatness::SinusoidalReference a = r.analytic;
      const double end = r.analytic_duration;
      return [a, end](double t) {
        if (end > 0.0 && t >= end) {
          const Eigen::Vector3d p = a.at(end).position;
          return control::PlanarReference::hover(p.y(), p.z());
        }
        return planar_part(a.at(t));
      };
    }
    case K::kAttitude:
    case K::kWindowPassage:
      break;  // refused by validate_planar
  }
  return [](double) { return control::PlanarReference{}; };
}

// The 3D state of a planar one: position (0, y, z), R = Rx(phi), omega_B = (phi', 0, 0).
model::State lifted(const model::PlanarVehicleState& s) {
  model::State out;
  out.position = Eigen::Vector3d(0.0, s.body.y, s.body.z);
  out.velocity = Eigen::Vector3d(0.0, s.body.y_dot, s.body.z_dot);
  out.R_WB = Eigen::AngleAxisd(s.body.phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  out.omega_B = Eigen::Vector3d(s.body.phi_dot, 0.0, 0.0);
  out.rotor_speeds = s.rotor_speeds;
  return out;
}

model::PlanarVehicleState planar_start(const VehicleSpec& spec, const model::PlanarVehicle& v) {
  model::PlanarVehicleState s =
      model::planar_hover_state(v, spec.start.position.y(), spec.start.position.z());
  s.body.y_dot = spec.start.velocity.y();
  s.body.z_dot = spec.start.velocity.z();
  s.body.phi = std::atan2(spec.start.R_WB(2, 1), spec.start.R_WB(1, 1));
  s.body.phi_dot = spec.start.omega_B.x();
  return s;
}

bool off_plane(const Eigen::Vector3d& v) {
  return v.x() != 0.0;
}

void check_reference(const ReferenceSpec& r, const std::string& field, const std::string& src) {
  switch (r.kind) {
    case K::kHover:
      if (off_plane(r.position))
        throw InputError(field + ".hover.position", "a planar vehicle flies at x = 0", src);
      break;
    case K::kTrajectory: {
      const trajectory::PiecewisePolynomial& t = r.trajectory;
      if (t.dimension() < 3)
        throw InputError(field + ".trajectory", "needs x, y, z (x = 0 for a planar vehicle)", src);
      for (int piece = 0; piece < t.piece_count(); ++piece) {
        for (int power = 0; power <= t.degree(); ++power) {
          for (int dim = 0; dim < t.dimension(); ++dim) {
            if ((dim == 0 || dim == 3) && t.coefficient(piece, dim, power) != 0.0)
              throw InputError(field + ".trajectory",
                               std::string("a planar vehicle's trajectory has ") +
                                   (dim == 0 ? "x" : "yaw") + " = 0 throughout",
                               src);
          }
        }
      }
      break;
    }
    case K::kAnalytic:
      if (r.analytic.offset[0] != 0.0 || !r.analytic.terms[0].empty() ||
          r.analytic.offset[3] != 0.0 || !r.analytic.terms[3].empty() || r.analytic.yaw_rate != 0.0)
        throw InputError(field + ".analytic",
                         "the analytic reference '" + r.analytic.name +
                             "' leaves the y-z plane (x or yaw not 0)",
                         src);
      break;
    case K::kPlan:
      break;
    case K::kAttitude:
    case K::kWindowPassage:
      throw InputError(field, "a planar vehicle tracks hover, a trajectory, analytic or its plan",
                       src);
  }
}

}  // namespace

bool is_planar(const Scenario& sc) {
  return !sc.vehicles.empty() && sc.vehicles.front().model == VehicleModel::kPlanar;
}

void validate_planar(const Scenario& sc) {
  bool any = false, all = true;
  for (const VehicleSpec& v : sc.vehicles) {
    any = any || v.model == VehicleModel::kPlanar;
    all = all && v.model == VehicleModel::kPlanar;
  }
  if (!any) return;
  const std::string& src = sc.source;
  if (!all) throw InputError("vehicles", "planar and 3d vehicles do not fly in one scenario", src);
  if (!sc.impulses.empty())
    throw InputError("disturbances.impulses", "planar vehicles take no impulses", src);
  if (sc.world.obstacles || !sc.world.windows.empty())
    throw InputError("world", "planar vehicles fly without obstacles or windows", src);
  if (sc.world.ground)
    throw InputError("world.ground", "planar vehicles take no part in contact: give ground: false",
                     src);
  // The planar model carries no drag: a wind would be silently ignored.
  if (!sc.wind.calm())
    throw InputError("disturbances.wind", "planar vehicles fly without wind (no drag model)", src);
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const VehicleSpec& v = sc.vehicles[i];
    const std::string f = vehicle_field(i);
    if (v.drag) throw InputError(f + ".drag", "a planar vehicle has no drag model", src);
    try {
      (void)model::planar_vehicle(v.params);
    } catch (const InputError& e) {
      throw InputError(f + ".preset", "as a planar vehicle: " + std::string(e.what()), src);
    }
    if (!v.phases.empty())
      throw InputError(f + ".phases", "a planar vehicle flies one controller on one reference",
                       src);
    using T = ScenarioControllerType;
    if (v.controller.type == T::kAttitude)
      throw InputError(f + ".controller.type", "a planar vehicle flies geometric or hover", src);
    if (v.controller.motor_lag_compensation)
      throw InputError(f + ".controller.motor_lag_compensation", "not for a planar vehicle", src);
    const model::State& s = v.start;
    const Eigen::Matrix3d& R = s.R_WB;
    if (off_plane(s.position))
      throw InputError(f + ".start.position", "a planar vehicle starts at x = 0", src);
    if (off_plane(s.velocity))
      throw InputError(f + ".start.velocity", "a planar vehicle has no x velocity", src);
    if (s.omega_B.y() != 0.0 || s.omega_B.z() != 0.0)
      throw InputError(f + ".start.omega", "a planar vehicle turns about x only", src);
    if (std::abs(R(0, 0) - 1.0) > 1e-12)
      throw InputError(f + ".start.attitude", "a planar vehicle's attitude is a roll about x", src);
    if (v.plan) {
      if (v.plan->window >= 0)
        throw InputError(f + ".plan.window", "planar vehicles pass no windows", src);
      for (std::size_t k = 0; k < v.plan->waypoints.size(); ++k) {
        const planning::PlanningWaypoint& w = v.plan->waypoints[k];
        if (off_plane(w.position) || (w.velocity && off_plane(*w.velocity)) ||
            (w.thrust_direction && off_plane(*w.thrust_direction)))
          throw InputError(f + ".plan.waypoints[" + std::to_string(k) + "]",
                           "a planar vehicle's waypoints lie at x = 0", src);
      }
    }
    check_reference(v.reference, f + ".reference", src);
  }
}

Result fly_planar(const Scenario& sc, const std::vector<const planning::Plan*>& plans,
                  const std::vector<std::string>& names,
                  const std::function<void(double)>& progress, std::vector<double>& min_altitude) {
  const double dt = sc.settings.physics_dt;
  const long steps = std::max(1L, std::lround(sc.settings.duration / dt));
  // As sim::simulate: a log period longer than the run logs t = 0 only.
  const double log_period_steps = 1.0 / (sc.settings.log_rate * dt);
  const long log_every = log_period_steps > static_cast<double>(steps)
                             ? steps + 1
                             : std::max(1L, std::lround(log_period_steps));
  // The divergence bounds of the 3D simulator's defaults (sim::Options).
  const Options bounds;
  Result result;
  min_altitude.assign(sc.vehicles.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const VehicleSpec& spec = sc.vehicles[i];
    const std::string field = vehicle_field(i);
    const model::PlanarVehicle v = model::planar_vehicle(spec.params);
    const double ratio = 1.0 / (spec.control_rate * dt);
    const long per_control = std::lround(ratio);
    if (per_control < 1 || std::abs(ratio - static_cast<double>(per_control)) > 1e-9 * ratio)
      throw InputError(field + ".controller.rate",
                       "its period is not a whole number of physics steps", sc.source);
    if (spec.reference.kind == K::kPlan && !plans[i])
      throw InputError(field + ".reference", "target plan: the vehicle has no plan", sc.source);
    const auto reference = make_reference(spec.reference, plans[i]);
    // The gains: y, z of the position and velocity gains, the roll ones of the attitude.
    const ControllerSpec& c = spec.controller;
    const bool hover = c.type == ScenarioControllerType::kHover;
    control::PlanarGains gains;
    gains.position = (hover ? c.hover_gains.position : c.gains.position).tail<2>();
    gains.velocity = (hover ? c.hover_gains.velocity : c.gains.velocity).tail<2>();
    gains.attitude = hover ? c.hover_gains.angle.x() : c.gains.attitude.x();
    gains.rate = hover ? c.hover_gains.rate.x() : c.gains.rate.x();
    const control::PlanarGeometricController geometric(
        v, gains, {c.options.feed_forward, c.options.attitude_priority});
    const control::PlanarHoverController linear(v, gains, {false, c.hover_gains.attitude_priority});
    // The basin inequality of [Lee10] (control/basin.hpp) at the geometric law's R_c.
    control::GeometricGains basin_gains;
    basin_gains.attitude = Eigen::Vector3d::Constant(gains.attitude);
    basin_gains.rate = Eigen::Vector3d::Constant(gains.rate);

    model::PlanarVehicleState s = planar_start(spec, v);
    if (spec.start_on_reference) {
      flatness::PlanarFlatState fs;
      if (flatness::planar_flat_state(reference(0.0).flat, v.params, fs) ==
          flatness::Singularity::kNone) {
        s.body = fs.state;
        s.rotor_speeds =
            model::planar_speeds_from_forces(v, model::planar_mix(v, fs.input()).forces);
      }
    }
    Log& log = result.logs.emplace_back();
    log.vehicle_name = spec.name;
    log.rotor_count = 2;
    log.diagnostic_names = names;
    log.samples.reserve(static_cast<std::size_t>(steps / log_every + 2));
    const double radius = spec.params.radius;
    Vector2d setpoints = s.rotor_speeds;
    double next_progress = 0.0;
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (progress && t >= next_progress * sc.settings.duration) {
        const double n = static_cast<double>(sc.vehicles.size());
        progress(std::min(1.0, (static_cast<double>(i) + t / sc.settings.duration) / n));
        next_progress += 0.01 * n;
      }
      min_altitude[i] = std::min(min_altitude[i], s.body.z - radius);
      if (k % per_control == 0) {
        control::PlanarReference ref = reference(t);
        ref.flat.time = t;
        const model::PlanarInput u =
            hover ? linear.compute(s.body, ref) : geometric.compute(s.body, ref);
        setpoints = model::planar_speeds_from_forces(v, model::planar_mix(v, u).forces);
      }
      if (k % log_every == 0) {
        LogSample sample;
        sample.t = t;
        sample.state = lifted(s);
        const model::PlanarInput w =
            model::planar_input_from_forces(v, model::planar_forces_from_speeds(v, s.rotor_speeds));
        sample.wrench = Eigen::Vector4d(w.u1, w.u2, 0.0, 0.0);
        sample.rotor_setpoints = setpoints;
        log.samples.push_back(sample);
        const control::PlanarReference ref = reference(t);
        const control::PlanarGeometricOutput o = geometric.evaluate(s.body, ref);
        const Eigen::Vector3d r(0.0, ref.flat.position.x(), ref.flat.position.y());
        const Eigen::Vector3d rv(0.0, ref.flat.velocity.x(), ref.flat.velocity.y());
        const Eigen::Matrix3d R_c =
            Eigen::AngleAxisd(o.phi_c, Eigen::Vector3d::UnitX()).toRotationMatrix();
        const control::BasinMargins b =
            control::basin_margins(sample.state.R_WB, R_c, Eigen::Vector3d(o.rate_error, 0, 0),
                                   spec.params.inertia, basin_gains);
        for (const std::string& n : names) {
          double value = 0.0;  // phase (the only one) and yaw_ref
          if (n == "x_ref" || n == "y_ref" || n == "z_ref") value = r[n[0] - 'x'];
          if (n == "vx_ref" || n == "vy_ref" || n == "vz_ref") value = rv[n[1] - 'x'];
          if (n == "position_error") value = (sample.state.position - r).norm();
          if (n == "attitude_error") value = std::abs(o.attitude_error);
          if (n == "tracking_margin") value = b.tracking_rate_margin;
          if (n == "attitude_margin") value = b.attitude_rate_margin;
          log.diagnostics.push_back(value);
        }
      }
      if (k == steps) break;
      s = model::planar_vehicle_step(v, s, setpoints, dt);
      const model::State lifted_state = lifted(s);
      std::ostringstream why;
      const bool finite = lifted_state.position.allFinite() && lifted_state.velocity.allFinite() &&
                          std::isfinite(s.body.phi) && std::isfinite(s.body.phi_dot);
      if (!finite) {
        why << "the state is not finite (NaN or infinity)";
      } else if (lifted_state.position.norm() > bounds.max_position) {
        why << "|position| = " << lifted_state.position.norm() << " m exceeds "
            << bounds.max_position << " m";
      } else if (lifted_state.velocity.norm() > bounds.max_speed) {
        why << "|velocity| = " << lifted_state.velocity.norm() << " m/s exceeds "
            << bounds.max_speed << " m/s";
      } else if (std::abs(s.body.phi_dot) > bounds.max_body_rate) {
        why << "|omega| = " << std::abs(s.body.phi_dot) << " rad/s exceeds " << bounds.max_body_rate
            << " rad/s";
      }
      if (!why.str().empty()) {
        std::ostringstream ss;
        ss << "vehicle " << i << " (" << spec.name << ") diverged at t = " << t + dt
           << " s: " << why.str();
        if (!result.diverged) {
          result.diverged = true;
          result.divergence_time = t + dt;
          result.message = ss.str();
        }
        break;
      }
    }
    result.final_states.push_back(lifted(s));
  }
  return result;
}

}  // namespace flatflight::sim::detail

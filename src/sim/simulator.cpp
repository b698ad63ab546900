#include "flatflight/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "flatflight/error.hpp"

namespace flatflight::sim {
namespace {

long whole_steps(double period, double dt, const std::string& field) {
  const double ratio = period / dt;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio)) {
    std::ostringstream ss;
    ss << "period " << period << " s is not a whole number of physics steps of " << dt << " s";
    throw InputError(field, ss.str());
  }
  return static_cast<long>(rounded);
}

// Empty string when the state is fine, else what is wrong with it.
std::string divergence_reason(const model::State& s, const Options& o) {
  const bool finite = s.position.allFinite() && s.velocity.allFinite() && s.R_WB.allFinite() &&
                      s.omega_B.allFinite() && s.rotor_speeds.allFinite();
  std::ostringstream ss;
  if (!finite) {
    ss << "the state is not finite (NaN or infinity)";
  } else if (s.position.norm() > o.max_position) {
    ss << "|position| = " << s.position.norm() << " m exceeds " << o.max_position << " m";
  } else if (s.velocity.norm() > o.max_speed) {
    ss << "|velocity| = " << s.velocity.norm() << " m/s exceeds " << o.max_speed << " m/s";
  } else if (s.omega_B.norm() > o.max_body_rate) {
    ss << "|omega| = " << s.omega_B.norm() << " rad/s exceeds " << o.max_body_rate << " rad/s";
  }
  return ss.str();
}

struct Running {
  model::Integrator integrator;
  control::Reference hold;  // for an agent without a reference: its initial position
  model::State state;
  model::Command command;
  model::RotorSpeedCommand setpoints;
  long steps_per_control;
};

// The air over the step, evaluated at its middle (second order in the step for a
// time-varying gust held over it).
void add_wind(const Wind& wind, std::size_t agent, double t, model::Disturbance& d) {
  if (!wind.calm()) d.air_velocity_W += wind_velocity(wind, t);
  const AirDrag& drag = air_drag(wind, agent);
  d.air_drag_linear += drag.linear;
  d.air_drag_quadratic += drag.quadratic;
}

// The contact system, or none when no contact can happen (one vehicle, no ground).
std::optional<ContactSystem> make_contacts(const std::vector<Agent>& agents, const Options& o,
                                           long steps) {
  validate(ContactMaterial{o.restitution, o.friction}, "");
  validate(o.ground);
  validate(o.contact);
  if (!o.shapes.empty() && o.shapes.size() != agents.size()) {
    throw InputError("shapes", "has " + std::to_string(o.shapes.size()) + " entries for " +
                                   std::to_string(agents.size()) + " vehicles");
  }
  std::vector<ContactBody> bodies;
  bodies.reserve(agents.size());
  bool above_ground = true;
  double gravity = 0.0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const model::Vehicle& v = agents[i].vehicle;
    bodies.push_back(contact_body(
        v, o.shapes.empty() ? collision_shape(v.params()) : o.shapes[i]));
    const model::State& s = agents[i].initial;
    above_ground = above_ground &&
                   lowest_point(bodies.back().shape, s.position, s.R_WB) >= o.ground.height;
    gravity = std::max(gravity, v.gravity());
  }
  ContactWorld world;
  world.vehicle_contact = o.collisions && agents.size() > 1;
  world.vehicles = {o.restitution, o.friction};
  world.ground = o.ground.mode == GroundMode::kOn ||
                 (o.ground.mode == GroundMode::kAuto && above_ground);
  world.ground_height = o.ground.height;
  world.ground_material = {o.ground.restitution, o.ground.friction};
  world.solver = o.contact;
  if (!world.vehicle_contact && !world.ground) return std::nullopt;
  return ContactSystem(std::move(bodies), world, o.physics_dt, gravity, steps);
}

}  // namespace

Agent open_loop_agent(const model::Vehicle& vehicle, const model::State& initial,
                      const model::RotorVector& speeds, double control_rate) {
  Agent a{vehicle, initial, control::RotorSpeedHold(speeds), {}, control_rate, {}, {}, {}, {}};
  return a;
}

Result simulate(const std::vector<Agent>& agents, const Options& o) {
  require_finite(o.duration, "duration");
  require_finite(o.physics_dt, "physics_dt");
  require_finite(o.log_rate, "log_rate");
  if (!(o.duration > 0.0)) throw InputError("duration", "must be positive");
  if (!(o.physics_dt > 0.0)) throw InputError("physics_dt", "must be positive");
  if (o.log_rate < 0.0) throw InputError("log_rate", "must not be negative");
  if (agents.empty()) throw InputError("agents", "at least one vehicle is needed");

  const double dt = o.physics_dt;
  if (o.duration / dt > 1e12) {
    throw InputError("duration", "asks for more than 1e12 physics steps of " +
                                     format_number(dt) + " s");
  }
  const long steps = std::max(1L, std::lround(o.duration / dt));
  // A log period longer than the run logs t = 0 only (and never overflows lround).
  const double log_period_steps = o.log_rate > 0.0 ? 1.0 / (o.log_rate * dt) : 0.0;
  const long log_every =
      o.log_rate <= 0.0 ? 0L
      : log_period_steps > static_cast<double>(steps) ? steps + 1
                                                      : std::max(1L, std::lround(log_period_steps));
  if (log_every > 0 && static_cast<double>(steps) / static_cast<double>(log_every) > 1e8) {
    throw InputError("log_rate", "asks for more than 1e8 log samples per vehicle");
  }

  std::vector<Running> run;
  run.reserve(agents.size());
  Result result;
  result.logs.resize(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    const std::string field = "agents[" + std::to_string(i) + "]";
    require_finite(a.control_rate, field + ".control_rate");
    if (!(a.control_rate > 0.0)) throw InputError(field + ".control_rate", "must be positive");
    if (!a.controller && !a.sequencer) {
      throw InputError(field + ".controller", "no controller (nor sequencer) given");
    }
    if (a.initial.rotor_speeds.size() != a.vehicle.rotor_count()) {
      throw InputError(field + ".initial.rotor_speeds",
                       "has " + std::to_string(a.initial.rotor_speeds.size()) +
                           " entries for a vehicle with " +
                           std::to_string(a.vehicle.rotor_count()) + " rotors");
    }
    run.push_back(Running{model::Integrator(a.vehicle, dt),
                          control::Reference::hover(a.initial.position), a.initial, {}, {},
                          whole_steps(1.0 / a.control_rate, dt, field + ".control_rate")});
    Log& log = result.logs[i];
    log.vehicle_name = a.vehicle.name();
    log.rotor_count = a.vehicle.rotor_count();
    log.diagnostic_names = a.diagnostic_names;
    if (log_every > 0) log.samples.reserve(static_cast<std::size_t>(steps / log_every + 2));
  }
  std::vector<Impulse> impulses = o.impulses;
  std::stable_sort(impulses.begin(), impulses.end(),
                   [](const Impulse& x, const Impulse& y) { return x.time < y.time; });
  for (const Impulse& imp : impulses) {
    if (imp.agent < 0 || imp.agent >= static_cast<int>(agents.size())) {
      throw InputError("impulses.agent", "no vehicle with index " + std::to_string(imp.agent));
    }
  }
  std::size_t next_impulse = 0;
  // About a thousand progress calls per run, whatever its length.
  const long progress_every = std::max(1L, steps / 1000);

  validate(o.wind, agents.size());
  std::optional<ContactSystem> contacts = make_contacts(agents, o, steps);
  std::vector<model::State*> states;
  states.reserve(run.size());
  for (Running& r : run) states.push_back(&r.state);
  auto finish = [&] {
    for (const Running& rr : run) result.final_states.push_back(rr.state);
    if (contacts) {
      result.contacts = contacts->take_events();
      result.contact = contacts->summary();
    }
  };

  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (o.progress && (k % progress_every == 0 || k == steps)) o.progress(k, steps);
    for (std::size_t i = 0; i < agents.size(); ++i) {
      Running& r = run[i];
      if (k % r.steps_per_control == 0) {
        const Agent& a = agents[i];
        if (a.sequencer) {
          r.command = a.sequencer->compute(t, r.state);
        } else {
          control::Reference reference = a.reference ? a.reference(t) : r.hold;
          reference.flat.time = t;
          r.command = a.controller.compute(r.state, reference);
        }
        r.setpoints.speeds = model::rotor_speed_setpoints(agents[i].vehicle, r.command);
      }
      if (log_every > 0 && k % log_every == 0) {
        Log& log = result.logs[i];
        LogSample sample;
        sample.t = t;
        sample.state = r.state;
        sample.wrench = agents[i].vehicle.wrench_from_speeds(r.state.rotor_speeds);
        sample.rotor_setpoints = r.setpoints.speeds;
        log.samples.push_back(sample);
        if (!log.diagnostic_names.empty()) {
          const std::size_t n = log.diagnostic_names.size();
          log.diagnostics.resize(log.diagnostics.size() + n, 0.0);
          if (agents[i].diagnostics) {
            agents[i].diagnostics(t, r.state, r.command, &log.diagnostics[log.diagnostics.size() - n]);
          }
        }
      }
    }
    if (k == steps) break;
    while (next_impulse < impulses.size() && impulses[next_impulse].time < t + 0.5 * dt) {
      const Impulse& imp = impulses[next_impulse++];
      const auto i = static_cast<std::size_t>(imp.agent);
      model::apply_impulse(agents[i].vehicle, run[i].state, imp.linear_W, imp.angular_B);
    }
    for (std::size_t i = 0; i < agents.size(); ++i) {
      Running& r = run[i];
      model::Disturbance d =
          agents[i].disturbance ? agents[i].disturbance(t, r.state) : model::Disturbance{};
      add_wind(o.wind, i, t + 0.5 * dt, d);
      r.state = r.integrator.step(r.state, r.setpoints, d);
      const std::string why = divergence_reason(r.state, o);
      if (!why.empty()) {
        std::ostringstream ss;
        ss << "vehicle " << i << " (" << agents[i].vehicle.name() << ") diverged at t = "
           << t + dt << " s: " << why;
        result.diverged = true;
        result.divergence_time = t + dt;
        result.message = ss.str();
        finish();
        return result;
      }
    }
    if (contacts) contacts->step(t + dt, states);
  }
  finish();
  return result;
}

}  // namespace flatflight::sim

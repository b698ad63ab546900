#pragma once
// The simulation loop: physics at its own substep, each vehicle's controller at its own
// rate with a zero-order hold, several vehicles at once, scheduled impulses, wind and gusts,
// rigid-body contact between the vehicles' shapes and with the ground (contact.hpp),
// divergence detection, and a log at a chosen rate.
#include <functional>
#include <string>
#include <vector>

#include "flatflight/model/dynamics.hpp"
#include "flatflight/sim/contact.hpp"
#include "flatflight/sim/environment.hpp"

namespace flatflight::sim {

// A control law: what to command at time t given the measured state. It is called at the
// control rate only; its result is held between calls. Hidden state (an integrator, a
// sequencer's phase) lives in whatever the law captures.
using ControlLaw = std::function<model::Command(double t, const model::State& state)>;
// An optional disturbance, evaluated at every physics step (held over the step).
using DisturbanceFn = std::function<model::Disturbance(double t, const model::State& state)>;
// Optional extra log columns, filled at every log sample (e.g. a basin margin).
using DiagnosticsFn =
    std::function<void(double t, const model::State& state, const model::Command& command,
                       double* values)>;

struct Agent {
  model::Vehicle vehicle;
  model::State initial;
  ControlLaw control;
  double control_rate = 500.0;  // Hz
  DisturbanceFn disturbance;    // may be empty
  std::vector<std::string> diagnostic_names;
  DiagnosticsFn diagnostics;    // may be empty; writes diagnostic_names.size() values
};

struct Impulse {
  double time = 0.0;  // s, applied at the first physics step at or after it
  int agent = 0;
  Eigen::Vector3d linear_W = Eigen::Vector3d::Zero();   // N s
  Eigen::Vector3d angular_B = Eigen::Vector3d::Zero();  // N m s
};

struct Options {
  double duration = 1.0;      // s
  double physics_dt = 5e-4;   // s; each control period is a whole number of these
  double log_rate = 100.0;    // Hz; 0 logs nothing
  std::vector<Impulse> impulses;
  // Contact (docs/simulation.md). Between vehicles: their collision shapes, Newton's
  // restitution and Coulomb's friction below. The ground: on when every vehicle starts above
  // it (GroundMode::kAuto), with its own restitution and friction.
  bool collisions = true;     // contact between vehicles
  double restitution = 0.5;   // Newton's coefficient, vehicle on vehicle
  double friction = 0.3;      // Coulomb's coefficient, vehicle on vehicle
  Ground ground;
  ContactSolverOptions contact;
  std::vector<CollisionShape> shapes;  // one per agent; empty: collision_shape(each vehicle)
  // The air: mean wind and gusts through each vehicle's drag, and the drag for vehicles
  // without drag coefficients. Evaluated at the middle of each physics step.
  Wind wind;
  // Divergence: a non-finite state, or one beyond these bounds, stops the run.
  double max_position = 1e4;  // m
  double max_speed = 1e3;     // m/s
  double max_body_rate = 1e4; // rad/s
};

struct LogSample {
  double t = 0.0;
  model::State state;
  Eigen::Vector4d wrench = Eigen::Vector4d::Zero();  // [u1; u2] the rotors produce
  model::RotorVector rotor_setpoints;                // rad/s, after saturation
};

struct Log {
  std::string vehicle_name;
  int rotor_count = 0;
  std::vector<std::string> diagnostic_names;
  std::vector<LogSample> samples;
  std::vector<double> diagnostics;  // samples.size() x diagnostic_names.size(), row-major
};

struct Result {
  std::vector<Log> logs;  // one per agent, up to the end or the divergence
  std::vector<Contact> contacts;  // contact events in the order they began
  ContactSummary contact;         // whether the ground took part; what was dropped
  std::vector<model::State> final_states;
  bool diverged = false;
  double divergence_time = 0.0;
  std::string message;  // why it stopped early, naming the agent and the time
};

// Throws InputError for bad options (non-positive steps, a control period that is not a
// multiple of physics_dt within 1e-9, ...). Divergence is reported in Result, not thrown.
Result simulate(std::vector<Agent>& agents, const Options& options);

// An open-loop law: the same rotor speeds forever.
ControlLaw hold_rotor_speeds(const model::RotorVector& speeds);

}  // namespace flatflight::sim

#pragma once
// The simulation loop: physics at its own substep, each vehicle's controller at its own
// rate with a zero-order hold, several vehicles at once, scheduled impulses, wind and gusts,
// rigid-body contact between the vehicles' shapes and with the ground (contact.hpp),
// divergence detection, and a log at a chosen rate.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flatflight/control/controller.hpp"
#include "flatflight/control/sequencer.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/sim/contact.hpp"
#include "flatflight/sim/environment.hpp"

namespace flatflight::sim {

// The defaults of a closed-loop run, in one place (Agent, Options, FlightSettings).
inline constexpr double kDefaultControlRate = 500.0;  // Hz
inline constexpr double kDefaultPhysicsDt = 5e-4;     // s
inline constexpr double kDefaultLogRate = 100.0;      // Hz

// What a vehicle tracks: its reference at time t (s from the start of the run).
using ReferenceSource = std::function<control::Reference(double t)>;
// An optional disturbance, evaluated at every physics step (held over the step).
using DisturbanceFn = std::function<model::Disturbance(double t, const model::State& state)>;
// Optional extra log columns, filled at every log sample (e.g. a basin margin).
using DiagnosticsFn =
    std::function<void(double t, const model::State& state, const model::Command& command,
                       double* values)>;

// One simulated vehicle. At every control step (control_rate, zero-order hold between)
// it commands controller.compute(state, reference(t)); or, when `sequencer` is set, the
// sequencer's command at t (its phases carry their own controllers and references; the
// agent's controller and reference are then unused). An empty reference holds the initial
// position (control::Reference::hover(initial.position)). The reference a controller gets
// carries the time of the control step in flat.time.
struct Agent {
  model::Vehicle vehicle;
  model::State initial;
  control::AnyController controller;
  ReferenceSource reference;    // may be empty
  double control_rate = kDefaultControlRate;  // Hz
  DisturbanceFn disturbance;    // may be empty
  std::vector<std::string> diagnostic_names;
  DiagnosticsFn diagnostics;    // may be empty; writes diagnostic_names.size() values
  // Shared so that the caller can read its switch log after the run.
  std::shared_ptr<control::Sequencer> sequencer;  // may be empty
};

// An open-loop agent: `speeds` held from t = 0 (control::RotorSpeedHold).
Agent open_loop_agent(const model::Vehicle& vehicle, const model::State& initial,
                      const model::RotorVector& speeds, double control_rate = kDefaultControlRate);

struct Impulse {
  double time = 0.0;  // s, applied at the first physics step at or after it
  int agent = 0;
  Eigen::Vector3d linear_W = Eigen::Vector3d::Zero();   // N s
  Eigen::Vector3d angular_B = Eigen::Vector3d::Zero();  // N m s
};

// Progress of a long computation: `done` of `total` units (physics steps, trials) so far.
// Called from the computing thread; it must be cheap (a progress bar, a cancellation flag).
using ProgressFn = std::function<void(long done, long total)>;

struct Options {
  double duration = 1.0;      // s
  double physics_dt = kDefaultPhysicsDt;  // s; each control period is a whole number of these
  double log_rate = kDefaultLogRate;      // Hz; 0 logs nothing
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
  ProgressFn progress;  // called about 1000 times a run and at its end; empty: never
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
// A sequencer is stepped (it keeps its phase); everything else is only read.
Result simulate(const std::vector<Agent>& agents, const Options& options);

}  // namespace flatflight::sim

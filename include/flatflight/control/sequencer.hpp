#pragma once
// A sequencer: runs a list of phases, each a controller and a reference, and switches to the
// next phase when the current one's condition holds (time in phase, position reached,
// attitude reached, speed reached), logging every switch. This is how the window
// manoeuvre of the Nonlinear Control lecture pieces trajectory, attitude and hover control
// together. A simulated vehicle runs a Sequencer in place of a controller and a reference
// (sim::Agent::sequencer).
//
// Hidden state, by design: the current phase, when it started, and the switch log. compute()
// is therefore not const; one Sequencer flies one vehicle. The log is reserved up front, and
// a switch stores a pointer to a static reason string, so a step does not allocate.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "flatflight/control/controller.hpp"
#include "flatflight/control/reference.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::control {

// The phase's reference at phase-local time t (0 when the phase starts).
using ReferenceFunction = std::function<Reference(double t_phase)>;

struct SwitchCondition {
  enum class Kind {
    kNever,            // the phase never ends by itself (the last one, typically)
    kDuration,         // t_phase >= duration
    kPositionReached,  // |p - position| <= tolerance
    kAttitudeReached,  // angle(R_target^T R) <= tolerance (rad)
    kSpeedAbove,       // |v| >= speed
    kSpeedBelow,       // |v| <= speed
    kPlaneCrossed,     // (p - position) . normal >= 0: past the plane (a window's)
  };
  Kind kind = Kind::kNever;
  double duration = 0.0;                 // s
  Vector3d position = Vector3d::Zero();  // m
  Matrix3d attitude = Matrix3d::Identity();
  double tolerance = 0.0;  // m or rad
  double speed = 0.0;      // m/s
  Vector3d normal = Vector3d::UnitX();  // kPlaneCrossed: the side to reach
  // A phase also ends after this long whatever its condition (a safety net); inf: never.
  double timeout = std::numeric_limits<double>::infinity();

  static SwitchCondition after(double seconds);
  static SwitchCondition position_reached(const Vector3d& p, double tolerance);
  static SwitchCondition attitude_reached(const Matrix3d& R, double tolerance);
  static SwitchCondition speed_above(double speed);
  static SwitchCondition speed_below(double speed);
  static SwitchCondition plane_crossed(const Vector3d& point, const Vector3d& normal);
};

struct Phase {
  std::string name;
  AnyController controller;
  ReferenceFunction reference;
  SwitchCondition until;
};

struct SwitchEvent {
  double time = 0.0;  // s, the time of the control step that switched
  int from = 0, to = 0;
  const char* reason = "";  // "duration", "position reached", ..., "timeout"
};

class Sequencer {
 public:
  // Throws InputError("phases", ...) for an empty list or a phase without controller or
  // reference.
  explicit Sequencer(std::vector<Phase> phases);

  // At time t: switch first (possibly through several phases whose conditions already
  // hold), then evaluate the current phase's controller on its reference.
  model::Command compute(double t, const model::State& state);

  int current_phase() const { return current_; }
  const Phase& phase(int i) const { return phases_[static_cast<std::size_t>(i)]; }
  double phase_start_time() const { return phase_start_; }
  const std::vector<SwitchEvent>& switches() const { return switches_; }

 private:
  std::vector<Phase> phases_;
  int current_ = 0;
  double phase_start_ = 0.0;
  bool started_ = false;
  std::vector<SwitchEvent> switches_;
};

// Whether `condition` holds for `state` at phase-local time t_phase; `reason` names it.
bool condition_holds(const SwitchCondition& condition, double t_phase, const model::State& state,
                     const char** reason);

}  // namespace flatflight::control

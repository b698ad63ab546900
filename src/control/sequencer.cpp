#include "flatflight/control/sequencer.hpp"

#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::control {

SwitchCondition SwitchCondition::after(double seconds) {
  SwitchCondition c;
  c.kind = Kind::kDuration;
  c.duration = seconds;
  return c;
}
SwitchCondition SwitchCondition::position_reached(const Vector3d& p, double tolerance) {
  SwitchCondition c;
  c.kind = Kind::kPositionReached;
  c.position = p;
  c.tolerance = tolerance;
  return c;
}
SwitchCondition SwitchCondition::attitude_reached(const Matrix3d& R, double tolerance) {
  SwitchCondition c;
  c.kind = Kind::kAttitudeReached;
  c.attitude = R;
  c.tolerance = tolerance;
  return c;
}
SwitchCondition SwitchCondition::speed_above(double speed) {
  SwitchCondition c;
  c.kind = Kind::kSpeedAbove;
  c.speed = speed;
  return c;
}
SwitchCondition SwitchCondition::speed_below(double speed) {
  SwitchCondition c;
  c.kind = Kind::kSpeedBelow;
  c.speed = speed;
  return c;
}

SwitchCondition SwitchCondition::plane_crossed(const Vector3d& point, const Vector3d& normal) {
  SwitchCondition c;
  c.kind = Kind::kPlaneCrossed;
  c.position = point;
  c.normal = normal;
  return c;
}

bool condition_holds(const SwitchCondition& c, double t_phase, const model::State& s,
                     const char** reason) {
  using Kind = SwitchCondition::Kind;
  const char* why = "";
  bool holds = false;
  switch (c.kind) {
    case Kind::kNever:
      break;
    case Kind::kDuration:
      holds = t_phase >= c.duration;
      why = "duration";
      break;
    case Kind::kPositionReached:
      holds = (s.position - c.position).norm() <= c.tolerance;
      why = "position reached";
      break;
    case Kind::kAttitudeReached:
      holds = math::rotation_angle(c.attitude.transpose() * s.R_WB) <= c.tolerance;
      why = "attitude reached";
      break;
    case Kind::kSpeedAbove:
      holds = s.velocity.norm() >= c.speed;
      why = "speed above";
      break;
    case Kind::kSpeedBelow:
      holds = s.velocity.norm() <= c.speed;
      why = "speed below";
      break;
    case Kind::kPlaneCrossed:
      holds = (s.position - c.position).dot(c.normal) >= 0.0;
      why = "plane crossed";
      break;
  }
  if (!holds && t_phase >= c.timeout) {
    holds = true;
    why = "timeout";
  }
  if (reason) *reason = why;
  return holds;
}

Sequencer::Sequencer(std::vector<Phase> phases) : phases_(std::move(phases)) {
  if (phases_.empty()) throw InputError("phases", "a sequence needs at least one phase");
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    if (!phases_[i].controller || !phases_[i].reference) {
      throw InputError("phases[" + std::to_string(i) + "]", "needs a controller and a reference");
    }
  }
  switches_.reserve(phases_.size());
}

model::Command Sequencer::compute(double t, const model::State& state) {
  if (!started_) {
    started_ = true;
    phase_start_ = t;
  }
  const char* reason = "";
  while (current_ + 1 < static_cast<int>(phases_.size()) &&
         condition_holds(phases_[static_cast<std::size_t>(current_)].until, t - phase_start_, state,
                         &reason)) {
    switches_.push_back({t, current_, current_ + 1, reason});
    ++current_;
    phase_start_ = t;
  }
  const Phase& p = phases_[static_cast<std::size_t>(current_)];
  return p.controller.compute(state, p.reference(t - phase_start_));
}

}  // namespace flatflight::control

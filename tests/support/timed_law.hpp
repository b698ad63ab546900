#pragma once
// A test's control law of (t, state) as a control::Controller: t is the reference's time
// stamp, which sim::simulate sets to the time of the control step.
#include <functional>

#include "flatflight/control/controller.hpp"

namespace flatflight::testing {

struct TimedLaw {
  std::function<model::Command(double t, const model::State& state)> law;
  model::Command compute(const model::State& s, const control::Reference& r) const {
    return law(r.flat.time, s);
  }
};

}  // namespace flatflight::testing

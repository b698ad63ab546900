#pragma once
// The previous minimum-snap kernel, for side-by-side timing (min_snap_baseline.cpp).
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::bench {

// A 3-axis minimum-snap problem of the standard pattern (rest to rest or any fixed end
// derivatives), N >= 1: the optimum as the library computed it before.
trajectory::MinimumDerivativeSolution solve_min_snap_baseline(
    const trajectory::MinimumDerivativeProblem& problem);

}  // namespace flatflight::bench

#pragma once
// Library-internal: the throwing form of a map that reports its singular points.
#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::flatness::detail {

// Runs map(out); SingularityError(kind, time) where it reports a singular point.
template <class Out, class Map>
Out or_throw(double time, const Map& map) {
  Out out;
  const Singularity kind = map(out);
  if (kind != Singularity::kNone) throw SingularityError(kind, time);
  return out;
}

}  // namespace flatflight::flatness::detail

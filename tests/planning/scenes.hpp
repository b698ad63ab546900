#pragma once
// Scaffolding shared by the planning tests: the error a call throws, and closed shells of
// boxes (an unreachable inside).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/planning/world.hpp"

namespace flatflight::planning::test {

struct Thrown {
  std::string field, what;  // both empty when nothing was thrown
};

// Runs f and returns the InputError's field and message.
template <class F>
Thrown input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {};
}

// Six boxes walling in the cube of half side `inner` around `centre`, `outer - inner` thick,
// each clipped to the bounds.
inline std::vector<AlignedBox> box_shell(const Eigen::Vector3d& centre, double inner, double outer,
                                         const AlignedBox& bounds) {
  std::vector<AlignedBox> out;
  for (int d = 0; d < 3; ++d) {
    for (double side : {-1.0, 1.0}) {
      Eigen::Vector3d lo = centre.array() - outer, hi = centre.array() + outer;
      if (side < 0) {
        hi[d] = centre[d] - inner;
      } else {
        lo[d] = centre[d] + inner;
      }
      out.push_back({lo.cwiseMax(bounds.min), hi.cwiseMin(bounds.max)});
    }
  }
  return out;
}

}  // namespace flatflight::planning::test

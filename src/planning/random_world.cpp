#include "flatflight/planning/random_world.hpp"

#include <random>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::planning {

RandomWorld random_box_world(unsigned seed, const RandomWorldOptions& options) {
  std::mt19937 gen(seed);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen()) / 4294967296.0);
  };
  RandomWorld out;
  out.world.bounds = options.bounds;
  out.start = options.start;
  out.goal = options.goal;
  const Vector3d extent = options.bounds.size();
  for (int b = 0; b < options.boxes; ++b) {
    int tries = 0;
    for (;; ++tries) {
      if (tries == 10000) {
        throw InputError("boxes", "could not place box " + std::to_string(b) +
                                      " clear of the start and the goal");
      }
      Vector3d side, lo;
      for (int d = 0; d < 3; ++d)
        side[d] = std::min(uniform(options.min_side, options.max_side), extent[d]);
      for (int d = 0; d < 3; ++d)
        lo[d] = uniform(options.bounds.min[d], options.bounds.max[d] - side[d]);
      const AlignedBox box{lo, lo + side};
      if (point_box_distance(out.start, box) < options.keep_clear) continue;
      if (point_box_distance(out.goal, box) < options.keep_clear) continue;
      out.world.obstacles.push_back(box);
      break;
    }
  }
  return out;
}

}  // namespace flatflight::planning

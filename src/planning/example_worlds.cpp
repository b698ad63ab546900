#include "flatflight/planning/example_worlds.hpp"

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

PlanningProblem slot_window_problem(double short_side, double long_side, bool wall) {
  PlanningProblem p;
  p.world.bounds = {Vector3d(-1, -3, 0), Vector3d(6, 3, 4)};
  PlanningWaypoint start, goal;
  start.position = Vector3d(0, 0, 1);
  goal.position = Vector3d(5, 0, 1);
  p.waypoints = {start, goal};
  Window w;
  w.centre = Vector3d(2, 0, 1.5);
  w.normal = Vector3d(1, 0, 0);
  w.long_axis = Vector3d(0, 1, 1).normalized();
  w.short_side = short_side;
  w.long_side = long_side;
  w.thickness = 0.05;
  p.window = w;
  if (wall) {
    const double x0 = w.centre.x() - 0.02, x1 = w.centre.x() + 0.02, h = 0.75;
    const Vector3d& c = w.centre;
    p.world.obstacles.push_back(AlignedBox{Vector3d(x0, -3, 0), Vector3d(x1, c.y() - h, 4)});
    p.world.obstacles.push_back(AlignedBox{Vector3d(x0, c.y() + h, 0), Vector3d(x1, 3, 4)});
    p.world.obstacles.push_back(
        AlignedBox{Vector3d(x0, c.y() - h, 0), Vector3d(x1, c.y() + h, c.z() - h)});
    p.world.obstacles.push_back(
        AlignedBox{Vector3d(x0, c.y() - h, c.z() + h), Vector3d(x1, c.y() + h, 4)});
  }
  return p;
}

}  // namespace flatflight::planning

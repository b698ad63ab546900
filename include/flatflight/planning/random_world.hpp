#pragma once
// Seeded random box worlds, the benchmark's and the tests' clutter: boxes with sides drawn
// uniformly in [min_side, max_side] per axis, placed uniformly inside the bounds, none
// within keep_clear of the start or the goal. The draws are std::mt19937(seed) mapped by
// hand (u = gen() / 2^32), so a seed gives the same world with any standard library.
#include "flatflight/planning/world.hpp"

namespace flatflight::planning {

struct RandomWorldOptions {
  AlignedBox bounds{Vector3d(0.0, 0.0, 0.0), Vector3d(20.0, 20.0, 5.0)};
  int boxes = 50;
  double min_side = 0.5, max_side = 3.0;  // m
  // Opposite corners, 1 m in from the bounds.
  Vector3d start = Vector3d(1.0, 1.0, 1.0), goal = Vector3d(19.0, 19.0, 4.0);
  double keep_clear = 1.0;  // m, box distance from start and goal
};

struct RandomWorld {
  World world;
  Vector3d start = Vector3d::Zero(), goal = Vector3d::Zero();
};

// Throws InputError("boxes") when 10000 draws in a row fail to keep clear of start and goal.
RandomWorld random_box_world(unsigned seed, const RandomWorldOptions& options = {});

}  // namespace flatflight::planning

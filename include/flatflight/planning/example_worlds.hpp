#pragma once
// The benchmark's and the tests' worlds.
//
// Seeded random box worlds: boxes with sides drawn
// uniformly in [min_side, max_side] per axis, placed uniformly inside the bounds, none
// within keep_clear of the start or the goal. The draws are std::mt19937(seed) mapped by
// hand (u = gen() / 2^32), so a seed gives the same world with any standard library.
#include "flatflight/planning/planner.hpp"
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

// The narrow-window example: a slot rolled 45 degrees about +x (its short side along
// (0, -1, 1) / sqrt 2), centred at (2, 0, 1.5), 5 cm thick, in a 7 x 6 x 4 m room with
// bounds (-1, -3, 0) .. (6, 3, 4); flown from (0, 0, 1) to (5, 0, 1). With `wall`, a 4 cm
// wall at the frame's plane has a 1.5 m square hole around it (obstacles 0..3).
PlanningProblem slot_window_problem(double short_side, double long_side = 0.8, bool wall = false);

}  // namespace flatflight::planning

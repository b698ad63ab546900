#pragma once
// The world of a planned or flown trajectory as the run report reads it (docs/report.md,
// `world.json`): bounds, boxes, polytopes and windows, metres, world frame.
#include <span>
#include <string>

#include "flatflight/planning/window.hpp"
#include "flatflight/planning/world.hpp"

namespace flatflight::io {

struct NamedWindow {
  std::string name;  // shown in the report ("window", "gate")
  planning::Window window;
};

// The JSON text. Obstacles are named "obstacles[i]" as in the input files; each polytope
// also gets the world's bounds as half-spaces (so that an unbounded one, a slanted floor,
// is drawn as its part inside the bounds). `world` may be null (windows only). Throws
// InputError naming the key path of a non-finite number (io/json_output.hpp).
std::string world_json(const planning::World* world, std::span<const NamedWindow> windows);

}  // namespace flatflight::io

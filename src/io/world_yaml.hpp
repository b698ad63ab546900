#pragma once
// The world of a planning problem written in YAML (docs/formats.md, "World keys"): bounds,
// obstacles (axis-aligned boxes, convex polytopes by half-spaces or by vertices) and the
// narrow window. Waypoint files hold these keys at their top level; scenario files under
// `world:`. Every key is checked, an unknown key is an error, and every error is an
// InputError naming the source, the line and the key ("obstacles[2].box.min[0]"; with a
// field prefix "world": "world.obstacles[2].box.min[0]"). Internal to src/io.
//
//   bounds: {min: [x, y, z], max: [x, y, z]}
//   obstacles:
//     - box: {min: [x, y, z], max: [x, y, z]}
//     - polytope: {normals: [[nx, ny, nz], ...], offsets: [d, ...]}   # n . x <= d
//     - polytope: {vertices: [[x, y, z], ...]}                        # their convex hull
//   window: {centre, normal, long_axis, long_side, short_side, thickness, frame_width,
//            after_waypoint}
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "flatflight/planning/window.hpp"
#include "flatflight/planning/world.hpp"

namespace flatflight::io::detail {

// Limits on what one file may ask for, so that work and memory are bounded before planning.
inline constexpr std::size_t kMaxObstacles = 10000;
inline constexpr std::size_t kMaxPolytopeFaces = 64;
inline constexpr std::size_t kMaxPolytopeVertices = 32;

// Defaults of the window's optional keys (those of the report's world.json, docs/report.md).
inline constexpr double kDefaultWindowThickness = 0.02;   // m
inline constexpr double kDefaultWindowFrameWidth = 0.04;  // m

// `bounds: {min, max}` (`field` names it in messages). Checks min < max on every axis.
planning::AlignedBox parse_bounds_yaml(const YAML::Node& node, const std::string& source,
                                       const std::string& field = "bounds");

// One obstacle: a mapping with exactly one key, `box` or `polytope`. Checks a box's
// min < max, a polytope's normals (non-zero, as many as offsets, at most kMaxPolytopeFaces)
// or vertices (4 to kMaxPolytopeVertices spanning a volume; converted to the half-spaces of
// their convex hull).
planning::Obstacle parse_obstacle_yaml(const YAML::Node& node, const std::string& source,
                                       const std::string& field);
// `obstacles:` a list of them (at most kMaxObstacles), fields "obstacles[i]...".
std::vector<planning::Obstacle> parse_obstacles_yaml(const YAML::Node& node,
                                                     const std::string& source,
                                                     const std::string& field = "obstacles");

// `window: {...}`: centre, normal, long_axis, long_side, short_side required; thickness,
// frame_width (defaults above, both > 0) and after_waypoint (default 0) optional. Checked with
// planning::window_frame (normal and long axis non-zero and perpendicular, long_side >=
// short_side > 0, ...), the error naming the key's line. Whether the vehicle can pass it is
// the planner's question, not the file's.
planning::Window parse_window_yaml(const YAML::Node& node, const std::string& source,
                                   const std::string& field = "window");

// planning::validate(world) (bounds non-empty, each obstacle reaching into the bounds), its
// InputError re-raised with `source`, the line of the key it names (from `bounds` and
// `obstacles`, the nodes the world was read from; either may be null: line 0) and the
// field prefixed by `prefix` ("world" -> "world.obstacles[3]").
void validate_world_yaml(const planning::World& world, const YAML::Node* bounds,
                         const YAML::Node* obstacles, const std::string& source,
                         const std::string& prefix = {});

struct WorldYamlOptions {
  std::string field;                 // prefix of the keys in messages: "" or "world"
  std::set<std::string> other_keys;  // keys of the mapping that the caller reads itself
};

// A mapping {bounds (required), obstacles (optional, default none)} plus `other_keys`, which
// are skipped; any other key is an error. The world is validated (validate_world_yaml).
planning::World parse_world_yaml(const YAML::Node& node, const std::string& source);
planning::World parse_world_yaml(const YAML::Node& node, const std::string& source,
                                 const WorldYamlOptions& options);

}  // namespace flatflight::io::detail

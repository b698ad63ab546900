#include "flatflight/io/world_json.hpp"

#include <nlohmann/json.hpp>
#include <variant>

#include "flatflight/io/json_output.hpp"

namespace flatflight::io {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

}  // namespace

std::string world_json(const planning::World* world, std::span<const NamedWindow> windows) {
  json w = json::object();
  if (world) {
    const planning::AlignedBox& bounds = world->bounds;
    w["bounds"] = {{"min", vec(bounds.min)}, {"max", vec(bounds.max)}};
    json boxes = json::array(), polytopes = json::array();
    for (std::size_t k = 0; k < world->obstacles.size(); ++k) {
      const std::string name = "obstacles[" + std::to_string(k) + "]";
      if (const auto* b = std::get_if<planning::AlignedBox>(&world->obstacles[k])) {
        boxes.push_back({{"name", name}, {"min", vec(b->min)}, {"max", vec(b->max)}});
        continue;
      }
      json normals = json::array(), offsets = json::array();
      for (const planning::HalfSpace& f : std::get<planning::Polytope>(world->obstacles[k]).faces) {
        normals.push_back(vec(f.normal));
        offsets.push_back(f.offset);
      }
      for (int d = 0; d < 3; ++d) {
        normals.push_back(vec(Eigen::Vector3d::Unit(d)));
        offsets.push_back(bounds.max[d]);
        normals.push_back(vec(-Eigen::Vector3d::Unit(d)));
        offsets.push_back(-bounds.min[d]);
      }
      polytopes.push_back({{"name", name}, {"normals", normals}, {"offsets", offsets}});
    }
    w["boxes"] = boxes;
    w["polytopes"] = polytopes;
  }
  json out_windows = json::array();
  for (const NamedWindow& nw : windows) {
    const planning::Window& win = nw.window;
    out_windows.push_back({{"name", nw.name},
                           {"center", vec(win.centre)},
                           {"normal", vec(win.normal)},
                           {"long_axis", vec(win.long_axis)},
                           {"long_side", win.long_side},
                           {"short_side", win.short_side},
                           {"thickness", win.thickness},
                           {"frame_width", win.frame_width}});
  }
  w["windows"] = out_windows;
  return json_text(w, "world.json");
}

}  // namespace flatflight::io

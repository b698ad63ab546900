#include "world_yaml.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>

#include "flatflight/io/atomic_file.hpp"
#include "yaml_reader.hpp"

namespace flatflight::io::detail {
namespace {

using Eigen::Vector3d;
using planning::AlignedBox;
using planning::HalfSpace;
using planning::Polytope;

// min < max on every axis: bounds need room, and an obstacle volume (the report draws it).
AlignedBox box_from(const YamlReader& r, const YAML::Node& node, const std::string& field) {
  AlignedBox box;
  bool have_min = false, have_max = false;
  for (const auto& [key, value] : r.entries(node, field, {"min", "max"})) {
    (key == "min" ? box.min : box.max) = r.vector3(value, join_field(field, key));
    (key == "min" ? have_min : have_max) = true;
  }
  if (!have_min) r.fail(join_field(field, "min"), "missing", node);
  if (!have_max) r.fail(join_field(field, "max"), "missing", node);
  for (int d = 0; d < 3; ++d) {
    const bool bad = !(box.min[d] < box.max[d]);
    if (bad) {
      r.fail(join_field(field, "max"),
             std::string("must be above min on every axis (") + "xyz"[d] + ": min " +
                 format_double(box.min[d]) + ", max " + format_double(box.max[d]) + ")",
             node["max"]);
    }
  }
  return box;
}

// The half-spaces of the convex hull of a few points: each plane through three of them with
// every point on one side (a facet, or part of one; repeats removed).
std::vector<HalfSpace> hull_faces(const std::vector<Vector3d>& v) {
  double scale = 1.0;
  for (const Vector3d& p : v) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * scale;
  std::vector<HalfSpace> faces;
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Vector3d normal = (v[j] - v[i]).cross(v[k] - v[i]);
        const double length = normal.norm();
        if (!(length > 1e-12 * scale * scale)) continue;
        normal /= length;
        double lo = 0.0, hi = 0.0;
        for (const Vector3d& p : v) {
          const double s = normal.dot(p - v[i]);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        if (hi > tol && lo < -tol) continue;  // points on both sides: not a face
        if (hi > tol) normal = -normal;       // all points below the plane
        const HalfSpace face{normal, normal.dot(v[i])};
        const bool repeated = std::any_of(faces.begin(), faces.end(), [&](const HalfSpace& f) {
          return (f.normal - face.normal).norm() < 1e-9 && std::abs(f.offset - face.offset) <= tol;
        });
        if (!repeated) faces.push_back(face);
      }
    }
  }
  return faces;
}

Polytope polytope_from(const YamlReader& r, const YAML::Node& node, const std::string& field) {
  std::optional<YAML::Node> given_normals, given_offsets, given_vertices;
  for (const auto& [key, value] : r.entries(node, field, {"normals", "offsets", "vertices"})) {
    (key == "normals" ? given_normals : key == "offsets" ? given_offsets : given_vertices) = value;
  }
  Polytope polytope;
  if (given_vertices) {
    const YAML::Node& vertices = *given_vertices;
    if (given_normals || given_offsets) {
      r.fail(join_field(field, "vertices"), "give either vertices or normals and offsets, not both",
             vertices);
    }
    const std::string vfield = join_field(field, "vertices");
    r.require_list(vertices, vfield, kMaxPolytopeVertices);
    if (vertices.size() < 4) {
      r.fail(vfield, "a polytope needs at least 4 vertices, got " + std::to_string(vertices.size()),
             vertices);
    }
    std::vector<Vector3d> points;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      points.push_back(r.vector3(vertices[i], index_field(vfield, i)));
    }
    polytope.faces = hull_faces(points);
    // A solid has at least 4 facets; flat point sets give 2 (both sides of their plane).
    if (polytope.faces.size() < 4) r.fail(vfield, "the vertices span no volume", vertices);
    return polytope;
  }
  const std::string nfield = join_field(field, "normals");
  const std::string ofield = join_field(field, "offsets");
  if (!given_normals) r.fail(nfield, "missing (or give vertices)", node);
  if (!given_offsets) r.fail(ofield, "missing", node);
  const YAML::Node& normals = *given_normals;
  const YAML::Node& offsets = *given_offsets;
  r.require_list(normals, nfield, kMaxPolytopeFaces);
  r.require_list(offsets, ofield, kMaxPolytopeFaces);
  if (normals.size() == 0) r.fail(nfield, "a polytope needs at least one half-space", normals);
  if (offsets.size() != normals.size()) {
    r.fail(ofield,
           "expected one offset per normal (" + std::to_string(normals.size()) + "), got " +
               std::to_string(offsets.size()),
           offsets);
  }
  for (std::size_t i = 0; i < normals.size(); ++i) {
    HalfSpace face;
    face.normal = r.vector3(normals[i], index_field(nfield, i));
    face.offset = r.number(offsets[i], index_field(ofield, i));
    if (!(face.normal.norm() > 0.0)) r.fail(index_field(nfield, i), "is zero", normals[i]);
    polytope.faces.push_back(face);
  }
  return polytope;
}

// The node that a planning field names below `node`: "bounds", "obstacles[3]",
// "obstacles[3].faces[1]" (the obstacle's node).
int line_named(const std::string& field, const YAML::Node* bounds, const YAML::Node* obstacles) {
  if (field.rfind("obstacles", 0) == 0 && obstacles) {
    const std::size_t i = std::strtoul(field.c_str() + 10, nullptr, 10);
    if (field.rfind("obstacles[", 0) == 0 && obstacles->IsSequence() && i < obstacles->size()) {
      return line_of((*obstacles)[i]);
    }
    return line_of(*obstacles);
  }
  if (field.rfind("bounds", 0) == 0 && bounds) return line_of(*bounds);
  return 0;
}

}  // namespace

planning::AlignedBox parse_bounds_yaml(const YAML::Node& node, const std::string& source,
                                       const std::string& field) {
  return box_from(YamlReader{source}, node, field);
}

planning::Obstacle parse_obstacle_yaml(const YAML::Node& node, const std::string& source,
                                       const std::string& field) {
  const YamlReader r{source};
  const auto entries = r.entries(node, field, {"box", "polytope"});
  if (entries.size() != 1) {
    r.fail(field, "expected one key, box or polytope, got " + std::to_string(entries.size()), node);
  }
  const auto& [key, value] = entries.front();
  if (key == "box") return box_from(r, value, join_field(field, key));
  return polytope_from(r, value, join_field(field, key));
}

std::vector<planning::Obstacle> parse_obstacles_yaml(const YAML::Node& node,
                                                     const std::string& source,
                                                     const std::string& field) {
  const YamlReader r{source};
  if (node.IsNull()) return {};  // "obstacles:" with nothing after it
  r.require_list(node, field, kMaxObstacles);
  std::vector<planning::Obstacle> obstacles;
  obstacles.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    obstacles.push_back(parse_obstacle_yaml(node[i], source, index_field(field, i)));
  }
  return obstacles;
}

planning::Window parse_window_yaml(const YAML::Node& node, const std::string& source,
                                   const std::string& field) {
  const YamlReader r{source};
  planning::Window w;
  w.thickness = kDefaultWindowThickness;
  w.frame_width = kDefaultWindowFrameWidth;
  const std::map<std::string, Eigen::Vector3d*> vectors = {
      {"centre", &w.centre}, {"normal", &w.normal}, {"long_axis", &w.long_axis}};
  const std::map<std::string, double*> lengths = {{"long_side", &w.long_side},
                                                  {"short_side", &w.short_side},
                                                  {"thickness", &w.thickness},
                                                  {"frame_width", &w.frame_width}};
  std::set<std::string> given;
  for (const auto& [key, value] :
       r.entries(node, field,
                 {"centre", "normal", "long_axis", "long_side", "short_side", "thickness",
                  "frame_width", "after_waypoint"})) {
    const std::string f = join_field(field, key);
    given.insert(key);
    if (const auto v = vectors.find(key); v != vectors.end()) {
      *v->second = r.vector3(value, f);
    } else if (const auto l = lengths.find(key); l != lengths.end()) {
      *l->second = r.positive(value, f);
    } else {
      w.after_waypoint = r.integer(value, f, 0, 1000000);
    }
  }
  for (const char* key : {"centre", "normal", "long_axis", "long_side", "short_side"}) {
    if (!given.count(key)) r.fail(join_field(field, key), "missing", node);
  }
  try {
    (void)planning::window_frame(w);
  } catch (const InputError& e) {
    // planning names the key "window.KEY".
    const std::string key = e.field().rfind("window.", 0) == 0 ? e.field().substr(7) : "";
    const YAML::Node at = key.empty() ? YAML::Node() : node[key];
    r.fail(key.empty() ? field : join_field(field, key), e.message(), at.IsDefined() ? at : node);
  }
  return w;
}

void validate_world_yaml(const planning::World& world, const YAML::Node* bounds,
                         const YAML::Node* obstacles, const std::string& source,
                         const std::string& prefix) {
  try {
    planning::validate(world);
  } catch (const InputError& e) {
    throw InputError(join_field(prefix, e.field()), e.message(), source,
                     line_named(e.field(), bounds, obstacles));
  }
}

planning::World parse_world_yaml(const YAML::Node& node, const std::string& source) {
  return parse_world_yaml(node, source, WorldYamlOptions{});
}

planning::World parse_world_yaml(const YAML::Node& node, const std::string& source,
                                 const WorldYamlOptions& options) {
  const YamlReader r{source};
  std::set<std::string> allowed = options.other_keys;
  allowed.insert({"bounds", "obstacles"});
  planning::World world;
  std::optional<YAML::Node> bounds, obstacles;
  for (const auto& [key, value] : r.entries(node, options.field, allowed)) {
    if (key == "bounds") {
      bounds = value;
      world.bounds = parse_bounds_yaml(value, source, join_field(options.field, key));
    } else if (key == "obstacles") {
      obstacles = value;
      world.obstacles = parse_obstacles_yaml(value, source, join_field(options.field, key));
    }
  }
  if (!bounds) r.fail(join_field(options.field, "bounds"), "missing", node);
  validate_world_yaml(world, &*bounds, obstacles ? &*obstacles : nullptr, source, options.field);
  return world;
}

}  // namespace flatflight::io::detail

// The world's YAML keys (bounds, obstacles, window): what is read, polytopes given by their
// vertices against an independent inside test, and bad input refused naming line and key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <random>
#include <string>
#include <variant>

#include "../../src/io/world_yaml.hpp"
#include "../support/input_error.hpp"
#include "flatflight/error.hpp"

using flatflight::InputError;
using flatflight::testing::expect_input_error;
namespace detail = flatflight::io::detail;
namespace planning = flatflight::planning;
using Eigen::Vector3d;

namespace {

InputError world_error(const std::string& text) {
  return expect_input_error([&] { detail::parse_world_yaml(YAML::Load(text), "w.yaml"); });
}

InputError window_error(const std::string& text) {
  return expect_input_error(
      [&] { detail::parse_window_yaml(YAML::Load(text)["window"], "w.yaml"); });
}

bool inside(const planning::Polytope& p, const Vector3d& x) {
  for (const auto& f : p.faces) {
    if (f.normal.dot(x) > f.offset) return false;
  }
  return true;
}

const char* const kWorld =
    "bounds: {min: [0, 0, 0], max: [10, 8, 4]}\n"                                 // 1
    "obstacles:\n"                                                                // 2
    "  - box: {min: [1, 1, 0], max: [2, 3, 4]}\n"                                 // 3
    "  - polytope:\n"                                                             // 4
    "      normals: [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]]\n"  // 5
    "      offsets: [6, -5, 5, -4, 2]\n"                                          // 6
    "  - polytope: {vertices: [[7, 1, 0], [9, 1, 0], [7, 3, 0], [7, 1, 2]]}\n";   // 7

const char* const kWindow =
    "window:\n"                     // 1
    "  centre: [2, 0, 1.5]\n"       // 2
    "  normal: [1, 0, 0]\n"         // 3
    "  long_axis: [0, 0.6, 0.8]\n"  // 4
    "  long_side: 0.3\n"            // 5
    "  short_side: 0.08\n"          // 6
    "  after_waypoint: 1\n";        // 7

}  // namespace

TEST(WorldYaml, ReadsBoundsBoxesAndPolytopes) {
  const planning::World w = detail::parse_world_yaml(YAML::Load(kWorld), "w.yaml");
  EXPECT_EQ(w.bounds.min, Vector3d(0, 0, 0));
  EXPECT_EQ(w.bounds.max, Vector3d(10, 8, 4));
  ASSERT_EQ(w.obstacles.size(), 3u);
  const auto& box = std::get<planning::AlignedBox>(w.obstacles[0]);
  EXPECT_EQ(box.min, Vector3d(1, 1, 0));
  EXPECT_EQ(box.max, Vector3d(2, 3, 4));
  const auto& p = std::get<planning::Polytope>(w.obstacles[1]);
  ASSERT_EQ(p.faces.size(), 5u);
  EXPECT_EQ(p.faces[3].normal, Vector3d(0, -1, 0));
  EXPECT_EQ(p.faces[3].offset, -4.0);
  EXPECT_TRUE(inside(p, Vector3d(5.5, 4.5, -100)));  // unbounded below
  EXPECT_FALSE(inside(p, Vector3d(5.5, 4.5, 2.1)));
  EXPECT_NO_THROW(planning::validate(w));
}

TEST(WorldYaml, VerticesBecomeTheirHullAgainstBarycentricCoordinates) {
  // The tetrahedron of kWorld: x inside iff its barycentric coordinates are all >= 0.
  const planning::World w = detail::parse_world_yaml(YAML::Load(kWorld), "w.yaml");
  const auto& p = std::get<planning::Polytope>(w.obstacles[2]);
  EXPECT_EQ(p.faces.size(), 4u);
  const Vector3d a(7, 1, 0), b(9, 1, 0), c(7, 3, 0), d(7, 1, 2);
  Eigen::Matrix3d T;
  T << b - a, c - a, d - a;
  const Eigen::Matrix3d Tinv = T.inverse();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 3.5);
  int in = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3d x = a + Vector3d(u(rng), u(rng), u(rng));
    const Vector3d l = Tinv * (x - a);
    const bool expected = (l.array() >= 0.0).all() && l.sum() <= 1.0;
    if (std::abs(l.minCoeff()) < 1e-9 || std::abs(l.sum() - 1.0) < 1e-9) continue;
    ASSERT_EQ(inside(p, x), expected) << x.transpose();
    in += expected;
  }
  EXPECT_GT(in, 100);
}

TEST(WorldYaml, VerticesOfACubeWithInteriorAndRepeatedPointsGiveSixFaces) {
  // Coplanar corners give each face plane several times: one half-space per plane.
  const planning::World w = detail::parse_world_yaml(
      YAML::Load("bounds: {min: [-5, -5, -5], max: [5, 5, 5]}\n"
                 "obstacles:\n"
                 "  - polytope:\n"
                 "      vertices: [[0,0,0],[1,0,0],[0,2,0],[1,2,0],[0,0,3],[1,0,3],[0,2,3],\n"
                 "                 [1,2,3],[0.5,1,1.5],[1,2,3]]\n"),
      "w.yaml");
  const auto& p = std::get<planning::Polytope>(w.obstacles[0]);
  EXPECT_EQ(p.faces.size(), 6u);
  const planning::AlignedBox cube{Vector3d(0, 0, 0), Vector3d(1, 2, 3)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 4.0);
  for (int k = 0; k < 5000; ++k) {
    const Vector3d x(u(rng), u(rng), u(rng));
    ASSERT_EQ(inside(p, x), cube.contains(x)) << x.transpose();
  }
}

TEST(WorldYaml, WindowKeysAndDefaults) {
  const planning::Window w = detail::parse_window_yaml(YAML::Load(kWindow)["window"], "w.yaml");
  EXPECT_EQ(w.centre, Vector3d(2, 0, 1.5));
  EXPECT_EQ(w.normal, Vector3d(1, 0, 0));
  EXPECT_EQ(w.long_axis, Vector3d(0, 0.6, 0.8));
  EXPECT_EQ(w.long_side, 0.3);
  EXPECT_EQ(w.short_side, 0.08);
  EXPECT_EQ(w.thickness, detail::kDefaultWindowThickness);
  EXPECT_EQ(w.frame_width, detail::kDefaultWindowFrameWidth);
  EXPECT_EQ(w.after_waypoint, 1);
}

TEST(WorldYaml, OtherKeysAreLeftToTheCallerWithAPrefix) {
  detail::WorldYamlOptions options;
  options.field = "world";
  options.other_keys = {"ground", "windows"};
  const YAML::Node node = YAML::Load(
      "world:\n"
      "  ground: {height: 0}\n"
      "  bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n"
      "  windows: []\n")["world"];
  const planning::World w = detail::parse_world_yaml(node, "s.yaml", options);
  EXPECT_TRUE(w.obstacles.empty());
  const InputError e = expect_input_error([&] {
    detail::parse_world_yaml(YAML::Load("world:\n"
                                        "  bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n"
                                        "  obstacles:\n"
                                        "    - box: {min: [0, 0, 0], max: [1, 1, 1]}\n"
                                        "    - box: {min: [0, 0, 0], max: [1, 1]}\n")["world"],
                             "s.yaml", options);
  });
  EXPECT_EQ(e.field(), "world.obstacles[1].box.max");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.file(), "s.yaml");
}

TEST(WorldYaml, ErrorsNameTheLineAndTheKey) {
  struct Case {
    std::string text, field;
    int line;
  };
  const std::string b = "bounds: {min: [0, 0, 0], max: [10, 10, 10]}\n";
  const Case cases[] = {
      {"obstacles: []\n", "bounds", 1},
      {"bounds: {min: [0, 0, 0]}\n", "bounds.max", 1},
      {"bounds: {min: [0, 0, 0], max: [1, 0, 1]}\n", "bounds.max", 1},
      {"bounds: {min: [0, 0, 0], max: [1, nan, 1]}\n", "bounds.max[1]", 1},
      {b + "walls: []\n", "walls", 2},
      {b + "obstacles: {box: {}}\n", "obstacles", 2},
      {b + "obstacles:\n  - sphere: {}\n", "obstacles[0].sphere", 3},
      {b + "obstacles:\n  - {}\n", "obstacles[0]", 3},
      {b + "obstacles:\n  - box: {min: [0,0,0], max: [1,1,1]}\n    polytope: {}\n", "obstacles[0]",
       3},
      {b + "obstacles:\n  - box:\n      min: [0, 0, 0]\n      max: [1, -1, 1]\n",
       "obstacles[0].box.max", 5},
      {b + "obstacles:\n  - box: {min: [0, 0, 0], max: [1, 1, 1], size: 2}\n",
       "obstacles[0].box.size", 3},
      {b + "obstacles:\n  - box: {min: [20, 20, 20], max: [21, 21, 21]}\n", "obstacles[0]", 3},
      {b + "obstacles:\n  - polytope: {normals: [[1, 0, 0]], offsets: [1, 2]}\n",
       "obstacles[0].polytope.offsets", 3},
      {b + "obstacles:\n  - polytope:\n      normals: [[1, 0, 0], [0, 0, 0]]\n"
           "      offsets: [1, 2]\n",
       "obstacles[0].polytope.normals[1]", 4},
      {b + "obstacles:\n  - polytope: {offsets: [1]}\n", "obstacles[0].polytope.normals", 3},
      {b + "obstacles:\n  - polytope: {normals: [], offsets: []}\n",
       "obstacles[0].polytope.normals", 3},
      {b + "obstacles:\n  - polytope: {normals: [[-1, 0, 0]], offsets: [-20]}\n", "obstacles[0]",
       3},
      {b + "obstacles:\n  - polytope:\n      vertices: [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]\n",
       "obstacles[0].polytope.vertices", 4},
      {b + "obstacles:\n  - polytope: {vertices: [[0,0,0],[1,0,0],[0,1,0]]}\n",
       "obstacles[0].polytope.vertices", 3},
      {b + "obstacles:\n  - polytope: {vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],\n"
           "                normals: [[1,0,0]], offsets: [1]}\n",
       "obstacles[0].polytope.vertices", 3},
  };
  for (const Case& c : cases) {
    const InputError e = world_error(c.text);
    EXPECT_EQ(e.field(), c.field) << c.text << "\n" << e.what();
    EXPECT_EQ(e.line(), c.line) << c.text << "\n" << e.what();
    EXPECT_EQ(e.file(), "w.yaml");
  }
}

TEST(WorldYaml, WindowErrorsNameTheLineAndTheKey) {
  struct Case {
    std::string from, to, field;
    int line;
  };
  const Case cases[] = {
      {"  normal: [1, 0, 0]\n", "  normal: [0, 0, 0]\n", "window.normal", 3},
      {"  long_axis: [0, 0.6, 0.8]\n", "  long_axis: [1, 0.6, 0.8]\n", "window.long_axis", 4},
      {"  long_side: 0.3\n", "  long_side: 0.05\n", "window.long_side", 5},
      {"  short_side: 0.08\n", "  short_side: -0.08\n", "window.short_side", 6},
      {"  short_side: 0.08\n", "", "window.short_side", 2},  // the mapping's first key
      {"  after_waypoint: 1\n", "  after_waypoint: 1.5\n", "window.after_waypoint", 7},
      {"  after_waypoint: 1\n", "  center: [0, 0, 0]\n", "window.center", 7},
      {"  after_waypoint: 1\n", "  thickness: -1\n", "window.thickness", 7},
      {"  after_waypoint: 1\n", "  frame_width: 0\n", "window.frame_width", 7},
  };
  for (const Case& c : cases) {
    std::string text = kWindow;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const InputError e = window_error(text);
    EXPECT_EQ(e.field(), c.field) << text << "\n" << e.what();
    EXPECT_EQ(e.line(), c.line) << text << "\n" << e.what();
    EXPECT_EQ(e.file(), "w.yaml");
  }
  EXPECT_EQ(window_error("window: [1, 2]\n").field(), "window");
}

// The world: validation messages name the field; polytopes are exact; the vehicle's shapes.
#include <gtest/gtest.h>

#include <random>

#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/world.hpp"
#include "independent.hpp"
#include "scenes.hpp"

namespace flatflight::planning {
namespace {

World small_world() {
  World w;
  w.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 5)};
  return w;
}

std::string field_of(const World& w, double clearance = 0.5, double radius = 0.3) {
  return test::input_error([&] { ObstacleSet s(w, clearance, radius); }).field;
}

TEST(World, ValidationNamesTheField) {
  World w = small_world();
  EXPECT_EQ(field_of(w), "");
  w.bounds.max.x() = 0.0;
  EXPECT_EQ(field_of(w), "bounds");
  w = small_world();
  w.bounds.min.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(w), "bounds");

  w = small_world();
  w.obstacles.push_back(AlignedBox{Vector3d(1, 1, 1), Vector3d(2, 2, 2)});
  w.obstacles.push_back(AlignedBox{Vector3d(3, 1, 1), Vector3d(2, 2, 2)});  // min > max
  EXPECT_EQ(field_of(w), "obstacles[1]");
  w.obstacles[1] = AlignedBox{Vector3d(30, 1, 1), Vector3d(32, 2, 2)};  // outside the bounds
  EXPECT_EQ(field_of(w), "obstacles[1]");

  w = small_world();
  w.obstacles.push_back(AlignedBox{Vector3d(1, 1, 1), Vector3d(2, 2, 2)});
  w.obstacles.push_back(AlignedBox{Vector3d(4, 1, 1), Vector3d(5, 2, 2)});
  w.obstacles.push_back(Polytope{{{Vector3d(1, 0, 0), 3.0}, {Vector3d(0, 0, 0), 1.0}}});
  EXPECT_EQ(field_of(w), "obstacles[2].faces[1]");
  w.obstacles[2] = Polytope{{{Vector3d(1, 0, 0), 3.0}, {Vector3d(-1, 0, 0), -4.0}}};  // empty
  EXPECT_EQ(field_of(w), "obstacles[2]");
  w.obstacles[2] = Polytope{{{Vector3d(1, 0, 0), 3.0}, {Vector3d(-1, 0, 0), -2.0}}};  // a slab
  EXPECT_EQ(field_of(w), "");

  EXPECT_EQ(field_of(small_world(), 0.2, 0.3), "clearance");  // below the radius
  World tiny;
  tiny.bounds = {Vector3d(0, 0, 0), Vector3d(0.5, 10, 10)};
  EXPECT_EQ(field_of(tiny, 0.3, 0.3), "bounds");  // no room for the sphere
}

TEST(World, PolytopeCubeIsTheBox) {
  World w = small_world();
  const AlignedBox box{Vector3d(2, 3, 1), Vector3d(3, 5, 2)};
  w.obstacles.push_back(Polytope{{{Vector3d(2, 0, 0), 6.0},  // x <= 3, written scaled
                                  {Vector3d(-1, 0, 0), -2.0},
                                  {Vector3d(0, 1, 0), 5.0},
                                  {Vector3d(0, -1, 0), -3.0},
                                  {Vector3d(0, 0, 1), 2.0},
                                  {Vector3d(0, 0, -1), -1.0}}});
  const ObstacleSet s(w, 0.5, 0.3);
  ASSERT_EQ(s.size(), 1);
  EXPECT_EQ(s.obstacles()[0].vertices.size(), 8u);
  EXPECT_EQ(s.obstacles()[0].name, "obstacles[0]");
  std::mt19937 gen(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3d p(test::uniform(gen, 0, 10), test::uniform(gen, 0, 10),
                     test::uniform(gen, 0, 5));
    const double exact = test::clamp_distance(p, box.min, box.max);
    EXPECT_NEAR(s.distance(p, 0), exact, 1e-9);
    EXPECT_LE(s.distance_lower_bound(p, 0), exact + 1e-12);
  }
}

// A half-space obstacle (a slanted floor z <= 0.5 x) is clipped, yet distances inside the
// bounds are those to the half-space.
TEST(World, HalfSpaceObstacleKeepsItsDistances) {
  World w = small_world();
  w.obstacles.push_back(Polytope{{{Vector3d(-0.5, 0, 1), 0.0}}});
  const ObstacleSet s(w, 0.5, 0.3);
  const Vector3d n = Vector3d(-0.5, 0, 1).normalized();
  for (double x = 0.5; x < 10; x += 1.3) {
    for (double z = 0.5; z < 5; z += 0.7) {
      const Vector3d p(x, 4.0, z);
      const double exact = std::max(0.0, n.dot(p));
      if (exact > 3.0) continue;  // far beyond any clearance
      EXPECT_NEAR(s.distance(p, 0), exact, 1e-9) << x << " " << z;
    }
  }
}

TEST(World, VehicleShapes) {
  const VehicleShape h = vehicle_shape(model::preset("hummingbird"));
  // Plus layout, arms 0.17 m, 8-inch propellers: the span is tip to tip; 8.5 cm high.
  EXPECT_NEAR(h.box_half_extents.x(), 0.17 + 0.1016, 1e-12);
  EXPECT_NEAR(h.box_half_extents.y(), 0.17 + 0.1016, 1e-12);
  EXPECT_NEAR(h.box_half_extents.z(), 0.085 / 2, 1e-12);
  EXPECT_NEAR(h.radius, 0.5 * (2 * 0.17 + 0.2032), 1e-12);
  const VehicleShape c = vehicle_shape(model::preset("crazyflie"));
  // X layout, arms 0.043 m at 45 degrees, 46 mm propellers.
  EXPECT_NEAR(c.box_half_extents.x(), 0.043 / std::sqrt(2.0) + 0.023, 1e-12);
  EXPECT_NEAR(c.box_half_extents.z(), 0.029 / 2, 1e-12);
  model::VehicleParams p = model::preset_params("crazyflie");
  p.body_height = 0.0;
  EXPECT_EQ(test::input_error([&] { vehicle_shape(model::Vehicle(p)); }).field,
            "vehicle.body_height");
}

TEST(World, SegmentClearIsExact) {
  World w = small_world();
  w.obstacles.push_back(AlignedBox{Vector3d(4, 4, 0), Vector3d(6, 6, 3)});
  const ObstacleSet s(w, 0.5, 0.3);
  // A segment passing the box's edge x = 6, y = 4 at distance d: clear iff d >= 0.5 + extra.
  for (double d : {0.3, 0.49, 0.51, 0.8}) {
    const Vector3d corner(6, 4, 1);
    const Vector3d dir = Vector3d(1, -1, 0).normalized();  // outwards from the edge
    const Vector3d along = Vector3d(1, 1, 0).normalized();
    const Vector3d a = corner + d * dir - 2.0 * along, b = corner + d * dir + 2.0 * along;
    EXPECT_EQ(s.segment_clear(a, b, 0.0), d >= 0.5) << d;
    EXPECT_EQ(s.segment_clear(a, b, 0.2), d >= 0.7) << d;
  }
  EXPECT_FALSE(s.segment_clear(Vector3d(0.1, 1, 1), Vector3d(1, 1, 1), 0.0));  // outside region
}

}  // namespace
}  // namespace flatflight::planning

// Paths: collision-free along every segment (independent distances at 1 mm), deterministic,
// and clear errors for a blocked start or an unreachable goal.
#include <gtest/gtest.h>

#include "flatflight/error.hpp"
#include "flatflight/planning/example_worlds.hpp"
#include "flatflight/planning/path.hpp"
#include "independent.hpp"
#include "scenes.hpp"

namespace flatflight::planning {
namespace {

// Smallest distance from the polyline to the world's boxes, sampled every `spacing` metres.
double polyline_clearance(const std::vector<Vector3d>& path, const World& world,
                          double spacing = 1e-3) {
  double best = 1e300;
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const double length = (path[s + 1] - path[s]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    for (int k = 0; k <= n; ++k) {
      const Vector3d p = path[s] + (path[s + 1] - path[s]) * (static_cast<double>(k) / n);
      for (const Obstacle& o : world.obstacles) {
        const AlignedBox& b = std::get<AlignedBox>(o);
        best = std::min(best, test::clamp_distance(p, b.min, b.max));
      }
    }
  }
  return best;
}

TEST(Path, RandomWorldsAreClearAlongEverySegment) {
  const double radius = 0.27, clearance = 0.32;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const RandomWorld rw = random_box_world(seed);
    const ObstacleSet obstacles(rw.world, clearance, radius);
    PathPlanner planner(obstacles);
    const std::vector<Vector3d> path = planner.find(rw.start, rw.goal);
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), rw.start);
    EXPECT_EQ(path.back(), rw.goal);
    // The grid route and the shortened path both keep the clearance; the shortened one also
    // the slack, except next to the ends (which may be closer than clearance + slack).
    EXPECT_GE(polyline_clearance(planner.last_raw_path(), rw.world), clearance) << seed;
    EXPECT_GE(polyline_clearance(path, rw.world), clearance) << seed;
    if (path.size() > 3) {
      const std::vector<Vector3d> inner(path.begin() + 1, path.end() - 1);
      EXPECT_GE(polyline_clearance(inner, rw.world), clearance + planner.slack() - 1e-9) << seed;
    }
    for (const Vector3d& p : path) EXPECT_TRUE(obstacles.region().contains(p));
    // Shortening: never longer than the grid route.
    double raw = 0.0, short_length = 0.0;
    const auto& r = planner.last_raw_path();
    for (std::size_t k = 1; k < r.size(); ++k) raw += (r[k] - r[k - 1]).norm();
    for (std::size_t k = 1; k < path.size(); ++k) short_length += (path[k] - path[k - 1]).norm();
    EXPECT_LE(short_length, raw + 1e-12);
    EXPECT_GE(short_length, (rw.goal - rw.start).norm() - 1e-12);
  }
}

TEST(Path, Deterministic) {
  const RandomWorld rw = random_box_world(11);
  const ObstacleSet obstacles(rw.world, 0.32, 0.27);
  PathPlanner a(obstacles), b(obstacles);
  const auto pa = a.find(rw.start, rw.goal);
  const auto pb = b.find(rw.start, rw.goal);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_EQ(pa[k], pb[k]);
  EXPECT_EQ(random_box_world(11).world.obstacles.size(), 50u);
}

TEST(Path, FreeSpaceIsAStraightLine) {
  World w;
  w.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 3)};
  const ObstacleSet obstacles(w, 0.2, 0.1);
  PathPlanner planner(obstacles);
  const auto path = planner.find(Vector3d(1, 1, 1), Vector3d(9, 8, 2));
  EXPECT_EQ(path.size(), 2u);
  EXPECT_EQ(planner.statistics().expansions, 0);
}

TEST(Path, BlockedStartNamesTheObstacle) {
  World w;
  w.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 3)};
  for (int k = 0; k < 3; ++k) {
    w.obstacles.push_back(AlignedBox{Vector3d(2 + k, 5, 0), Vector3d(2.5 + k, 6, 1)});
  }
  w.obstacles.push_back(AlignedBox{Vector3d(0.5, 0.5, 0.5), Vector3d(1.5, 1.5, 1.5)});
  const ObstacleSet obstacles(w, 0.2, 0.1);
  PathPlanner planner(obstacles);
  const auto find_from = [&](const Vector3d& start) {
    return test::input_error(
        [&] { planner.find(start, Vector3d(9, 8, 2), "waypoints[0]", "waypoints[1]"); });
  };
  test::Thrown e = find_from(Vector3d(1, 1, 1));
  EXPECT_EQ(e.field, "obstacles[3]");
  EXPECT_NE(e.what.find("contains waypoints[0]"), std::string::npos) << e.what;
  e = find_from(Vector3d(1.6, 1, 1));  // within the clearance but outside the box
  EXPECT_EQ(e.field, "obstacles[3]");
  EXPECT_NE(e.what.find("closer than the clearance"), std::string::npos) << e.what;
}

// The goal sits in a closed shell of six boxes: no path, and the goal is named.
TEST(Path, UnreachableGoalNamesTheGoal) {
  World w;
  w.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 6)};
  const Vector3d c(7, 7, 3);
  for (const AlignedBox& b : test::box_shell(c, 1.4, 1.6, w.bounds)) w.obstacles.push_back(b);
  const ObstacleSet obstacles(w, 0.2, 0.1);
  PathPlanner planner(obstacles);
  const test::Thrown e = test::input_error(
      [&] { planner.find(Vector3d(1, 1, 1), c, "waypoints[0]", "waypoints[1]"); });
  EXPECT_EQ(e.field, "waypoints[1]");
  EXPECT_NE(e.what.find("cannot be reached from waypoints[0]"), std::string::npos) << e.what;
}

TEST(Path, OutsideTheRegionIsAnError) {
  World w;
  w.bounds = {Vector3d(0, 0, 0), Vector3d(10, 10, 3)};
  const ObstacleSet obstacles(w, 0.2, 0.1);
  PathPlanner planner(obstacles);
  EXPECT_EQ(test::input_error([&] {
              planner.find(Vector3d(0.05, 1, 1), Vector3d(9, 8, 2), "waypoints[0]", "waypoints[1]");
            }).field,
            "waypoints[0]");
}

}  // namespace
}  // namespace flatflight::planning

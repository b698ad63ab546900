#pragma once
// A collision-free geometric path: A* [HNR68] on a 26-connected occupancy grid, then
// shortened by line of sight (docs/planning.md says why this and not JPS, a visibility
// graph or a sampling planner).
//
// Why the grid path is collision-free, not just its cells: a cell is blocked unless a lower
// bound of its centre's distance to every obstacle is at least inflation + slack +
// resolution * sqrt(3) / 2. Every point of a step between two neighbouring centres lies
// within resolution * sqrt(3) / 2 of one of them, so the whole step keeps inflation + slack.
// The shortened path only takes a shortcut that the exact segment test
// (ObstacleSet::segment_clear, GJK lower bounds) certifies at the same inflation + slack;
// the slack is the room the safe flight corridors get around the path. A* has no
// randomness: the same world gives the same path.
#include <cstdint>
#include <string>
#include <vector>

#include "flatflight/planning/world.hpp"

namespace flatflight::planning {

struct PathOptions {
  // Grid cell size (m); 0: automatic, max(clearance / 2, cube root of (region volume /
  // max_cells_auto)).
  double resolution = 0.0;
  long max_cells_auto = 300'000;
  long max_cells = 8'000'000;  // larger grids are refused (InputError "resolution")
  // Distance kept on top of each obstacle's inflation (m); 0: automatic, resolution / 2.
  double slack = 0.0;
  // Weighted A*: f = g + weight * h. The grid path is at most `weight` times the shortest
  // one; 1.5 costs 2% of length on the benchmark's worlds and expands 6x fewer cells than 1.
  double heuristic_weight = 1.5;
};

struct PathStatistics {
  double resolution = 0.0;  // m
  double slack = 0.0;       // m
  long cells = 0;           // grid size
  long blocked = 0;         // blocked cells
  long expansions = 0;      // A* expansions, all legs
  int raw_vertices = 0;     // grid path length before shortening, all legs
};

// The grid once for all legs of a flight. It keeps a reference to `obstacles`, which must
// outlive it; obstacles added to the set afterwards are not in the grid.
class PathPlanner {
 public:
  PathPlanner(const ObstacleSet& obstacles, const PathOptions& options = {});

  // A shortened path from start to goal (both included; start != goal). Throws
  // InputError(goal_field) when the goal cannot be reached from the start (message with the
  // clearance and resolution), InputError(start_field / goal_field) when a point is outside
  // the region or closer to an obstacle than its inflation (the obstacle named).
  std::vector<Vector3d> find(const Vector3d& start, const Vector3d& goal,
                             const std::string& start_field = "start",
                             const std::string& goal_field = "goal");

  const PathStatistics& statistics() const { return stats_; }
  double resolution() const { return stats_.resolution; }
  double slack() const { return stats_.slack; }
  // The free/blocked state of the cell holding p (outside the grid: blocked).
  bool blocked(const Vector3d& p) const;
  // Every vertex of the last path's grid route (before shortening), for tests.
  const std::vector<Vector3d>& last_raw_path() const { return raw_; }

 private:
  long index(int i, int j, int k) const { return (static_cast<long>(k) * ny_ + j) * nx_ + i; }
  Vector3d centre(long cell) const;
  std::vector<long> entry_cells(const Vector3d& p, double extra) const;
  std::vector<Vector3d> shorten(const std::vector<Vector3d>& raw) const;

  const ObstacleSet* obstacles_;
  PathOptions options_;
  PathStatistics stats_;
  Vector3d origin_ = Vector3d::Zero();  // centre of cell (0, 0, 0)
  int nx_ = 0, ny_ = 0, nz_ = 0;
  bool is_blocked(long cell) const {
    return (blocked_[static_cast<std::size_t>(cell) >> 6] >> (cell & 63)) & 1u;
  }
  void set_blocked(long cell) {
    blocked_[static_cast<std::size_t>(cell) >> 6] |= std::uint64_t{1} << (cell & 63);
  }

  std::vector<std::uint64_t> blocked_;  // one bit per cell
  std::vector<Vector3d> raw_;
};

}  // namespace flatflight::planning

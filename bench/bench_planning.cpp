// Planning in flat space: path plus certified collision-free minimum-snap trajectory for a
// 20 x 20 x 5 m world with 50 random boxes (0.5-3 m sides), start and goal in opposite
// corners, over 20 seeded worlds, on one core. Each iteration plans all 20 worlds; the
// counters give the distribution over the worlds of each world's thread CPU time (so that
// other processes on the machine count less), in ms: the median over the iterations per
// world, then the median and the maximum over the worlds.
// GCOPTER's corridor planner reports tens of milliseconds for worlds of this kind.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "flatflight/model/presets.hpp"
#include "flatflight/planning/example_worlds.hpp"
#include "flatflight/planning/planner.hpp"

namespace {

using namespace flatflight;
using namespace flatflight::planning;

double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

constexpr int kWorlds = 20;

// range(0): 0 hummingbird, 1 crazyflie; range(1): the A* heuristic weight x 10 (15, the
// default, and 10, plain A*, side by side).
void BM_PlanRandomBoxWorlds(benchmark::State& state) {
  const model::Vehicle vehicle = model::preset(state.range(0) == 0 ? "hummingbird" : "crazyflie");
  PlannerOptions options;
  options.path.heuristic_weight = static_cast<double>(state.range(1)) / 10.0;
  state.SetLabel(vehicle.name());
  std::vector<PlanningProblem> problems;
  for (unsigned seed = 1; seed <= kWorlds; ++seed) {
    const RandomWorld rw = random_box_world(seed);
    PlanningProblem p;
    p.world = rw.world;
    PlanningWaypoint start, goal;
    start.position = rw.start;
    goal.position = rw.goal;
    p.waypoints = {start, goal};
    problems.push_back(p);
  }
  std::vector<std::vector<double>> times(kWorlds), path_times(kWorlds);
  double margin = 1e300, pieces = 0.0, length = 0.0;
  int infeasible = 0;
  for (auto _ : state) {
    pieces = length = 0.0;
    infeasible = 0;
    for (std::size_t w = 0; w < kWorlds; ++w) {
      const double t0 = thread_seconds();
      const Plan plan = planning::plan(problems[w], vehicle, options);
      times[w].push_back(thread_seconds() - t0);
      benchmark::DoNotOptimize(plan.trajectory.coefficients().data());
      path_times[w].push_back(plan.statistics.seconds_path);
      margin = std::min(margin, plan.clearance.lower - plan.clearance_required);
      pieces += plan.statistics.pieces;
      infeasible += plan.feasible ? 0 : 1;
      const auto& v = plan.route.vertices;
      for (std::size_t k = 1; k < v.size(); ++k)
        length += (v[k].position - v[k - 1].position).norm();
    }
  }
  // Per world: the median over the iterations (typical) and the best (least disturbed).
  std::vector<double> typical, best, path;
  for (std::size_t w = 0; w < kWorlds; ++w) {
    typical.push_back(percentile(times[w], 0.5));
    best.push_back(percentile(times[w], 0.0));
    path.push_back(percentile(path_times[w], 0.5));
  }
  state.counters["median_ms"] = 1e3 * percentile(typical, 0.5);
  state.counters["max_ms"] = 1e3 * percentile(typical, 1.0);
  state.counters["best_max_ms"] = 1e3 * percentile(best, 1.0);
  state.counters["path_wall_ms"] = 1e3 * percentile(path, 0.5);  // the path stage, wall clock
  state.counters["pieces_mean"] = pieces / kWorlds;
  state.counters["path_length_mean_m"] = length / kWorlds;
  state.counters["margin_min_m"] = margin;  // certified clearance above the required one
  state.counters["infeasible"] = infeasible;
}
BENCHMARK(BM_PlanRandomBoxWorlds)
    ->Args({0, 15})
    ->Args({1, 15})
    ->Args({0, 10})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// The narrow window: a slot rolled 45 degrees, 4 cm wider than the hummingbird is high,
// passed at a chosen roll and speed, box certified against the frame.
void BM_PlanNarrowWindow(benchmark::State& state) {
  const model::Vehicle vehicle = model::preset("hummingbird");
  const PlanningProblem p = slot_window_problem(vehicle.params().body_height + 0.04);
  Plan plan;
  for (auto _ : state) {
    plan = planning::plan(p, vehicle);
    benchmark::DoNotOptimize(plan.trajectory.coefficients().data());
  }
  state.counters["box_clearance_mm"] = 1e3 * plan.window_clearance.lower;
  state.counters["speed"] = plan.window->speed;
  state.counters["attempts"] = plan.statistics.window_attempts;
}
BENCHMARK(BM_PlanNarrowWindow)->Unit(benchmark::kMillisecond);

}  // namespace

#pragma once
// A scenario run's folder (sim::run_scenario), written the way `flatflight run` writes it:
//   DIR/vehicles/<name>.csv  per vehicle: the log columns of io/log_csv.hpp, then phase (the
//                            index of the controller phase), x_ref, y_ref, z_ref, vx_ref,
//                            vy_ref, vz_ref, yaw_ref, position_error, attitude_error,
//                            tracking_margin, attitude_margin (docs/scenarios.md)
//   DIR/summary.json         kind "run": per vehicle its metrics, phases and log; every
//                            criterion with its measured value; the top-level "passed"
//   DIR/world.json           the windows, obstacles and bounds, for the report
// in the run report's contract (docs/report.md). Every file is formatted in memory first (a
// non-finite number is refused before anything is written), then each is written
// atomically; a run that fails to format leaves the folder's earlier outputs untouched.
#include <filesystem>
#include <string>
#include <vector>

#include "flatflight/sim/scenario.hpp"

namespace flatflight::io {

std::string run_summary_json(const sim::Scenario& scenario, const sim::ScenarioResult& result);
std::string run_world_json(const sim::Scenario& scenario);
// "vehicles/<name>.csv", the name with anything but letters, digits, '-' and '_' as '_'.
std::string run_log_name(const std::string& vehicle);

struct RunFiles {
  std::vector<std::filesystem::path> logs;
  std::filesystem::path summary, world;
};

// Creates DIR (and DIR/vehicles) if needed; throws std::runtime_error naming the path on a
// failed write, InputError naming the field for a non-finite number.
RunFiles write_run(const std::filesystem::path& dir, const sim::Scenario& scenario,
                   const sim::ScenarioResult& result);

}  // namespace flatflight::io

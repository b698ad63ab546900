#pragma once
// A scenario run's folder (sim::run_scenario), written the way `flatflight run` writes it, as
// one output set (io/output_set.hpp: the folder holds the whole new run or the whole old one):
//   DIR/log-<name>.csv   per vehicle: the log columns of io/log_csv.hpp, then phase (the index
//                        of the controller phase), x_ref, y_ref, z_ref, vx_ref, vy_ref,
//                        vz_ref, yaw_ref, position_error, attitude_error, tracking_margin,
//                        attitude_margin (docs/scenarios.md)
//   DIR/summary.json     kind "run": per vehicle its metrics, phases and log; every criterion
//                        with its measured value; the top-level "passed"
//   DIR/world.json       the windows, obstacles and bounds, for the report
// in the run report's contract (docs/report.md). A non-finite number is refused (InputError
// naming the file and the key) before the set is committed.
#include <filesystem>
#include <string>
#include <vector>

#include "flatflight/io/output_set.hpp"
#include "flatflight/sim/scenario.hpp"

namespace flatflight::io {

std::string run_summary_json(const sim::Scenario& scenario, const sim::ScenarioResult& result);
std::string run_world_json(const sim::Scenario& scenario);
// "log-<name>.csv", the name with anything but letters, digits, '-' and '_' as '_'.
std::string run_log_name(const std::string& vehicle);
// The files of a run folder: each vehicle's log, world.json, summary.json.
std::vector<std::string> run_file_names(const sim::Scenario& scenario);
// The files the run read: the scenario's source and the files it names (Scenario::inputs),
// for OutputSetOptions::inputs (an output folder holding one is refused).
std::vector<std::filesystem::path> run_inputs(const sim::Scenario& scenario);

// Adds the run's files to an output set that declares them (run_file_names), for the caller
// to commit with whatever else belongs to the run (the report).
void add_run(OutputSet& outputs, const sim::Scenario& scenario, const sim::ScenarioResult& result);

// The run's files as one committed set in `dir` (created with its parents if needed; a folder
// holding other files is refused, InputError("dir", ...)).
void write_run(const std::filesystem::path& dir, const sim::Scenario& scenario,
               const sim::ScenarioResult& result);

}  // namespace flatflight::io

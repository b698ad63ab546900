#pragma once
// A flight's outputs (sim::fly), written the way `flatflight fly` writes them, committed as
// one set (io/output_set.hpp): DIR/trajectory.json (the reference trajectory,
// io/trajectory_json.hpp), DIR/log.csv (io/log_csv.hpp) and DIR/summary.json (below).
// Formatting only: every number comes from the FlightResult; a number that is not finite is
// refused, naming the file and field (docs/errors.md, rule 1).
#include <filesystem>
#include <string>
#include <vector>

#include "flatflight/io/output_set.hpp"
#include "flatflight/sim/flight.hpp"

namespace flatflight::io {

// summary.json: source, vehicle, controller, feed_forward, motor_lag_compensation, pieces,
// duration_s, max_speed_mps, max_acceleration_mps2, feasible, feasibility (text),
// rms_position_error_m, max_position_error_m, max_position_error_time_s,
// final_position_error_m, max_tilt_rad, diverged, message (docs/formats.md).
// `source` names where the trajectory came from (a file name), may be empty.
std::string flight_summary_json(const sim::FlightResult& flight, const std::string& source = {});

// "trajectory.json", "log.csv", "summary.json".
std::vector<std::string> flight_file_names();

// Adds the three files to an output set (which must declare them) for the caller to commit
// with whatever else belongs to the run.
void add_flight(OutputSet& outputs, const sim::FlightResult& flight,
                const std::string& source = {});

struct FlightFiles {
  std::filesystem::path trajectory, log, summary;
};

// Writes the three files into `dir` as one set (created with its parents if needed; a folder
// holding other files is refused, InputError("dir", ...)); throws std::runtime_error naming
// the path when the system fails. Nothing is changed in `dir` unless all three are written.
FlightFiles write_flight(const std::filesystem::path& dir, const sim::FlightResult& flight,
                         const std::string& source = {});

}  // namespace flatflight::io

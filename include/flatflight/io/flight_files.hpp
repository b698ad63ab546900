#pragma once
// A flight's outputs (sim::fly), written the way `flatflight fly` writes them, each file
// atomically (io::write_file_atomically): DIR/trajectory.json (the reference trajectory,
// io/trajectory_json.hpp), DIR/log.csv (io/log_csv.hpp) and DIR/summary.json (below).
// Formatting only: every number comes from the FlightResult.
#include <filesystem>
#include <string>

#include "flatflight/sim/flight.hpp"

namespace flatflight::io {

// summary.json: source, vehicle, controller, feed_forward, motor_lag_compensation, pieces,
// duration_s, max_speed_mps, max_acceleration_mps2, feasible, feasibility (text),
// rms_position_error_m, max_position_error_m, max_position_error_time_s,
// final_position_error_m, max_tilt_rad, diverged, message (docs/formats.md).
// `source` names where the trajectory came from (a file name), may be empty.
std::string flight_summary_json(const sim::FlightResult& flight, const std::string& source = {});

struct FlightFiles {
  std::filesystem::path trajectory, log, summary;
};

// Creates `dir` if needed and writes the three files; throws std::runtime_error naming the
// path on a failure (files already written stay complete).
FlightFiles write_flight(const std::filesystem::path& dir, const sim::FlightResult& flight,
                         const std::string& source = {});

}  // namespace flatflight::io

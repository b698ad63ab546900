#include "flatflight/io/flight_files.hpp"

#include <nlohmann/json.hpp>

#include "flatflight/io/json_output.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/trajectory_json.hpp"

namespace flatflight::io {

std::string flight_summary_json(const sim::FlightResult& f, const std::string& source) {
  const sim::FlightMetrics& m = f.metrics;
  const nlohmann::json summary = {
      {"source", source},
      {"vehicle", f.vehicle},
      {"controller", sim::to_string(f.settings.controller)},
      {"feed_forward", f.settings.geometric_options.feed_forward},
      {"motor_lag_compensation", f.settings.motor_lag_compensation},
      {"pieces", f.trajectory.piece_count()},
      {"duration_s", m.duration},
      {"max_speed_mps", m.max_speed},
      {"max_acceleration_mps2", m.max_acceleration},
      {"feasible", f.feasibility.feasible},
      {"feasibility", f.feasibility.describe()},
      {"rms_position_error_m", m.rms_position_error},
      {"max_position_error_m", m.max_position_error},
      {"max_position_error_time_s", m.max_position_error_time},
      {"final_position_error_m", m.final_position_error},
      {"max_tilt_rad", m.max_tilt},
      {"diverged", f.simulation.diverged},
      {"message", f.simulation.message},
  };
  return json_text(summary);
}

std::vector<std::string> flight_file_names() {
  return {"trajectory.json", "log.csv", "summary.json"};
}

void add_flight(OutputSet& outputs, const sim::FlightResult& flight, const std::string& source) {
  outputs.add_formatted("trajectory.json",
                        [&] { return format_trajectory_json(flight.trajectory); });
  outputs.add_formatted("log.csv", [&] { return log_to_csv(flight.log()); });
  outputs.add_formatted("summary.json", [&] { return flight_summary_json(flight, source); });
}

FlightFiles write_flight(const std::filesystem::path& dir, const sim::FlightResult& flight,
                         const std::string& source) {
  OutputSet outputs(dir, flight_file_names(), {.inputs = {}, .field = "dir"});
  add_flight(outputs, flight, source);
  outputs.commit();
  return {dir / "trajectory.json", dir / "log.csv", dir / "summary.json"};
}

}  // namespace flatflight::io

#include "flatflight/io/flight_files.hpp"

#include <nlohmann/json.hpp>

#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"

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
  return summary.dump(2) + "\n";
}

FlightFiles write_flight(const std::filesystem::path& dir, const sim::FlightResult& flight,
                         const std::string& source) {
  std::filesystem::create_directories(dir);
  const FlightFiles files{dir / "trajectory.json", dir / "log.csv", dir / "summary.json"};
  write_trajectory(files.trajectory, flight.trajectory, TrajectoryFormat::kJson);
  write_log_csv(files.log, flight.log());
  write_file_atomically(files.summary, flight_summary_json(flight, source));
  return files;
}

}  // namespace flatflight::io

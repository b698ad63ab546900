// flatflight fly: the main job. Plan a minimum-snap trajectory through waypoints (or load
// one), check it against the vehicle's limits through the flatness map, and fly it in the
// simulator under the geometric controller fed the flatness feed-forward.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/io/json_output.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/tracking.hpp"
#include "flatflight/trajectory/refit.hpp"
#include "plan_pipeline.hpp"

namespace flatflight::cli {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"trajectory", true, "--trajectory FILE     fly a trajectory file (JSON or Crazyflie CSV) instead of WAYPOINTS"},
    {"vehicle", true, "--vehicle PRESET      crazyflie (default), hummingbird, plus, pico"},
    {"controller", true, "--controller NAME     geometric (default) or hover (the linear baseline)"},
    {"no-feed-forward", false, "--no-feed-forward     geometric: drop the omega_des, omega_dot_des feed-forward"},
    {"motor-lag-compensation", false, "--motor-lag-compensation  command w_des + tau dw_des/dt"},
    {"control-rate", true, "--control-rate HZ     controller rate (default 500)"},
    {"physics-dt", true, "--physics-dt S        physics step (default 5e-4)"},
    {"log-rate", true, "--log-rate HZ         log rate (default 100)"},
    {"settle", true, "--settle S            keep flying this long after the trajectory ends (default 1)"},
    {"out", true, "--out DIR             output folder (created; replaced as one set)"},
};

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

}  // namespace

int cmd_fly(const Arguments& argv) {
  const Args args(argv, kSpecs);
  if (args.help_requested()) {
    std::printf("%s", format_help("flatflight fly (WAYPOINTS | --trajectory FILE) --out DIR [options]",
                                  "Plans a minimum-snap trajectory through WAYPOINTS (YAML or CSV, "
                                  "see flatflight plan --help), checks it against the vehicle's "
                                  "limits through the flatness map, and flies it in the simulator "
                                  "under the geometric controller with the flatness feed-forward.\n"
                                  "Writes DIR/trajectory.json, DIR/log.csv and DIR/summary.json.",
                                  kSpecs)
                          .c_str());
    return 0;
  }
  const bool from_file = args.has("trajectory");
  if (from_file == (args.positionals().size() == 1) || args.positionals().size() > 1) {
    throw UsageError("give either one WAYPOINTS file or --trajectory FILE (see --help)");
  }
  const std::filesystem::path out_dir = args.string("out");
  const model::Vehicle vehicle = model::preset(args.string_or("vehicle", "crazyflie"));
  const std::string controller_name = args.string_or("controller", "geometric");
  if (controller_name != "geometric" && controller_name != "hover") {
    throw UsageError("--controller: expected geometric or hover, got '" + controller_name + "'");
  }
  const double control_rate = args.number_or("control-rate", 500.0);
  const double physics_dt = args.number_or("physics-dt", 5e-4);
  const double log_rate = args.number_or("log-rate", 100.0);
  const double settle = args.number_or("settle", 1.0);
  if (!(control_rate > 0.0)) throw UsageError("--control-rate: must be positive");
  if (!(physics_dt > 0.0)) throw UsageError("--physics-dt: must be positive");
  if (!(log_rate >= 0.0)) throw UsageError("--log-rate: must not be negative");
  if (!(settle >= 0.0)) throw UsageError("--settle: must not be negative");

  const std::string source = from_file ? args.string("trajectory") : args.positionals()[0];
  // Refuses an output folder that cannot be replaced as a whole before any work.
  io::OutputSet outputs(out_dir, {"trajectory.json", "log.csv", "summary.json"},
                        {.inputs = {source}, .field = "--out"});

  // 1. The trajectory.
  trajectory::PiecewisePolynomial traj;
  if (from_file) {
    std::vector<std::string> warnings;
    traj = io::read_trajectory(source, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "flatflight fly: warning: %s\n", w.c_str());
  } else {
    const io::WaypointFile file = io::read_waypoints(source);
    const PlannedTrajectory plan = plan_waypoints(file, file.order.value_or(4));
    traj = plan.trajectory;
    std::printf("plan: %zu waypoints from %s, %s, %d pieces, %s s, cost %s\n",
                file.waypoints.size(), source.c_str(), order_words(plan.order),
                traj.piece_count(), g(traj.total_duration()).c_str(), g(plan.cost).c_str());
  }
  const auto max_speed = trajectory::max_norm(traj, 1, 0, 3, 1e-9);
  const auto max_accel = trajectory::max_norm(traj, 2, 0, 3, 1e-9);
  std::printf("trajectory: max speed %s m/s, max acceleration %s m/s^2\n",
              g(max_speed.value).c_str(), g(max_accel.value).c_str());

  // 2. Feasibility through the flatness map.
  const flatness::FeasibilityReport feasibility = flatness::check_feasibility(traj, vehicle);
  std::printf("feasibility (%s): %s\n", vehicle.name().c_str(),
              feasibility.feasible ? "within every rotor, rate, tilt and speed limit"
                                   : feasibility.describe().c_str());

  // 3. Fly it.
  sim::TrackingOptions options;
  options.controller =
      controller_name == "geometric" ? sim::TrackingController::kGeometric : sim::TrackingController::kHover;
  options.geometric_options.feed_forward = !args.has("no-feed-forward");
  options.motor_lag_compensation = args.has("motor-lag-compensation");
  options.control_rate = control_rate;
  options.physics_dt = physics_dt;
  options.log_rate = log_rate;
  options.settle = settle;
  const sim::TrackingResult flight = sim::track_trajectory(vehicle, traj, options);
  const sim::Result& result = flight.simulation;
  const sim::Log& log = result.logs[0];
  const double T = traj.total_duration();

  nlohmann::json summary = {
      {"source", source},
      {"vehicle", vehicle.name()},
      {"controller", controller_name},
      {"feed_forward", options.geometric_options.feed_forward},
      {"motor_lag_compensation", options.motor_lag_compensation},
      {"pieces", traj.piece_count()},
      {"duration_s", T},
      {"max_speed_mps", max_speed.value},
      {"max_acceleration_mps2", max_accel.value},
      {"feasible", feasibility.feasible},
      {"feasibility", feasibility.describe()},
      {"rms_position_error_m", flight.rms_position_error},
      {"max_position_error_m", flight.max_position_error},
      {"max_position_error_time_s", flight.max_position_error_time},
      {"final_position_error_m", flight.final_position_error},
      {"max_tilt_rad", flight.max_tilt},
      {"diverged", result.diverged},
      {"message", result.message},
  };
  outputs.add_formatted("trajectory.json", [&] { return io::format_trajectory_json(traj); });
  outputs.add_formatted("log.csv", [&] { return io::log_to_csv(log); });
  outputs.add_formatted("summary.json", [&] { return io::json_text(summary); });
  outputs.commit();

  std::printf("flight (%s controller%s, %g Hz control, %g s physics step): RMS position error "
              "%s m, max %s m at t = %s s, final %s m, max tilt %s deg\n",
              controller_name.c_str(),
              controller_name == "geometric" && options.geometric_options.feed_forward
                  ? " + flatness feed-forward"
                  : "",
              control_rate, physics_dt, g(flight.rms_position_error).c_str(),
              g(flight.max_position_error).c_str(), g(flight.max_position_error_time).c_str(),
              g(flight.final_position_error).c_str(), g(flight.max_tilt * 180.0 / M_PI).c_str());
  std::printf("outputs: %s/{trajectory.json, log.csv, summary.json}\n", out_dir.string().c_str());
  if (result.diverged) {
    std::fprintf(stderr, "flatflight fly: error: %s (outputs kept up to then)\n",
                 result.message.c_str());
    return 1;
  }
  if (!feasibility.feasible) {
    std::fprintf(stderr, "flatflight fly: error: the trajectory is beyond the %s's limits: %s\n",
                 vehicle.name().c_str(), feasibility.describe().c_str());
    return 3;  // flown and written anyway: the log shows what the limits did
  }
  return 0;
}

}  // namespace flatflight::cli

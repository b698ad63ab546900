// flatflight fly: the main job. Plan a minimum-snap trajectory through waypoints (or load
// one), check it against the vehicle's limits through the flatness map, and fly it in the
// simulator under the geometric controller fed the flatness feed-forward. The work is the
// library's (planning::plan_waypoints, sim::fly, io::write_flight); this file parses options
// into sim::FlightSettings and prints.
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/flight_files.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/sim/flight.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// The help text states the library's defaults (sim::FlightSettings).
std::vector<OptionSpec> specs() {
  const sim::FlightSettings d;
  return {
      {"trajectory", true,
       "--trajectory FILE     fly a trajectory file (JSON or Crazyflie CSV) instead of WAYPOINTS"},
      {"vehicle", true, "--vehicle PRESET      crazyflie (default), hummingbird, plus, pico"},
      {"controller", true,
       "--controller NAME     geometric (default) or hover (the linear baseline)"},
      {"no-feed-forward", false,
       "--no-feed-forward     geometric: drop the omega_des, omega_dot_des feed-forward"},
      {"motor-lag-compensation", false, "--motor-lag-compensation  command w_des + tau dw_des/dt"},
      {"control-rate", true,
       "--control-rate HZ     controller rate (default " + g(d.control_rate) + ")"},
      {"physics-dt", true, "--physics-dt S        physics step (default " + g(d.physics_dt) + ")"},
      {"log-rate", true, "--log-rate HZ         log rate (default " + g(d.log_rate) + ")"},
      {"settle", true,
       "--settle S            keep flying this long after the trajectory ends (default " +
           g(d.settle) + ")"},
      {"out", true, "--out DIR             output folder (created; replaced as one set)"},
  };
}

sim::FlightSettings settings_from(const Args& args) {
  sim::FlightSettings s;
  try {
    s.controller =
        sim::controller_kind_from_name(args.string_or("controller", sim::to_string(s.controller)));
  } catch (const InputError& e) {
    throw UsageError("--controller: " + e.message());
  }
  s.geometric_options.feed_forward = !args.has("no-feed-forward");
  s.motor_lag_compensation = args.has("motor-lag-compensation");
  s.control_rate = args.number_or("control-rate", s.control_rate);
  s.physics_dt = args.number_or("physics-dt", s.physics_dt);
  s.log_rate = args.number_or("log-rate", s.log_rate);
  s.settle = args.number_or("settle", s.settle);
  if (!(s.control_rate > 0.0)) throw UsageError("--control-rate: must be positive");
  if (!(s.physics_dt > 0.0)) throw UsageError("--physics-dt: must be positive");
  if (!(s.log_rate >= 0.0)) throw UsageError("--log-rate: must not be negative");
  if (!(s.settle >= 0.0)) throw UsageError("--settle: must not be negative");
  return s;
}

}  // namespace

int cmd_fly(const Arguments& argv) {
  const std::vector<OptionSpec> kSpecs = specs();
  const Args args(argv, kSpecs);
  if (args.help_requested()) {
    std::printf("%s",
                format_help("flatflight fly (WAYPOINTS | --trajectory FILE) --out DIR [options]",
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
  const sim::FlightSettings settings = settings_from(args);

  const std::string source = from_file ? args.string("trajectory") : args.positionals()[0];
  // Refuses an output folder that cannot be replaced as a whole before any work. The set may
  // also hold the waypoint file's world and the report of the run.
  std::vector<std::string> names = io::flight_file_names();
  names.insert(names.end(), {"world.json", "report.html"});
  io::OutputSet outputs(out_dir, names, {.inputs = {source}, .field = "--out"});

  // 1. The trajectory.
  trajectory::PiecewisePolynomial traj;
  if (from_file) {
    std::vector<std::string> warnings;
    traj = io::read_trajectory(source, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "flatflight fly: warning: %s\n", w.c_str());
  } else {
    const io::WaypointFile file = io::read_waypoints(source);
    const planning::PlannedTrajectory plan = planning::plan_waypoints(file);
    traj = plan.trajectory;
    std::printf("plan: %zu waypoints from %s, %s, %d pieces, %s s, cost %s\n",
                file.waypoints.size(), source.c_str(), trajectory::order_words(plan.order).c_str(),
                traj.piece_count(), g(traj.total_duration()).c_str(), g(plan.cost).c_str());
  }

  // 2. and 3. Feasibility through the flatness map, then the flight.
  const sim::FlightResult flight = sim::fly(vehicle, traj, settings);
  const sim::FlightMetrics& m = flight.metrics;
  const flatness::FeasibilityReport& feasibility = flight.feasibility;
  std::printf("trajectory: max speed %s m/s, max acceleration %s m/s^2\n", g(m.max_speed).c_str(),
              g(m.max_acceleration).c_str());
  std::printf("feasibility (%s): %s\n", vehicle.name().c_str(),
              feasibility.feasible ? "within every rotor, rate, tilt and speed limit"
                                   : feasibility.describe().c_str());

  io::add_flight(outputs, flight, source);
  if (const auto world = from_file ? std::nullopt : world_beside(source)) {
    outputs.add("world.json", io::read_file(*world));
  }
  const int report = add_run_report("fly", outputs);
  outputs.commit();
  const bool geometric = settings.controller == sim::ControllerKind::kGeometric;
  std::printf(
      "flight (%s controller%s, %g Hz control, %g s physics step): RMS position error "
      "%s m, max %s m at t = %s s, final %s m, max tilt %s deg\n",
      sim::to_string(settings.controller),
      geometric && settings.geometric_options.feed_forward ? " + flatness feed-forward" : "",
      settings.control_rate, settings.physics_dt, g(m.rms_position_error).c_str(),
      g(m.max_position_error).c_str(), g(m.max_position_error_time).c_str(),
      g(m.final_position_error).c_str(), g(m.max_tilt * 180.0 / std::numbers::pi).c_str());
  std::printf("outputs: %s/{trajectory.json, log.csv, summary.json}\n", out_dir.string().c_str());
  if (report == 0 && io::report_bundle_available()) {
    std::printf("report: %s\n", outputs.path("report.html").string().c_str());
  }
  if (flight.diverged()) {
    std::fprintf(stderr, "flatflight fly: error: %s (outputs kept up to then)\n",
                 flight.simulation.message.c_str());
    return 1;
  }
  if (!feasibility.feasible) {
    std::fprintf(stderr, "flatflight fly: error: the trajectory is beyond the %s's limits: %s\n",
                 vehicle.name().c_str(), feasibility.describe().c_str());
    return 3;  // flown and written anyway: the log shows what the limits did
  }
  return report;
}

}  // namespace flatflight::cli

// flatflight fly: the main job. Plan a minimum-snap trajectory through waypoints (or load
// one), check it against the vehicle's limits through the flatness map, and fly it in the
// simulator under the geometric controller fed the flatness feed-forward. The work is the
// library's (planning::plan_waypoints, sim::fly, io::write_flight); this file parses options
// into sim::FlightSettings and prints.
#include <cstdio>
#include <filesystem>
#include <map>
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
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/sim/flight.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "progress.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// Every option, bound to the library's settings (sim::FlightSettings): the help states the
// library's defaults and ranges.
struct FlyOptions {
  sim::FlightSettings settings;
  std::string trajectory, vehicle = "crazyflie", controller, out;
  bool no_feed_forward = false, quiet = false;
  double max_tilt_deg = 0.0;
};

void declare(Command& cmd, FlyOptions& f) {
  sim::FlightSettings& s = f.settings;
  sim::FlightCriteria& c = s.criteria;
  f.controller = sim::to_string(s.controller);
  f.max_tilt_deg = c.max_tilt * 180.0 / std::numbers::pi;
  cmd.text("trajectory", f.trajectory, "FILE",
           "fly a trajectory file (JSON or Crazyflie CSV; - for JSON on standard input) instead "
           "of WAYPOINTS")
      ->default_str("none: plan through WAYPOINTS");
  cmd.text("vehicle", f.vehicle, "PRESET", "crazyflie, hummingbird, plus, pico");
  cmd.text("controller", f.controller, "NAME", "geometric or hover (the linear baseline)");
  cmd.flag("no-feed-forward", f.no_feed_forward,
           "geometric: the plain PD attitude law: omega_des, omega_dot_des dropped from the rate "
           "error and the moment (the position loop keeps the acceleration feed-forward)");
  cmd.flag("motor-lag-compensation", s.motor_lag_compensation, "command w_des + tau dw_des/dt");
  cmd.number("control-rate", s.control_rate, "HZ", "controller rate, Hz",
             Range::closed(sim::kMinControlRate, sim::kMaxControlRate).by_library());
  cmd.number("physics-dt", s.physics_dt, "S", "physics step, s",
             Range::closed(sim::kMinPhysicsDt, sim::kMaxPhysicsDt).by_library());
  cmd.number("log-rate", s.log_rate, "HZ", "log rate, Hz (at least 2 samples over the trajectory)",
             Range::left_open(0.0, sim::kMaxLogRate).by_library());
  cmd.number("settle", s.settle, "S", "keep flying this long after the trajectory ends, s",
             Range::closed(0.0, sim::kMaxSettle).by_library());
  cmd.number("max-rms-error", c.max_rms_position_error, "M",
             "criterion: RMS position error over the trajectory, m",
             Range::at_least(0.0).by_library());
  cmd.number("max-error", c.max_position_error, "M",
             "criterion: maximum position error over the trajectory, m",
             Range::at_least(0.0).by_library());
  cmd.number("max-final-error", c.max_final_position_error, "M",
             "criterion: position error at the end of the settle time, m",
             Range::at_least(0.0).by_library());
  cmd.number("max-tilt", f.max_tilt_deg, "DEG", "criterion: tilt of b3 from vertical over the run",
             Range::closed(0.0, 180.0));
  cmd.number("max-saturation", c.max_saturated_fraction, "F",
             "criterion: fraction of samples with a rotor at a speed limit",
             Range::closed(0.0, 1.0));
  cmd.text("out", f.out, "DIR", "output folder (created; replaced as one set)")->required();
  cmd.flag("quiet", f.quiet, "no progress bar (drawn on a terminal for runs over a second)");
}

// The settings the options state, checked by the library against the options' names.
sim::FlightSettings settings_from(const FlyOptions& f) {
  sim::FlightSettings s = f.settings;
  try {
    s.controller = sim::controller_kind_from_name(f.controller);
  } catch (const InputError& e) {
    throw UsageError("--controller: " + e.message());
  }
  s.geometric_options.feed_forward = !f.no_feed_forward;
  s.criteria.max_tilt = f.max_tilt_deg * std::numbers::pi / 180.0;
  // The library's ranges, reported against the option that set them.
  const std::map<std::string, std::string> options = {
      {"control_rate", "--control-rate"},
      {"physics_dt", "--physics-dt"},
      {"log_rate", "--log-rate"},
      {"settle", "--settle"},
      {"max_rms_position_error", "--max-rms-error"},
      {"max_position_error", "--max-error"},
      {"max_final_position_error", "--max-final-error"}};
  with_option_names(options, [&] { sim::validate(s); });
  return s;
}

// One line per criterion: "  pass  max_position_error (trajectory) 0.0312 m <= 0.5 m".
void print_criteria(const sim::FlightResult& flight) {
  std::printf("criteria (windows: trajectory 0..%s s, run 0..%s s, end t = %s s):\n",
              g(flight.metrics.duration).c_str(),
              g(flight.metrics.duration + flight.settings.settle).c_str(),
              g(flight.metrics.duration + flight.settings.settle).c_str());
  for (const sim::CriterionResult& c : flight.criteria) {
    const bool angle = c.unit == "rad";
    const double k = angle ? 180.0 / std::numbers::pi : 1.0;
    const std::string unit = angle ? " deg" : c.unit.empty() ? "" : " " + c.unit;
    std::printf("  %s  %s (%s) %s%s <= %s%s\n", c.pass ? "pass" : "FAIL", c.name.c_str(),
                c.window.c_str(), g(c.value * k).c_str(), unit.c_str(), g(c.bound * k).c_str(),
                unit.c_str());
  }
}

}  // namespace

int cmd_fly(const Arguments& argv) {
  FlyOptions f;
  Command cmd("fly",
              "Plans a minimum-snap trajectory through WAYPOINTS (YAML or CSV, see flatflight "
              "plan --help; - for YAML on standard input), checks it against the vehicle's limits "
              "through the flatness map, and flies it in the simulator under the geometric "
              "controller with the flatness feed-forward.\nWrites DIR/trajectory.json, "
              "DIR/log.csv and DIR/summary.json.",
              "(WAYPOINTS | --trajectory FILE)");
  declare(cmd, f);
  if (!cmd.parse(argv)) return cmd.print_help();
  const bool from_file = cmd.has("trajectory");
  if (from_file == (cmd.positionals().size() == 1) || cmd.positionals().size() > 1) {
    throw UsageError("give either one WAYPOINTS file or --trajectory FILE (see --help)");
  }
  const std::filesystem::path out_dir = f.out;
  const model::Vehicle vehicle = model::preset(f.vehicle);
  const sim::FlightSettings settings = settings_from(f);

  const std::string source = from_file ? f.trajectory : cmd.positionals()[0];
  // Refuses an output folder that cannot be replaced as a whole before any work. The set may
  // also hold the waypoint file's world and the report of the run.
  std::vector<std::string> names = io::flight_file_names();
  names.insert(names.end(), {"world.json", "report.html"});
  io::OutputSet outputs(out_dir, names, {.inputs = {source}, .field = "--out"});

  // 1. The trajectory.
  trajectory::PiecewisePolynomial traj;
  std::optional<io::WaypointFile> waypoints;
  if (from_file) {
    std::vector<std::string> warnings;
    check_input(source, "--trajectory");
    traj = source == "-" ? io::parse_trajectory_json(read_stdin("--trajectory"), "-", &warnings)
                         : io::read_trajectory(source, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "flatflight fly: warning: %s\n", w.c_str());
  } else {
    check_input(source, "WAYPOINTS");
    const io::WaypointFile& file = waypoints.emplace(read_waypoints_or_stdin(source));
    const planning::PlannedTrajectory plan =
        planning::plan_waypoints(file, file.order.value_or(planning::kDefaultOrder), vehicle);
    traj = plan.trajectory;
    std::printf("plan: %zu waypoints from %s, %s, %d pieces, %s s, cost %s\n",
                file.waypoints.size(), source.c_str(), trajectory::order_words(plan.order).c_str(),
                traj.piece_count(), g(traj.total_duration()).c_str(), g(plan.cost).c_str());
  }

  sim::check_flyable(traj);
  // Bounded work before any: steps and samples from the trajectory's duration.
  with_option_names({{"physics_dt", "--physics-dt"}, {"log_rate", "--log-rate"}},
                    [&] { sim::check_work(traj.total_duration(), settings); });
  if (const sim::StartMismatch start = sim::start_mismatch(vehicle, traj, settings);
      !start.acceptable()) {
    std::fprintf(stderr, "flatflight fly: warning: %s (flown from there)\n",
                 start.describe().c_str());
  }

  // 2. and 3. Feasibility through the flatness map, then the flight.
  sim::FlightResult flight;
  {
    std::optional<ProgressBar> bar;
    sim::FlightSettings with_progress = settings;
    if (!f.quiet) {
      bar.emplace("flatflight fly: flying");
      with_progress.progress = bar->callback();
    }
    flight = sim::fly(vehicle, traj, with_progress);
  }
  const sim::FlightMetrics& m = flight.metrics;
  const flatness::FeasibilityReport& feasibility = flight.feasibility;
  std::printf("trajectory: max speed %s m/s, max acceleration %s m/s^2\n", g(m.max_speed).c_str(),
              g(m.max_acceleration).c_str());
  std::printf("feasibility (%s): %s\n", vehicle.name().c_str(),
              feasibility.feasible ? "within every rotor, rate, tilt and speed limit"
                                   : feasibility.describe().c_str());

  io::add_flight(outputs, flight, source);
  if (const auto own = waypoints ? file_world_json(*waypoints) : std::nullopt) {
    outputs.add("world.json", *own);  // the file's bounds, obstacles and window
  } else if (const auto world = from_file ? std::nullopt : world_beside(source)) {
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
  print_criteria(flight);
  if (!flight.passed()) {
    std::string failed;
    for (const sim::CriterionResult& c : flight.criteria) {
      if (!c.pass) failed += (failed.empty() ? "" : ", ") + c.name;
    }
    std::fprintf(stderr, "flatflight fly: error: the flight failed: %s%s (outputs written)\n",
                 failed.c_str(),
                 flight.diverged() ? (" (" + flight.simulation.message + ")").c_str() : "");
    return kExitCriterionFailed;
  }
  if (!feasibility.feasible) {
    std::fprintf(stderr, "flatflight fly: error: the trajectory is beyond the %s's limits: %s\n",
                 vehicle.name().c_str(), feasibility.describe().c_str());
    return kExitBeyondLimits;  // flown and written anyway: the log shows what the limits did
  }
  return report;
}

}  // namespace flatflight::cli

// flatflight plan: a minimum-derivative trajectory through the waypoints of a YAML or CSV
// file, written as a JSON trajectory, a Crazyflie CSV or samples.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "flatflight/trajectory/refit.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// What planning::plan certified (a file with obstacles, a window or a clearance).
void print_planned(const planning::Plan& p, const model::Vehicle& vehicle, bool bounds_defaulted) {
  std::printf("planner: %s, clearance required %s m (vehicle radius %s m), bounds %s\n",
              vehicle.name().c_str(), g(p.clearance_required).c_str(), g(p.radius).c_str(),
              bounds_defaulted ? "around the waypoints (+1 m)" : "from the file");
  if (p.clearance.obstacle >= 0 || p.clearance.upper < 1000.0) {
    std::printf(
        "clearance: certified >= %s m from the obstacles (closest %s m at t = %s s, "
        "obstacles[%d])\n",
        g(p.clearance.lower).c_str(), g(p.clearance.upper).c_str(), g(p.clearance.time).c_str(),
        p.clearance.obstacle);
  } else {
    std::printf("clearance: no obstacle within range\n");
  }
  if (p.window) {
    const planning::WindowPassage& w = *p.window;
    std::printf(
        "window: roll %s deg, speed %s m/s, thrust %s N, crossing at t = %s s; the box keeps "
        "certified >= %s m from the frame\n",
        g(w.roll * 180.0 / std::numbers::pi).c_str(), g(w.speed).c_str(), g(w.thrust).c_str(),
        g(p.window_time).c_str(), g(p.window_clearance.lower).c_str());
  }
  std::printf("feasibility (%s): %s\n", vehicle.name().c_str(),
              p.feasible ? "within every rotor, rate, tilt and speed limit"
                         : p.feasibility.describe().c_str());
}

}  // namespace

int cmd_plan(const Arguments& argv) {
  std::string out, format_name, order_name, vehicle_name = "crazyflie";
  io::TrajectoryWriteOptions write_options;
  long max_pieces = 0;
  Command cmd("plan",
              "Plans a minimum-snap (or -jerk, -acceleration) trajectory through the waypoints of "
              "a YAML file or a CSV with header t,x,y,z[,yaw]\n(t: the time each waypoint is "
              "reached; without it, durations come from a trapezoidal speed profile).\nRest to "
              "rest unless the file says otherwise. With bounds, obstacles, a window or a "
              "clearance in the file, the trajectory is planned\naround them for --vehicle and "
              "certified collision-free; world.json is written beside it.\nWAYPOINTS may be - "
              "(YAML on standard input). Formats: docs/formats.md.",
              "WAYPOINTS");
  cmd.text("out", out, "FILE", "where to write the trajectory")->required();
  cmd.text("format", format_name, "FORMAT", "json | crazyflie | samples")
      ->default_str("crazyflie for a .csv FILE, else json");
  cmd.text("order", order_name, "ORDER", "acc | jerk | snap: the derivative minimised")
      ->default_str("the file's, else snap");
  cmd.number("rate", write_options.sample_rate, "HZ", "sample rate for --format samples",
             Range::positive());
  cmd.integer("max-pieces", max_pieces, "K",
              "re-fit into at most K degree-7 pieces (C^3), reporting the position error (a "
              "Crazyflie holds 31)",
              Range::closed(1, 1e6))
      ->default_str("no re-fit");
  cmd.text("vehicle", vehicle_name, "PRESET",
           "crazyflie, hummingbird, plus, pico: the planner's radius, box and limits around "
           "obstacles, and the report's feasibility");
  if (!cmd.parse(argv)) return cmd.print_help();
  if (cmd.positionals().size() != 1) {
    throw UsageError("expected one WAYPOINTS file, got " +
                     std::to_string(cmd.positionals().size()) + " (see --help)");
  }
  io::TrajectoryFormat format = io::TrajectoryFormat::kJson;
  if (cmd.has("format")) {
    try {
      format = io::parse_trajectory_format(format_name);
    } catch (const InputError& e) {
      throw UsageError("--format: " + e.message());
    }
  } else if (out.size() >= 4 && out.substr(out.size() - 4) == ".csv") {
    format = io::TrajectoryFormat::kCrazyflie;
  }
  if (cmd.has("rate") && format != io::TrajectoryFormat::kSamples) {
    throw UsageError("--rate applies to --format samples only");
  }

  const std::filesystem::path input = cmd.positionals()[0];
  check_input(input, "WAYPOINTS");
  io::refuse_output_over_inputs(out, std::span(&input, 1), "--out");
  const io::WaypointFile file = read_waypoints_or_stdin(input);
  int order = file.order.value_or(planning::kDefaultOrder);
  if (cmd.has("order")) {
    try {
      order = trajectory::order_from_name(order_name);
    } catch (const InputError& e) {
      throw UsageError("--order: " + e.message());
    }
  }
  const model::Vehicle vehicle = model::preset(vehicle_name);
  const planning::PlannedTrajectory plan = planning::plan_waypoints(file, order, vehicle);
  const trajectory::PiecewisePolynomial& traj = plan.trajectory;

  std::optional<trajectory::RefitResult> refit;
  if (max_pieces > 0) {
    trajectory::RefitOptions refit_options;
    refit_options.max_pieces = static_cast<int>(max_pieces);
    refit = trajectory::refit(traj, refit_options);
  }
  const trajectory::PiecewisePolynomial& written = refit ? refit->trajectory : traj;
  // Exact maxima (Bernstein branch and bound), not samples.
  const auto speed = trajectory::max_norm(written, 1, 0, 3, 1e-9);
  const auto accel = trajectory::max_norm(written, 2, 0, 3, 1e-9);

  std::printf("waypoints: %zu from %s, %s, durations %s\n", file.waypoints.size(),
              file.source.c_str(), trajectory::order_words(order).c_str(),
              plan.plan                  ? "chosen by the planner around obstacles"
              : plan.durations_allocated ? "allocated (trapezoidal speed profile)"
                                         : "from the file's times");
  if (plan.plan) print_planned(*plan.plan, vehicle, !file.bounds);
  std::printf("pieces: %d (degree %d)\n", traj.piece_count(), traj.degree());
  std::printf("total time: %s s\n", g(traj.total_duration()).c_str());
  std::printf("cost: %s (sum over x, y, z of the integral of |d^%d p/dt^%d|^2)\n",
              g(plan.cost).c_str(), order, order);
  if (refit && refit->exact) {
    std::printf("refit: already %d pieces of degree <= 7, written exactly\n", traj.piece_count());
  } else if (refit) {
    std::printf(
        "refit: %d pieces of degree 7 (C^3), max position error %s m at t = %s s "
        "(bound %s m)\n",
        refit->trajectory.piece_count(), g(refit->max_position_error).c_str(),
        g(refit->max_position_error_time).c_str(), g(refit->position_error_bound).c_str());
  }
  std::printf("max speed: %s m/s at t = %s s\n", g(speed.value).c_str(), g(speed.time).c_str());
  std::printf("max acceleration: %s m/s^2 at t = %s s\n", g(accel.value).c_str(),
              g(accel.time).c_str());
  std::fflush(stdout);

  const auto warnings = io::write_trajectory(out, written, format, write_options);
  for (const auto& w : warnings) {
    std::fprintf(stderr, "flatflight plan: warning: %s%s\n", w.c_str(),
                 max_pieces > 0 ? "" : " (--max-pieces 31)");
  }
  std::printf("wrote: %s (%s)\n", out.c_str(), io::to_string(format).c_str());
  const std::filesystem::path out_path(out);
  const std::filesystem::path dir = out_path.has_parent_path() ? out_path.parent_path() : ".";
  io::ReportOptions report = plan_report_options(
      written, vehicle, file.source,
      format == io::TrajectoryFormat::kSamples ? "" : out_path.filename().string());
  report.world = world_beside(cmd.positionals()[0]);
  if (const auto world = file_world_json(file)) {  // the file's own world
    report.world = dir / "world.json";
    io::write_file_atomically(*report.world, *world);
    std::printf("wrote: %s (the world, for the report)\n", report.world->string().c_str());
  }
  const int report_status = write_run_report("plan", dir, report);
  if (plan.plan && !plan.plan->feasible) {
    std::fprintf(stderr, "flatflight plan: error: the trajectory is beyond the %s's limits: %s\n",
                 vehicle.name().c_str(), plan.plan->feasibility.describe().c_str());
    return 3;  // written anyway: the report shows where
  }
  return report_status;
}

}  // namespace flatflight::cli

// flatflight plan: a minimum-derivative trajectory through the waypoints of a YAML or CSV
// file, written as a JSON trajectory, a Crazyflie CSV or samples.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/trajectory/refit.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"out", true, "--out FILE         where to write the trajectory (required)"},
    {"format", true,
     "--format FORMAT    json | crazyflie | samples (default: crazyflie for a .csv FILE, "
     "else json)"},
    {"order", true,
     "--order ORDER      acc | jerk | snap: the derivative minimised (default: the file's, "
     "else snap)"},
    {"rate", true, "--rate HZ          sample rate for --format samples (default 100)"},
    {"max-pieces", true,
     "--max-pieces K     re-fit into at most K degree-7 pieces (C^3), reporting the "
     "position error (a Crazyflie holds 31)"},
};

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

}  // namespace

int cmd_plan(const Arguments& argv) {
  const Args args(argv, kOptions);
  if (args.help_requested()) {
    std::printf("%s", format_help("flatflight plan WAYPOINTS --out FILE [OPTIONS]",
                                  "Plans a minimum-snap (or -jerk, -acceleration) trajectory "
                                  "through the waypoints of a YAML file or a CSV with header "
                                  "t,x,y,z[,yaw]\n(t: the time each waypoint is reached; "
                                  "without it, durations come from a trapezoidal speed "
                                  "profile).\nRest to rest unless the file says otherwise. "
                                  "Formats: docs/formats.md.",
                                  kOptions)
                          .c_str());
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw UsageError("expected one WAYPOINTS file, got " +
                     std::to_string(args.positionals().size()) + " (see --help)");
  }
  const std::string out = args.string("out");
  io::TrajectoryFormat format = io::TrajectoryFormat::kJson;
  if (args.has("format")) {
    try {
      format = io::parse_trajectory_format(args.string("format"));
    } catch (const InputError& e) {
      throw UsageError("--format: " + e.message());
    }
  } else if (out.size() >= 4 && out.substr(out.size() - 4) == ".csv") {
    format = io::TrajectoryFormat::kCrazyflie;
  }
  if (args.has("rate") && format != io::TrajectoryFormat::kSamples) {
    throw UsageError("--rate applies to --format samples only");
  }
  io::TrajectoryWriteOptions write_options;
  write_options.sample_rate = args.number_or("rate", 100.0);
  if (!(write_options.sample_rate > 0.0)) throw UsageError("--rate: must be positive");
  const long max_pieces = args.integer_or("max-pieces", 0);
  if (args.has("max-pieces") && max_pieces < 1) throw UsageError("--max-pieces: must be >= 1");

  const std::filesystem::path input = args.positionals()[0];
  io::refuse_output_over_inputs(out, std::span(&input, 1), "--out");
  const io::WaypointFile file = io::read_waypoints(input);
  int order = file.order.value_or(planning::kDefaultOrder);
  if (args.has("order")) {
    try {
      order = trajectory::order_from_name(args.string("order"));
    } catch (const InputError& e) {
      throw UsageError("--order: " + e.message());
    }
  }
  const planning::PlannedTrajectory plan = planning::plan_waypoints(file, order);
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

  std::printf(
      "waypoints: %zu from %s, %s, durations %s\n", file.waypoints.size(), file.source.c_str(),
      trajectory::order_words(order).c_str(),
      plan.durations_allocated ? "allocated (trapezoidal speed profile)" : "from the file's times");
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
  io::ReportOptions report = plan_report_options(
      written, model::preset("crazyflie"), file.source,
      format == io::TrajectoryFormat::kSamples ? "" : out_path.filename().string());
  report.world = world_beside(args.positionals()[0]);
  return write_run_report("plan", out_path.has_parent_path() ? out_path.parent_path() : ".", report);
}

}  // namespace flatflight::cli

// flatflight report: rebuild report.html from a run's outputs (docs/report.md), and the
// paper figures with --figures.
#include <cstdio>
#include <filesystem>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/model/presets.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

namespace fs = std::filesystem;

// A plan folder holds a trajectory and none of a flight's or a study's files.
bool is_plan_folder(const fs::path& dir) {
  return fs::is_regular_file(dir / "trajectory.json") && !fs::exists(dir / "log.csv") &&
         !fs::exists(dir / "trials.csv") && !fs::exists(dir / "summary.json");
}

}  // namespace

int cmd_report(const Arguments& argv) {
  std::string kind, world, vehicle_name = "crazyflie", out, figures_dir;
  bool figures = false;
  Command cmd("report",
              "Writes report.html, one self-contained page (opens offline): the summary, a 3D "
              "replay and the time plots of the run in DIR (the outputs of fly, plan, basin or "
              "run; docs/report.md), or of a trajectory file through the flatness map.",
              "(DIR | TRAJECTORY)");
  cmd.text("kind", kind, "KIND", "fly | plan | basin | run")
      ->default_str("from the folder's files");
  cmd.text("world", world, "FILE", "obstacles and windows to draw")->default_str("DIR/world.json");
  cmd.text("vehicle", vehicle_name, "PRESET", "plan reports: the vehicle whose limits apply");
  cmd.text("out", out, "FILE", "where to write the report")->default_str("DIR/report.html");
  cmd.flag("figures", figures, "also write every plot as PNG and SVG (matplotlib)");
  cmd.text("figures-dir", figures_dir, "DIR", "where --figures writes")->default_str("DIR/figures");
  if (!cmd.parse(argv)) return cmd.print_help();
  if (cmd.positionals().size() != 1) {
    throw UsageError("expected one run folder or trajectory file (see --help)");
  }
  if (cmd.has("figures-dir") && !figures) {
    throw UsageError("--figures-dir applies with --figures only");
  }
  const fs::path target = cmd.positionals()[0];
  if (!fs::exists(target)) throw InputError("dir", "no such folder or file: " + target.string());
  io::ReportOptions options;
  if (cmd.has("kind")) {
    try {
      options.kind = io::parse_report_kind(kind);
    } catch (const InputError& e) {
      throw UsageError("--kind: " + e.message());
    }
  }
  if (cmd.has("world")) {
    options.world = fs::path(world);
    if (!fs::is_regular_file(*options.world)) {
      throw UsageError("--world: no such file: " + options.world->string());
    }
  }
  fs::path dir = target;
  const bool plan = fs::is_regular_file(target) || options.kind == io::ReportKind::kPlan ||
                    (options.kind == io::ReportKind::kAuto && is_plan_folder(target));
  if (cmd.has("vehicle") && !plan) throw UsageError("--vehicle applies to plan reports only");
  if (plan) {
    const fs::path file = fs::is_regular_file(target) ? target : target / "trajectory.json";
    dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    const trajectory::PiecewisePolynomial traj = io::read_trajectory(file);
    const model::Vehicle vehicle = model::preset(vehicle_name);
    io::ReportOptions p = plan_report_options(traj, vehicle, "", file.filename().string());
    p.world = options.world;
    options = std::move(p);
  }
  std::optional<fs::path> out_file;
  if (cmd.has("out")) out_file = fs::path(out);
  const int rc = write_run_report("report", dir, options, out_file);
  if (rc != 0) return rc;
  if (!io::report_bundle_available()) return 1;
  if (figures) {
    const fs::path report = out_file.value_or(dir / "report.html");
    const fs::path figures_path = cmd.has("figures-dir") ? fs::path(figures_dir) : dir / "figures";
    return write_figures("report", report, figures_path);
  }
  return 0;
}

}  // namespace flatflight::cli

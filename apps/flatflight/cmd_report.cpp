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

const std::vector<OptionSpec> kSpecs = {
    {"kind", true,
     "--kind KIND         fly | plan | basin | run (default: from the folder's files)"},
    {"world", true, "--world FILE        obstacles and windows to draw (default: DIR/world.json)"},
    {"vehicle", true,
     "--vehicle PRESET    plan reports: the vehicle whose limits apply (default crazyflie)"},
    {"out", true, "--out FILE          where to write the report (default DIR/report.html)"},
    {"figures", false, "--figures           also write every plot as PNG and SVG (matplotlib)"},
    {"figures-dir", true, "--figures-dir DIR   where --figures writes (default DIR/figures)"},
};

// A plan folder holds a trajectory and none of a flight's or a study's files.
bool is_plan_folder(const fs::path& dir) {
  return fs::is_regular_file(dir / "trajectory.json") && !fs::exists(dir / "log.csv") &&
         !fs::exists(dir / "trials.csv") && !fs::exists(dir / "summary.json");
}

}  // namespace

int cmd_report(const Arguments& argv) {
  const Args args(argv, kSpecs);
  if (args.help_requested()) {
    std::printf("%s",
                format_help("flatflight report (DIR | TRAJECTORY) [options]",
                            "Writes report.html, one self-contained page (opens offline): "
                            "the summary, a 3D replay and the time plots of the run in DIR "
                            "(the outputs of fly, plan, basin or run; docs/report.md), or of a "
                            "trajectory file through the flatness map.",
                            kSpecs)
                    .c_str());
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw UsageError("expected one run folder or trajectory file (see --help)");
  }
  if (args.has("figures-dir") && !args.has("figures")) {
    throw UsageError("--figures-dir applies with --figures only");
  }
  const fs::path target = args.positionals()[0];
  if (!fs::exists(target)) throw InputError("dir", "no such folder or file: " + target.string());
  io::ReportOptions options;
  if (args.has("kind")) {
    try {
      options.kind = io::parse_report_kind(args.string("kind"));
    } catch (const InputError& e) {
      throw UsageError("--kind: " + e.message());
    }
  }
  if (args.has("world")) {
    options.world = fs::path(args.string("world"));
    if (!fs::is_regular_file(*options.world)) {
      throw UsageError("--world: no such file: " + options.world->string());
    }
  }
  fs::path dir = target;
  const bool plan = fs::is_regular_file(target) || options.kind == io::ReportKind::kPlan ||
                    (options.kind == io::ReportKind::kAuto && is_plan_folder(target));
  if (args.has("vehicle") && !plan) throw UsageError("--vehicle applies to plan reports only");
  if (plan) {
    const fs::path file = fs::is_regular_file(target) ? target : target / "trajectory.json";
    dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    const trajectory::PiecewisePolynomial traj = io::read_trajectory(file);
    const model::Vehicle vehicle = model::preset(args.string_or("vehicle", "crazyflie"));
    io::ReportOptions p = plan_report_options(traj, vehicle, "", file.filename().string());
    p.world = options.world;
    options = std::move(p);
  }
  std::optional<fs::path> out;
  if (args.has("out")) out = fs::path(args.string("out"));
  const int rc = write_run_report("report", dir, options, out);
  if (rc != 0) return rc;
  if (!io::report_bundle_available()) return 1;
  if (args.has("figures")) {
    const fs::path report = out.value_or(dir / "report.html");
    const fs::path figures =
        args.has("figures-dir") ? fs::path(args.string("figures-dir")) : dir / "figures";
    return write_figures("report", report, figures);
  }
  return 0;
}

}  // namespace flatflight::cli

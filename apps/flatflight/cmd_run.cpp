// flatflight run: fly a scenario file (docs/scenarios.md) and check its pass criteria. The
// work is the library's (io::read_scenario, sim::run_scenario, io::write_run); this file
// parses the options, shows progress on a terminal, prints the figures and maps the result to
// the exit code: 0 every criterion passed, 3 the run was written but a criterion failed (as
// fly's 3: outputs written, the run did not meet its limits), 1 bad input or a diverged run
// (outputs kept up to then), 2 usage.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/io/run_files.hpp"
#include "flatflight/io/scenario_file.hpp"
#include "flatflight/sim/scenario.hpp"
#include "progress.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {
namespace {

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

}  // namespace

int cmd_run(const Arguments& argv) {
  std::string out;
  bool quiet = false;
  Command cmd("run",
              "Flies a scenario file (vehicles, controllers or sequenced phases, the world, "
              "criteria; docs/scenarios.md) and checks its pass criteria. Writes "
              "DIR/log-NAME.csv, DIR/summary.json, DIR/world.json and DIR/report.html. Exit 0 "
              "when every criterion passed, 4 when one failed.",
              "SCENARIO");
  cmd.text("out", out, "DIR", "output folder (created; files replaced atomically)")->required();
  cmd.flag("quiet", quiet, "no progress bar (drawn on a terminal for runs over a second)");
  if (!cmd.parse(argv)) return cmd.print_help();
  if (cmd.positionals().size() != 1) throw UsageError("expected one SCENARIO file (see --help)");
  const std::filesystem::path out_dir = out;
  const std::string& scenario_file = cmd.positionals()[0];
  const sim::Scenario scenario = io::read_scenario(scenario_file);
  // Refuses an output folder that cannot be replaced as a whole before any work.
  std::vector<std::string> names = io::run_file_names(scenario);
  names.push_back("report.html");
  io::OutputSet outputs(out_dir, names, {.inputs = io::run_inputs(scenario), .field = "--out"});
  std::optional<ProgressBar> progress;
  if (!quiet) progress.emplace("run");
  sim::ScenarioRunOptions options;
  if (progress) {
    options.progress = [&progress](double f) { progress->update(std::lround(1000.0 * f), 1000); };
  }
  const sim::ScenarioResult result = sim::run_scenario(scenario, options);
  io::add_run(outputs, scenario, result);
  const int report = add_run_report("run", outputs);
  outputs.commit();

  std::printf("scenario %s: %zu vehicle%s, %s s\n", scenario.name.c_str(), scenario.vehicles.size(),
              scenario.vehicles.size() == 1 ? "" : "s", g(scenario.settings.duration).c_str());
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const sim::VehicleOutcome& v : result.vehicles) {
    const sim::VehicleMetrics& m = v.metrics;
    std::printf(
        "  %s: RMS position error %s m (t = %s..%s s), max %s m, max tilt %s deg, max "
        "speed %s m/s, saturated %s s, %s\n",
        v.name.c_str(), g(m.rms_position_error).c_str(), g(m.tracking_start).c_str(),
        g(m.tracking_end).c_str(), g(m.max_position_error).c_str(), g(m.max_tilt * kDeg).c_str(),
        g(m.max_speed).c_str(), g(m.saturation_time).c_str(),
        m.recovered ? ("recovered at t = " + g(m.recovery_time) + " s").c_str() : "not recovered");
    if (m.min_window_clearance) {
      std::printf("    window clearance (box to frame, every physics step): %s m at t = %s s\n",
                  g(*m.min_window_clearance).c_str(), g(m.min_window_clearance_time).c_str());
    }
    if (m.min_obstacle_clearance) {
      std::printf("    obstacle clearance (sphere, every physics step): %s m at t = %s s\n",
                  g(*m.min_obstacle_clearance).c_str(), g(m.min_obstacle_clearance_time).c_str());
    }
    if (v.phases.size() > 1) {
      std::printf("    phases:");
      for (const sim::PhaseRecord& p : v.phases)
        std::printf(" %s %s-%s s%s", p.name.c_str(), g(p.start).c_str(), g(p.end).c_str(),
                    p.reason.empty() ? "" : (" (" + p.reason + ")").c_str());
      std::printf("\n");
    }
  }
  for (const sim::CriterionOutcome& c : result.criteria) {
    std::string value = "not measured";
    if (c.defined) {
      const bool ratio = c.criterion.ratio_to >= 0;
      const char* unit = ratio ? "" : sim::metric_unit(c.criterion.metric);
      value = g(c.value) + (*unit ? std::string(" ") + unit : std::string());
      if (!ratio && c.criterion.metric == sim::Metric::kMaxTilt)
        value += " (" + g(c.value * kDeg) + " deg)";
    }
    std::printf("  [%s] %s: %s\n", c.passed ? "pass" : "FAIL", c.name.c_str(), value.c_str());
  }
  std::printf("outputs: %s/{log-*.csv, summary.json, world.json, report.html}\n",
              out_dir.string().c_str());
  if (result.simulation.diverged) {
    std::fprintf(stderr, "flatflight run: error: %s (outputs kept up to then)\n",
                 result.simulation.message.c_str());
    return 1;
  }
  if (!result.passed) {
    std::fprintf(stderr, "flatflight run: error: criterion failed: %s\n", result.failure.c_str());
    return kExitCriterionFailed;
  }
  std::printf("pass: every criterion met\n");
  return report;
}

}  // namespace flatflight::cli

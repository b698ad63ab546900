// Scenario YAML: parse, then fly what parses for a few milliseconds and write its summary.
// Bad input must be an InputError. A run's verdict must mean what it says: `passed` only when
// every criterion was measured and met its bounds and nothing diverged, a failure always with
// its reason; every metric and criterion value finite; the summary JSON free of non-finite
// numbers and null, with the same "passed" as the result.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "flatflight/io/run_files.hpp"
#include "flatflight/io/scenario_file.hpp"
#include "flatflight/sim/scenario.hpp"
#include "fuzz_support.hpp"
#include "json_checks.hpp"

namespace {

using namespace flatflight;

// Work per input: a few thousand vehicle physics steps at most.
constexpr double kMaxDuration = 0.05;  // s
constexpr double kMaxSteps = 4000.0;

void check_metrics(const sim::VehicleMetrics& m) {
  const double values[] = {m.rms_position_error, m.max_position_error,  m.final_position_error,
                           m.max_tilt,           m.max_body_rate,       m.max_speed,
                           m.saturation_time,    m.min_tracking_margin, m.basin_guaranteed_fraction,
                           m.min_altitude,       m.tracking_start,      m.tracking_end};
  for (double v : values) fuzz::require(std::isfinite(v), "a non-finite metric");
  if (m.min_window_clearance) {
    fuzz::require(std::isfinite(*m.min_window_clearance), "a non-finite window clearance");
  }
  if (m.min_obstacle_clearance) {
    fuzz::require(std::isfinite(*m.min_obstacle_clearance), "a non-finite obstacle clearance");
  }
}

void check_verdict(const sim::ScenarioResult& result) {
  bool all = !result.simulation.diverged;
  for (const sim::CriterionOutcome& c : result.criteria) {
    fuzz::require(std::isfinite(c.value), "a non-finite criterion value: " + c.name);
    if (c.passed) {
      fuzz::require(c.defined, "a criterion passed with nothing measured: " + c.name);
      fuzz::require(!c.criterion.max || c.value <= *c.criterion.max,
                    "a criterion passed above its max: " + c.name);
      fuzz::require(!c.criterion.min || c.value >= *c.criterion.min,
                    "a criterion passed below its min: " + c.name);
    } else {
      fuzz::require(!c.reason.empty(), "a failed criterion without its reason: " + c.name);
    }
    all = all && c.passed;
  }
  fuzz::require(result.passed == all, "passed is not every criterion met and no divergence");
  fuzz::require(result.passed || !result.failure.empty(), "a failed run without its reason");
  for (const sim::VehicleOutcome& v : result.vehicles) check_metrics(v.metrics);
}

void check_summary(const std::string& text, bool passed) {
  const nlohmann::json j = nlohmann::json::parse(text);
  fuzz::require_finite_json(j, "summary.json");
  fuzz::require(j.at("passed").get<bool>() == passed, "summary.json's passed is not the run's");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Files named inside are read relative to a folder that does not exist; devices never.
  if (text.find("/dev/") != std::string_view::npos ||
      text.find("/proc") != std::string_view::npos) {
    return 0;
  }
  fuzz::expect_input_error_only([&] {
    sim::Scenario scenario = io::parse_scenario_yaml(text, "fuzz.yaml", "/nonexistent-fuzz-base");
    sim::validate(scenario);  // what the reader returns is valid
    scenario.settings.duration = std::min(scenario.settings.duration, kMaxDuration);
    const double steps = scenario.settings.duration / scenario.settings.physics_dt *
                         static_cast<double>(scenario.vehicles.size());
    if (!(steps <= kMaxSteps) || scenario.settings.duration * scenario.settings.log_rate > 1e4) {
      return;
    }
    const sim::ScenarioResult result = sim::run_scenario(scenario);
    check_verdict(result);
    check_summary(io::run_summary_json(scenario, result), result.passed);
  });
  return 0;
}

// `flatflight fly`'s guarantees below the CLI: a trajectory JSON (the bytes) flown by sim::fly
// with settings drawn from a hash of the bytes (controller, feed-forward, motor-lag
// compensation, control rate, physics step, log rate, settle, criteria bounds), at most a few
// thousand physics steps. Bad input must be an InputError; what flies must give criteria that
// mean what they say (passed() exactly when every criterion's value is within its bound and
// nothing diverged) and a summary.json with no null and no non-finite number, or an
// InputError refusing to write one.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "flatflight/io/flight_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/flight.hpp"
#include "fuzz_support.hpp"
#include "json_checks.hpp"

namespace {

using namespace flatflight;

constexpr double kMaxSteps = 4000.0;

// Settings from the hash's bits: every choice `fly` offers, within the documented ranges.
sim::FlightSettings settings_from(std::uint64_t h) {
  const auto take = [&h](int n) {
    const int v = static_cast<int>(h % static_cast<std::uint64_t>(n));
    h /= static_cast<std::uint64_t>(n);
    return v;
  };
  sim::FlightSettings s;
  s.controller = take(4) == 0 ? sim::ControllerKind::kHover : sim::ControllerKind::kGeometric;
  s.geometric_options.feed_forward = take(2) == 0;
  s.geometric_options.error_form =
      take(2) == 0 ? control::AttitudeErrorForm::kVee : control::AttitudeErrorForm::kRodrigues;
  s.motor_lag_compensation = take(2) == 0;
  const double rates[] = {1.0, 50.0, 100.0, 500.0, 1000.0};
  s.control_rate = rates[take(5)];
  const double steps[] = {1e-4, 5e-4, 1e-3};
  s.physics_dt = steps[take(3)];
  const double logs[] = {10.0, 100.0, 1000.0};
  s.log_rate = logs[take(3)];
  const double settles[] = {0.0, 0.01, 0.1};
  s.settle = settles[take(3)];
  const double bounds[] = {0.0, 1e-6, 0.05, 1.0, 1e6};
  s.criteria.max_rms_position_error = bounds[take(5)];
  s.criteria.max_position_error = bounds[take(5)];
  s.criteria.max_final_position_error = bounds[take(5)];
  s.criteria.max_tilt = bounds[take(5)];
  s.criteria.max_saturated_fraction = bounds[take(5)];
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const model::Vehicle vehicle = model::preset("crazyflie");
  fuzz::expect_input_error_only([&] {
    const trajectory::PiecewisePolynomial trajectory = io::parse_trajectory_json(text, "fuzz.json");
    sim::FlightSettings settings = settings_from(std::hash<std::string_view>{}(text));
    const double run = trajectory.total_duration() + settings.settle;
    if (!(run / settings.physics_dt <= kMaxSteps) || !(run * settings.log_rate <= 1e4)) return;
    // A control period must be a whole number of physics steps: take the nearest one.
    const double period =
        std::max(1.0, std::round(1.0 / (settings.control_rate * settings.physics_dt)));
    settings.control_rate = 1.0 / (period * settings.physics_dt);
    const sim::FlightResult flight = sim::fly(vehicle, trajectory, settings);
    bool all = true;
    for (const sim::CriterionResult& c : flight.criteria) {
      fuzz::require(std::isfinite(c.value), "a non-finite criterion value: " + c.name);
      fuzz::require(c.pass == (c.value <= c.bound),
                    "a criterion's verdict is not value <= bound: " + c.name + " " +
                        fuzz::exact(c.value) + " vs " + fuzz::exact(c.bound));
      all = all && c.pass;
    }
    fuzz::require(flight.passed() == all, "passed() is not every criterion passed");
    fuzz::require(!flight.diverged() || !flight.passed(), "a diverged flight passed");
    const nlohmann::json summary = nlohmann::json::parse(io::flight_summary_json(flight));
    fuzz::require_finite_json(summary, "summary.json");
    fuzz::require(summary.at("passed").get<bool>() == flight.passed(),
                  "summary.json's passed is not the flight's");
  });
  return 0;
}

// Scenario files (io/scenario_file.hpp): what a minimal file means (the documented defaults),
// degrees only in _deg keys, and errors naming the file, the line and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/io/scenario_file.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"

namespace {

using namespace flatflight;

const std::string kMinimal = R"(format: flatflight-scenario
version: 1
vehicles:
  - name: a
    preset: crazyflie
    controller: {type: geometric}
    reference: {hover: {position: [0, 0, 1]}}
)";

std::string error_of(const std::string& text) {
  try {
    io::parse_scenario_yaml(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioFile, MinimalFileHasTheDocumentedDefaults) {
  const sim::Scenario s = io::parse_scenario_yaml(kMinimal, "s.yaml");
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(s.settings.duration, 5.0);
  EXPECT_EQ(s.settings.physics_dt, sim::kDefaultPhysicsDt);
  EXPECT_EQ(s.settings.log_rate, sim::kDefaultLogRate);
  EXPECT_TRUE(s.world.ground);
  ASSERT_EQ(s.vehicles.size(), 1u);
  const sim::VehicleSpec& v = s.vehicles[0];
  EXPECT_EQ(v.control_rate, sim::kDefaultControlRate);
  EXPECT_EQ(v.controller.type, sim::ScenarioControllerType::kGeometric);
  EXPECT_EQ(v.controller.options.error_form, control::AttitudeErrorForm::kVee);
  EXPECT_EQ(v.reference.kind, sim::ReferenceSpec::Kind::kHover);
  EXPECT_EQ(v.reference.position, Eigen::Vector3d(0, 0, 1));
  EXPECT_TRUE(v.start.position.isZero());
}

TEST(ScenarioFile, DegreesOnlyWhereTheKeySaysDeg) {
  std::string text = kMinimal;
  text.replace(text.find("    controller"), 0,
               "    start: {attitude: {roll_deg: 90}, omega: [1, 2, 3]}\n");
  const sim::Scenario s = io::parse_scenario_yaml(text, "s.yaml");
  const Eigen::Matrix3d R = s.vehicles[0].start.R_WB;
  // Rolled 90 degrees about x: b2 points along +z.
  EXPECT_NEAR(R(2, 1), 1.0, 1e-12);
  EXPECT_EQ(s.vehicles[0].start.omega_B, Eigen::Vector3d(1, 2, 3));  // rad/s as given
}

TEST(ScenarioFile, ControllerChoices) {
  std::string text = kMinimal;
  text.replace(text.find("{type: geometric}"), std::string("{type: geometric}").size(),
               "{type: hover, attitude_error: rodrigues, rate: 250, gains: {position: [1, 2, 3]}}");
  const sim::Scenario s = io::parse_scenario_yaml(text, "s.yaml");
  const sim::VehicleSpec& v = s.vehicles[0];
  EXPECT_EQ(v.controller.type, sim::ScenarioControllerType::kHover);
  EXPECT_EQ(v.controller.options.error_form, control::AttitudeErrorForm::kRodrigues);
  EXPECT_EQ(v.control_rate, 250.0);
  EXPECT_EQ(v.controller.hover_gains.position, Eigen::Vector3d(1, 2, 3));
}

TEST(ScenarioFile, ErrorsNameFileLineAndKey) {
  std::string t = kMinimal;
  t.replace(t.find("controller:"), 11, "contrler:");
  EXPECT_EQ(error_of(t).substr(0, 36), "s.yaml:6: vehicles[0].contrler: unkn");

  t = kMinimal;
  t.replace(t.find("geometric"), 9, "pid");
  EXPECT_EQ(error_of(t),
            "s.yaml:6: vehicles[0].controller.type: expected one of geometric, hover, attitude, "
            "got 'pid'");

  t = kMinimal;
  t.replace(t.find("[0, 0, 1]"), 9, "[0, nan, 1]");
  EXPECT_EQ(
      error_of(t),
      "s.yaml:7: vehicles[0].reference.hover.position[1]: expected a finite number, got 'nan'");

  t = kMinimal;
  t.replace(t.find("version: 1"), 10, "version: 2");
  EXPECT_EQ(error_of(t), "s.yaml:2: version: expected 1, got '2'");

  t = kMinimal;
  t.replace(t.find("geometric"), 9, std::string(100000, 'q'));
  EXPECT_EQ(error_of(t),
            "s.yaml:6: vehicles[0].controller.type: expected one of geometric, hover, attitude, "
            "got 'qqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqq...' (100000 bytes)");

  t = kMinimal + "criteria:\n  - {vehicle: b, metric: max_tilt, max_deg: 30}\n";
  EXPECT_EQ(error_of(t), "s.yaml:9: criteria[0].vehicle: no vehicle named 'b'");

  t = kMinimal + "criteria:\n  - {vehicle: a, metric: tilt, max: 1}\n";
  EXPECT_NE(error_of(t).find("s.yaml:9: criteria[0].metric: unknown metric 'tilt' (known: "),
            std::string::npos)
      << error_of(t);

  t = kMinimal + "criteria:\n  - {vehicle: a, metric: max_speed, max_deg: 1}\n";
  EXPECT_EQ(error_of(t),
            "s.yaml:9: criteria[0].max_deg: only for angles (max_tilt); use max or min");

  t = kMinimal;
  t.replace(t.find("    reference"), 0, "    phases: []\n");
  EXPECT_EQ(error_of(t), "s.yaml:4: vehicles[0]: give either reference and controller, or phases");

  t = kMinimal +
      "world:\n  windows:\n    w: {centre: [1, 0, 1], normal: [1, 0, 0], long_axis: [0, 1, 0], "
      "long_side: 0.1, short_side: 0.3}\n";
  EXPECT_NE(error_of(t).find("s.yaml:10: world.windows.w.long_side"), std::string::npos)
      << error_of(t);

  t = kMinimal;
  t.replace(t.find("crazyflie"), 9, "mavic");
  EXPECT_NE(error_of(t).find("s.yaml:5: vehicles[0].preset: unknown preset 'mavic'"),
            std::string::npos)
      << error_of(t);
}

TEST(ScenarioFile, WindGustsAndDragKeys) {
  const sim::Scenario calm = io::parse_scenario_yaml(kMinimal, "s.yaml");
  EXPECT_TRUE(calm.wind.calm());
  EXPECT_EQ(calm.wind.drag.linear, 0.0);
  EXPECT_FALSE(calm.vehicles[0].drag.has_value());

  std::string t = kMinimal;
  t.replace(t.find("    controller"), 0, "    drag: {linear: 0.02}\n");
  t += "disturbances:\n"
       "  wind:\n"
       "    velocity: [1, 2, 0]\n"
       "    drag: {linear: 0.01, quadratic: 0.005}\n"
       "    gusts:\n"
       "      - {start: 1.5, duration: 0.5, peak: [0, 3, 0]}\n"
       "      - {duration: 2, peak: [1, 0, 0], hold: true}\n";
  const sim::Scenario s = io::parse_scenario_yaml(t, "s.yaml");
  EXPECT_EQ(s.wind.velocity_W, Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(s.wind.drag.linear, 0.01);
  EXPECT_EQ(s.wind.drag.quadratic, 0.005);
  ASSERT_EQ(s.wind.gusts.size(), 2u);
  EXPECT_EQ(s.wind.gusts[0].start, 1.5);
  EXPECT_EQ(s.wind.gusts[0].duration, 0.5);
  EXPECT_EQ(s.wind.gusts[0].peak_W, Eigen::Vector3d(0, 3, 0));
  EXPECT_FALSE(s.wind.gusts[0].hold);
  EXPECT_EQ(s.wind.gusts[1].start, 0.0);
  EXPECT_TRUE(s.wind.gusts[1].hold);
  ASSERT_TRUE(s.vehicles[0].drag.has_value());
  EXPECT_EQ(s.vehicles[0].drag->linear, 0.02);
  EXPECT_EQ(s.vehicles[0].drag->quadratic, 0.0);
  // The run's air: the vehicle's own drag in place of wind.drag.
  const sim::Wind w = sim::scenario_wind(s);
  ASSERT_EQ(w.vehicle_drag.size(), 1u);
  EXPECT_EQ(w.vehicle_drag[0].linear, 0.02);
  // Mid-gust (t = 1.75 s, the 1-cosine's peak) plus the held gust at 1.75 / 2 of its rise.
  const double rise = 0.5 * (1.0 - std::cos(std::numbers::pi * 1.75 / 2.0));
  EXPECT_NEAR((sim::wind_velocity(w, 1.75) - Eigen::Vector3d(1 + rise, 5, 0)).norm(), 0.0, 1e-15);

  std::string b =
      kMinimal + "disturbances:\n  wind: {gusts: [{start: 1, duration: 0, peak: [1, 0, 0]}]}\n";
  EXPECT_EQ(error_of(b), "s.yaml:9: disturbances.wind.gusts[0].duration: must be positive, got 0");
  b = kMinimal + "disturbances:\n  wind: {velocity: [1, 0, 0], gust: []}\n";
  EXPECT_EQ(error_of(b).substr(0, 42), "s.yaml:9: disturbances.wind.gust: unknown ");
  b = kMinimal + "disturbances:\n  wind: {drag: {linear: -1}}\n";
  EXPECT_EQ(error_of(b), "s.yaml:9: disturbances.wind.drag.linear: must not be negative, got -1");
  b = kMinimal;
  b.replace(b.find("    controller"), 0, "    drag: {quadratic: inf}\n");
  EXPECT_EQ(error_of(b),
            "s.yaml:6: vehicles[0].drag.quadratic: expected a finite number, got 'inf'");
}

// A vehicle's every field as a `params` mapping, to 17 digits (exact for doubles).
std::string params_yaml(const model::VehicleParams& p) {
  std::ostringstream o;
  o.precision(17);
  const auto vec = [&](const Eigen::Vector3d& v) {
    o << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  };
  o << "    params:\n      mass: " << p.mass << "\n      inertia: [";
  for (int r = 0; r < 3; ++r) {
    o << (r ? ", " : "");
    vec(p.inertia.row(r).transpose());
  }
  o << "]\n      gravity: " << p.gravity << "\n      linear_drag: ";
  vec(p.linear_drag);
  o << "\n      quadratic_drag: ";
  vec(p.quadratic_drag);
  o << "\n      radius: " << p.radius << "\n      tip_to_tip: " << p.tip_to_tip
    << "\n      body_height: " << p.body_height << "\n      rotor_radius: " << p.rotor_radius
    << "\n      limits: {max_speed: " << p.limits.max_speed
    << ", max_body_rate: " << p.limits.max_body_rate << ", max_tilt: " << p.limits.max_tilt
    << "}\n      rotors:\n";
  for (const model::Rotor& r : p.rotors) {
    o << "        - {position: ";
    vec(r.position_B);
    o << ", spin: " << r.spin << ", thrust_coefficient: " << r.thrust_coefficient
      << ", moment_coefficient: " << r.moment_coefficient << ", min_speed: " << r.min_speed
      << ", max_speed: " << r.max_speed << ", motor_time_constant: " << r.motor_time_constant
      << "}\n";
  }
  return o.str();
}

// A hover at 1 m kicked about x and y, 0.4 s: every state the preset and its written-out
// params fly.
const std::string kKicked = R"(format: flatflight-scenario
version: 1
settings: {duration: 0.4, log_rate: 500}
disturbances:
  impulses: [{time: 0.05, vehicle: a, linear: [0.01, 0, 0], angular: [1e-4, -5e-5, 2e-5]}]
vehicles:
  - name: a
    start: {position: [0, 0, 1]}
    controller: {type: geometric}
    reference: {hover: {position: [0.1, 0, 1]}}
)";

std::vector<sim::LogSample> fly(const std::string& vehicle_keys) {
  std::string t = kKicked;
  t.replace(t.find("    start"), 0, vehicle_keys);
  return sim::run_scenario(io::parse_scenario_yaml(t, "s.yaml")).simulation.logs.at(0).samples;
}

bool bit_identical(const std::vector<sim::LogSample>& a, const std::vector<sim::LogSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const model::State &x = a[i].state, &y = b[i].state;
    if (a[i].t != b[i].t || x.position != y.position || x.velocity != y.velocity ||
        x.R_WB != y.R_WB || x.omega_B != y.omega_B || x.rotor_speeds != y.rotor_speeds ||
        a[i].wrench != b[i].wrench || a[i].rotor_setpoints != b[i].rotor_setpoints)
      return false;
  }
  return true;
}

TEST(ScenarioFile, AVehicleWrittenInFullFliesBitIdenticalToItsPreset) {
  for (const char* preset : {"crazyflie", "hummingbird"}) {
    SCOPED_TRACE(preset);
    const model::VehicleParams p = model::preset_params(preset);
    const auto from_preset = fly("    preset: " + std::string(preset) + "\n");
    ASSERT_GT(from_preset.size(), 100u);
    const auto in_full = fly(params_yaml(p));
    EXPECT_TRUE(bit_identical(from_preset, in_full));
    // The check can fail: a last-digit change of one rotor's thrust coefficient shows.
    model::VehicleParams q = p;
    q.rotors[2].thrust_coefficient = std::nextafter(q.rotors[2].thrust_coefficient, 1.0);
    EXPECT_FALSE(bit_identical(from_preset, fly(params_yaml(q))));
  }
  // A preset with some fields given: the same as the overrides that say it.
  const auto overridden =
      fly("    preset: crazyflie\n    overrides: {mass: 0.032, motor_time_constant: 0.05}\n");
  const auto with_params = fly(
      "    preset: crazyflie\n    params:\n      mass: 0.032\n      rotors: [{motor_time_constant: "
      "0.05}, {motor_time_constant: 0.05}, {motor_time_constant: 0.05}, {motor_time_constant: "
      "0.05}]\n");
  EXPECT_TRUE(bit_identical(overridden, with_params));
}

TEST(ScenarioFile, BadParamsNameFileLineAndKey) {
  const std::string full = params_yaml(model::preset_params("crazyflie"));
  const auto with = [&](const std::string& keys) {
    std::string t = kMinimal;
    t.replace(t.find("    preset: crazyflie\n"), 22, keys);
    return error_of(t);
  };
  // Line 5 is `params:`, 6 mass, 7 inertia, ..., 15 limits, 16 rotors, 17.. the rotors.
  // The value of the n-th occurrence of `key: ` replaced.
  const auto set = [&](const std::string& key, const std::string& value, int n = 0) {
    std::string t = full;
    std::size_t at = t.find(key + ": ");
    while (n-- > 0) at = t.find(key + ": ", at + 1);
    const std::size_t begin = at + key.size() + 2;
    t.replace(begin, t.find_first_of(",}\n", begin) - begin, value);
    return t;
  };
  EXPECT_EQ(with(set("max_speed", "-1", 2)),
            "s.yaml:18: vehicles[0].params.rotors[1].max_speed: must be positive, got -1");
  EXPECT_EQ(with(set("mass", "0")).substr(0, 38), "s.yaml:6: vehicles[0].params.mass: mus")
      << with(set("mass", "0"));
  EXPECT_EQ(with(set("spin", "2", 2)),
            "s.yaml:19: vehicles[0].params.rotors[2].spin: must be 1 or -1");
  EXPECT_EQ(with(set("radius", "nan")),
            "s.yaml:11: vehicles[0].params.radius: expected a finite number, got 'nan'");
  std::string t;
  t = full;
  t.replace(t.find("      gravity"), 0, "      masss: 1\n");
  EXPECT_EQ(with(t).substr(0, 44), "s.yaml:8: vehicles[0].params.masss: unknown ") << with(t);
  t = full;
  t.replace(t.find("      mass"), t.find("      inertia") - t.find("      mass"), "");
  EXPECT_EQ(with(t), "s.yaml:6: vehicles[0].params.mass: missing");
  t = full;
  t.replace(t.find("        - {position"), 0, "        - {spin: 1}\n");
  EXPECT_EQ(with(t), "s.yaml:17: vehicles[0].params.rotors[0].position: missing");
  // Inertia that no rigid body has, at the inertia's line.
  EXPECT_NE(with("    preset: crazyflie\n    params: {inertia: [1, 1, 3]}\n")
                .find("s.yaml:6: vehicles[0].params.inertia: principal moments violate"),
            std::string::npos);
  // A model check on a field the preset gave: the line of the deepest key given.
  EXPECT_EQ(
      with("    preset: crazyflie\n    params:\n      rotors: [{min_speed: 3000}, {}, {}, {}]\n")
          .substr(0, 60),
      "s.yaml:7: vehicles[0].params.rotors[0].max_speed: must excee");
  EXPECT_EQ(with("    params: {mass: 1}\n    overrides: {mass: 2}\n").substr(0, 42),
            "s.yaml:6: vehicles[0].overrides: give eith");
  EXPECT_EQ(with(""), "s.yaml:4: vehicles[0]: give a preset or params");
}

TEST(ScenarioFile, TrajectoryFilesAreCountedAmongTheInputs) {
  std::string t = kMinimal;
  t.replace(t.find("{hover: {position: [0, 0, 1]}}"), 30, "{trajectory: crazyswarm-traj0.csv}");
  const std::filesystem::path base = std::filesystem::path(FLATFLIGHT_SOURCE_DIR) / "tests/data";
  const sim::Scenario s = io::parse_scenario_yaml(t, "s.yaml", base);
  ASSERT_EQ(s.inputs.size(), 1u);
  EXPECT_EQ(s.inputs[0], (base / "crazyswarm-traj0.csv").string());
  EXPECT_TRUE(io::parse_scenario_yaml(kMinimal, "s.yaml").inputs.empty());
}

TEST(ScenarioFile, MaxTiltCriterionInDegrees) {
  const std::string t = kMinimal + "criteria:\n  - {vehicle: a, metric: max_tilt, max_deg: 30}\n";
  const sim::Scenario s = io::parse_scenario_yaml(t, "s.yaml");
  ASSERT_EQ(s.criteria.size(), 1u);
  EXPECT_NEAR(*s.criteria[0].max, std::numbers::pi / 6, 1e-15);
}

TEST(ScenarioFile, EveryBundledScenarioReads) {
  for (const char* f :
       {"aggressive-tracking.yaml", "window-sequenced.yaml", "window-tracked.yaml",
        "obstacles.yaml", "pico.yaml", "collision-recovery.yaml", "gust-rejection.yaml"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(io::read_scenario(std::string(FLATFLIGHT_SOURCE_DIR) + "/scenarios/" + f));
  }
}

}  // namespace

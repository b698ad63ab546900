// Scenario files (io/scenario_file.hpp): what a minimal file means (the documented defaults),
// degrees only in _deg keys, and errors naming the file, the line and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/io/scenario_file.hpp"
#include "flatflight/math/so3.hpp"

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

TEST(ScenarioFile, MaxTiltCriterionInDegrees) {
  const std::string t = kMinimal + "criteria:\n  - {vehicle: a, metric: max_tilt, max_deg: 30}\n";
  const sim::Scenario s = io::parse_scenario_yaml(t, "s.yaml");
  ASSERT_EQ(s.criteria.size(), 1u);
  EXPECT_NEAR(*s.criteria[0].max, std::numbers::pi / 6, 1e-15);
}

TEST(ScenarioFile, EveryBundledScenarioReads) {
  for (const char* f : {"aggressive-tracking.yaml", "window-sequenced.yaml", "window-tracked.yaml",
                        "obstacles.yaml", "pico.yaml"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(io::read_scenario(std::string(FLATFLIGHT_SOURCE_DIR) + "/scenarios/" + f));
  }
}

}  // namespace

// Planar vehicles in scenario files: the model key, and every key a planar vehicle cannot use
// refused with the file, the line and the key.
#include <gtest/gtest.h>

#include <string>

#include "flatflight/error.hpp"
#include "flatflight/io/scenario_file.hpp"

namespace {

using namespace flatflight;

const std::string kPlanar = R"(format: flatflight-scenario
version: 1
world: {ground: false}
vehicles:
  - name: a
    model: planar
    preset: hummingbird
    start: {position: [0, 0, 1.5], attitude: {roll_deg: 20}}
    controller: {type: geometric}
    reference: {hover: {position: [0, 0.5, 1]}}
)";

std::string error_of(const std::string& text) {
  try {
    io::parse_scenario_yaml(text, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string t, const std::string& from, const std::string& to) {
  t.replace(t.find(from), from.size(), to);
  return t;
}

TEST(ScenarioFilePlanar, ModelKeyAndDefault) {
  const sim::Scenario s = io::parse_scenario_yaml(kPlanar, "p.yaml");
  EXPECT_EQ(s.vehicles[0].model, sim::VehicleModel::kPlanar);
  const sim::Scenario d =
      io::parse_scenario_yaml(replaced(kPlanar, "    model: planar\n", ""), "p.yaml");
  EXPECT_EQ(d.vehicles[0].model, sim::VehicleModel::k3d);
  EXPECT_EQ(error_of(replaced(kPlanar, "model: planar", "model: 2d")),
            "p.yaml:6: vehicles[0].model: expected one of 3d, planar, got '2d'");
}

TEST(ScenarioFilePlanar, WhatAPlanarVehicleCannotUse) {
  EXPECT_EQ(error_of(replaced(kPlanar, "[0, 0, 1.5]", "[0.1, 0, 1.5]")),
            "p.yaml:8: vehicles[0].start.position: a planar vehicle starts at x = 0");
  EXPECT_EQ(error_of(replaced(kPlanar, "roll_deg: 20", "pitch_deg: 20")),
            "p.yaml:8: vehicles[0].start.attitude: a planar vehicle's attitude is a roll about x");
  EXPECT_EQ(error_of(replaced(kPlanar, "[0, 0.5, 1]", "[1, 0.5, 1]")),
            "p.yaml:10: vehicles[0].reference.hover.position: a planar vehicle flies at x = 0");
  EXPECT_EQ(error_of(replaced(kPlanar, "{type: geometric}", "{type: attitude}")),
            "p.yaml:9: vehicles[0].controller.type: a planar vehicle flies geometric or hover");
  EXPECT_EQ(error_of(replaced(kPlanar, "{type: geometric}",
                              "{type: geometric, motor_lag_compensation: true}")),
            "p.yaml:9: vehicles[0].controller.motor_lag_compensation: not for a planar vehicle");
  EXPECT_EQ(
      error_of(replaced(kPlanar, "{hover: {position: [0, 0.5, 1]}}", "{analytic: {kind: circle}}")),
      "p.yaml:10: vehicles[0].reference.analytic: the analytic reference 'circle' leaves "
      "the y-z plane (x or yaw not 0)");
  EXPECT_EQ(error_of(replaced(kPlanar, "world: {ground: false}", "world: {ground: true}")),
            "p.yaml:3: world.ground: planar vehicles take no part in contact: give ground: false");
  const std::string plan = replaced(kPlanar, "    controller:",
                                    "    plan: {waypoints: [[0, 0, 1.5], [0.2, 1, 2]]}\n"
                                    "    controller:");
  EXPECT_EQ(error_of(plan),
            "p.yaml:9: vehicles[0].plan.waypoints[1]: a planar vehicle's waypoints lie at x = 0");
  const std::string mixed = kPlanar +
                            "  - name: b\n    preset: crazyflie\n    controller: {type: hover}\n"
                            "    reference: {hover: {position: [0, 0, 1]}}\n";
  EXPECT_EQ(error_of(mixed),
            "p.yaml:5: vehicles: planar and 3d vehicles do not fly in one scenario");
  const std::string pushed =
      kPlanar + "disturbances:\n  impulses:\n    - {time: 1, vehicle: a, linear: [0, 1, 0]}\n";
  EXPECT_EQ(error_of(pushed), "p.yaml:13: disturbances.impulses: planar vehicles take no impulses");
  const std::string windy = kPlanar + "disturbances:\n  wind: {velocity: [0, 1, 0]}\n";
  EXPECT_EQ(error_of(windy),
            "p.yaml:12: disturbances.wind: planar vehicles fly without wind (no drag model)");
}

// Errors found after reading (sim::validate) name the line of the key they are about.
TEST(ScenarioFileValidation, ErrorsNameTheKeysLine) {
  const std::string t = replaced(kPlanar, "world: {ground: false}",
                                 "world: {ground: false}\nsettings:\n  duration: 1\n"
                                 "  physics_dt: 2");
  EXPECT_EQ(error_of(t),
            "p.yaml:6: settings.physics_dt: must be positive and at most the duration");
}

}  // namespace

// Planar vehicles in the scenario runner: the flight and its log against a loop written out
// here from the planar model, mixer and controller (the runner's wiring: gains, rates, start,
// log columns), and the metrics against the log.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "flatflight/control/planar.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/scenario.hpp"

namespace {

using namespace flatflight;

sim::Scenario planar_scenario() {
  sim::VehicleSpec v;
  v.name = "p";
  v.model = sim::VehicleModel::kPlanar;
  v.preset = "hummingbird";
  v.params = model::preset_params("hummingbird");
  v.start = model::hover_state(model::Vehicle(v.params), Eigen::Vector3d(0, 0.4, 1.2));
  v.start.R_WB = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  v.start.omega_B = Eigen::Vector3d(-1.0, 0, 0);
  v.reference.kind = sim::ReferenceSpec::Kind::kHover;
  v.reference.position = Eigen::Vector3d(0, 0, 1);
  v.control_rate = 250.0;
  v.controller.gains.position = Eigen::Vector3d(9.0, 10.0, 12.0);
  v.controller.gains.attitude = Eigen::Vector3d(300.0, 1.0, 1.0);
  v.controller.gains.rate = Eigen::Vector3d(35.0, 1.0, 1.0);
  sim::Scenario s;
  s.name = "planar";
  s.world.ground = false;
  s.settings.duration = 3.0;
  s.settings.physics_dt = 5e-4;
  s.settings.log_rate = 100.0;
  s.vehicles = {v};
  return s;
}

TEST(PlanarScenario, FliesTheLoopItDescribes) {
  const sim::Scenario sc = planar_scenario();
  const sim::ScenarioResult r = sim::run_scenario(sc);
  ASSERT_FALSE(r.simulation.diverged);
  const sim::Log& log = r.simulation.logs.at(0);
  ASSERT_EQ(log.rotor_count, 2);
  ASSERT_EQ(log.samples.size(), 301u);

  // The same flight, written out: controller every 8 physics steps, mixer, rotor lag.
  const model::PlanarVehicle v = model::planar_vehicle(sc.vehicles[0].params);
  control::PlanarGains g;
  g.position = Eigen::Vector2d(10.0, 12.0);
  g.attitude = 300.0;
  g.rate = 35.0;
  const control::PlanarGeometricController c(v, g);
  model::PlanarVehicleState s = model::planar_hover_state(v, 0.4, 1.2);
  s.body.phi = 0.3;
  s.body.phi_dot = -1.0;
  Eigen::Vector2d w_cmd = s.rotor_speeds;
  const auto ref = control::PlanarReference::hover(0.0, 1.0);
  double worst = 0.0, max_roll = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    if (k % 8 == 0) {
      w_cmd =
          model::planar_speeds_from_forces(v, model::planar_mix(v, c.compute(s.body, ref)).forces);
    }
    if (k % 20 == 0) {
      const sim::LogSample& x = log.samples[static_cast<std::size_t>(k / 20)];
      EXPECT_NEAR(x.t, k * 5e-4, 1e-12);
      max_roll = std::max(max_roll, std::abs(s.body.phi));
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(s.body.phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
      worst = std::max(
          {worst, std::abs(x.state.position.y() - s.body.y),
           std::abs(x.state.position.z() - s.body.z), std::abs(x.state.velocity.y() - s.body.y_dot),
           std::abs(x.state.omega_B.x() - s.body.phi_dot), (x.state.R_WB - R).cwiseAbs().maxCoeff(),
           (x.state.rotor_speeds - s.rotor_speeds).cwiseAbs().maxCoeff() / 1e3,
           (x.rotor_setpoints - w_cmd).cwiseAbs().maxCoeff() / 1e3});
      EXPECT_EQ(x.state.position.x(), 0.0);
      EXPECT_EQ(x.state.omega_B.y(), 0.0);
      const model::PlanarInput u =
          model::planar_input_from_forces(v, model::planar_forces_from_speeds(v, s.rotor_speeds));
      EXPECT_NEAR(x.wrench[0], u.u1, 1e-12);
      EXPECT_NEAR(x.wrench[1], u.u2, 1e-12);
    }
    s = model::planar_vehicle_step(v, s, w_cmd, 5e-4);
  }
  EXPECT_LT(worst, 1e-12);

  // The metrics: the error starts at hypot(0.4, 0.2); the tilt is the largest |phi| logged.
  const sim::VehicleMetrics& m = r.vehicles[0].metrics;
  EXPECT_NEAR(m.max_position_error, std::hypot(0.4, 0.2), 1e-12);
  EXPECT_NEAR(m.max_tilt, max_roll, 1e-12);
  EXPECT_NEAR(m.min_altitude, 1.0 - sc.vehicles[0].params.radius, 0.02);
  EXPECT_TRUE(m.recovered);
  EXPECT_LT(m.final_position_error, 1e-3);
}

TEST(PlanarScenario, StartsOnItsReference) {
  sim::Scenario sc = planar_scenario();
  sim::VehicleSpec& v = sc.vehicles[0];
  // y = 0.5 t^3 - 0.1 t^4, z = 1 + 0.2 t^2 on [0, 2] s; on_reference takes its flat state.
  std::vector<double> coefficients(3 * 6, 0.0);
  // Layout: per piece, per dimension, powers 0..5 (trajectory/piecewise_polynomial.hpp).
  coefficients[6 + 3] = 0.5;
  coefficients[6 + 4] = -0.1;
  coefficients[12 + 0] = 1.0;
  coefficients[12 + 2] = 0.2;
  v.reference.kind = sim::ReferenceSpec::Kind::kTrajectory;
  v.reference.trajectory = trajectory::PiecewisePolynomial(3, 5, {2.0}, coefficients);
  v.start_on_reference = true;
  sc.settings.duration = 1.9;  // within the trajectory (held at rest after its end)
  const sim::ScenarioResult r = sim::run_scenario(sc);
  const sim::VehicleMetrics& m = r.vehicles[0].metrics;
  // Started in the reference's state; it flies the feed-forward, off only by the rotors' lag.
  const sim::LogSample& first = r.simulation.logs[0].samples[0];
  EXPECT_EQ(first.state.position, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(first.state.velocity.norm(), 0.0, 1e-15);
  EXPECT_LT(m.max_position_error, 0.01);
  EXPECT_GT(m.max_tilt, 0.1);
}

}  // namespace

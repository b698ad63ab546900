// sim::fly, the main job's last stage, checked against what it is made of: the metrics
// recomputed from the log and the trajectory, the feasibility report against a direct check,
// the settings' validation, and io::write_flight's files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flatflight/error.hpp"
#include "flatflight/io/flight_files.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/sim/flight.hpp"

namespace flatflight::sim {
namespace {

trajectory::PiecewisePolynomial three_waypoints() {
  const io::WaypointFile f =
      io::parse_waypoints_yaml("waypoints: [[0, 0, 1], [1, 0.5, 1.2], [2, 0, 1]]", "w.yaml");
  return planning::plan_waypoints(f).trajectory;
}

TEST(Fly, MetricsAreThoseOfTheLogAndTheTrajectory) {
  const model::Vehicle v = model::preset("crazyflie");
  const trajectory::PiecewisePolynomial traj = three_waypoints();
  FlightSettings settings;
  settings.settle = 0.5;
  const FlightResult r = fly(v, traj, settings);
  ASSERT_FALSE(r.diverged()) << r.simulation.message;
  const double T = traj.total_duration();
  EXPECT_EQ(r.metrics.duration, T);
  // Tracking errors from the logged states and the trajectory itself.
  double sum_sq = 0.0, worst = 0.0, worst_tilt = 0.0;
  int n = 0;
  for (const LogSample& s : r.log().samples) {
    const Eigen::VectorXd p = traj.evaluate(std::min(s.t, T));
    const double e = (s.state.position - p.head<3>()).norm();
    if (s.t <= T) {
      sum_sq += e * e;
      ++n;
    }
    worst = std::max(worst, e);
    worst_tilt = std::max(worst_tilt, std::acos(std::clamp(s.state.R_WB(2, 2), -1.0, 1.0)));
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(r.metrics.rms_position_error, std::sqrt(sum_sq / n), 1e-12);
  EXPECT_NEAR(r.metrics.max_position_error, worst, 1e-12);
  EXPECT_NEAR(r.metrics.max_tilt, worst_tilt, 1e-12);
  EXPECT_LT(r.metrics.max_position_error, 0.02);
  // The exact speed maximum bounds every sample and is reached by one to 1e-6.
  double sampled = 0.0;
  for (double t = 0.0; t <= T; t += 1e-3) sampled = std::max(sampled, traj.evaluate(t, 1).norm());
  EXPECT_GE(r.metrics.max_speed, sampled - 1e-12);
  EXPECT_LT(r.metrics.max_speed, sampled + 1e-5);
  EXPECT_EQ(r.feasibility.feasible, flatness::check_feasibility(traj, v).feasible);
  EXPECT_TRUE(r.feasibility.feasible);
  // The run lasts the trajectory plus the settling time, logged at the log rate.
  EXPECT_NEAR(r.log().samples.back().t, T + settings.settle, 1.0 / settings.log_rate);
}

TEST(Fly, ControllerKindsAndMotorLagAreTheControllersTheyName) {
  const model::Vehicle v = model::preset("hummingbird");
  const trajectory::PiecewisePolynomial traj = three_waypoints();
  FlightSettings s;
  s.settle = 0.0;
  const double geometric = fly(v, traj, s).metrics.rms_position_error;
  s.motor_lag_compensation = true;
  const double compensated = fly(v, traj, s).metrics.rms_position_error;
  s.motor_lag_compensation = false;
  s.controller = ControllerKind::kHover;
  const double hover = fly(v, traj, s).metrics.rms_position_error;
  // The hummingbird's 50 ms motor lag: compensation removes most of the lag error.
  EXPECT_LT(compensated, 0.5 * geometric);
  EXPECT_NE(hover, geometric);
  EXPECT_EQ(controller_kind_from_name("hover"), ControllerKind::kHover);
  EXPECT_THROW(controller_kind_from_name("pid"), InputError);
}

TEST(Fly, BadSettingsNameTheSetting) {
  const model::Vehicle v = model::preset("crazyflie");
  const trajectory::PiecewisePolynomial traj = three_waypoints();
  const auto field = [&](FlightSettings s) {
    try {
      fly(v, traj, s);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  FlightSettings s;
  s.settle = -1.0;
  EXPECT_EQ(field(s), "settle");
  s = {};
  s.control_rate = 0.0;
  EXPECT_EQ(field(s), "control_rate");
  s = {};
  s.physics_dt = std::nan("");
  EXPECT_EQ(field(s), "physics_dt");
}

TEST(WriteFlight, WritesTheThreeFilesFromTheResult) {
  const model::Vehicle v = model::preset("crazyflie");
  FlightSettings s;
  s.settle = 0.2;
  const FlightResult r = fly(v, three_waypoints(), s);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "flatflight_test_write_flight";
  std::filesystem::remove_all(dir);
  const io::FlightFiles files = io::write_flight(dir, r, "w.yaml");
  std::ifstream in(files.summary);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["source"], "w.yaml");
  EXPECT_EQ(j["vehicle"], "crazyflie");
  EXPECT_EQ(j["controller"], "geometric");
  EXPECT_EQ(j["feasible"], r.feasibility.feasible);
  EXPECT_EQ(j["rms_position_error_m"], r.metrics.rms_position_error);
  EXPECT_EQ(j["pieces"], r.trajectory.piece_count());
  std::ifstream log(files.log);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(log, line)) ++lines;
  EXPECT_EQ(lines, r.log().samples.size() + 1);  // header + one row a sample
  EXPECT_TRUE(std::filesystem::exists(files.trajectory));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flatflight::sim

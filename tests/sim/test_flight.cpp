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
    if (s.t <= T) {  // RMS and maximum on the same window, the trajectory's
      sum_sq += e * e;
      ++n;
      worst = std::max(worst, e);
    }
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
  // Ranges and caps: a log rate of 0 would give figures from no samples; 1e-9 s physics steps
  // over a 3 s flight are beyond the work cap; a negative criterion bound.
  s = {};
  s.log_rate = 0.0;
  EXPECT_EQ(field(s), "log_rate");
  s = {};
  s.log_rate = 0.1;  // fewer than 2 samples over the trajectory
  EXPECT_EQ(field(s), "log_rate");
  s = {};
  s.physics_dt = 1e-9;
  EXPECT_EQ(field(s), "physics_dt");
  s = {};
  s.physics_dt = 1e-7;
  s.settle = 1e5;  // 1e12 steps
  EXPECT_EQ(field(s), "physics_dt");
  s = {};
  s.criteria.max_tilt = -1.0;
  EXPECT_EQ(field(s), "max_tilt");
  const FlightWork w = estimate_work(1e300, FlightSettings{});
  EXPECT_GT(w.physics_steps, 1e303L);  // no overflow to a negative or wrapped count
}

// Each criterion against its own definition (value <= bound), a NaN measure failing, and the
// windows: a flight whose error is large only during the settle time passes the trajectory
// figures and fails the final one.
TEST(FlightCriteria, EvaluateComparesEachFigureWithItsBound) {
  FlightCriteria c;
  FlightMetrics m;
  m.rms_position_error = 0.1;
  m.max_position_error = 0.6;  // > 0.5
  m.final_position_error = std::nan("");
  m.max_tilt = 1.0;
  m.saturated_fraction = 0.25;  // == bound passes
  const std::vector<CriterionResult> r = evaluate(c, m, true);
  ASSERT_EQ(r.size(), 6u);
  const auto pass = [&](const std::string& name) {
    for (const auto& x : r) {
      if (x.name == name) return x.pass;
    }
    ADD_FAILURE() << name;
    return false;
  };
  EXPECT_TRUE(pass("rms_position_error"));
  EXPECT_FALSE(pass("max_position_error"));
  EXPECT_FALSE(pass("final_position_error"));
  EXPECT_TRUE(pass("max_tilt"));
  EXPECT_TRUE(pass("saturated_fraction"));
  EXPECT_FALSE(pass("diverged"));
  c.require_not_diverged = false;
  EXPECT_EQ(evaluate(c, m, true).size(), 5u);
}

TEST(FlightCriteria, TheHoverControllerOnAFastCircleFailsAndTheGeometricPasses) {
  const model::Vehicle v = model::preset("crazyflie");
  const io::WaypointFile f = io::parse_waypoints_yaml(
      "waypoints: [[0, 0, 1], [2, 2, 1], [4, 0, 1], [2, -2, 1], [0, 0, 1]]\ntime_allocation: "
      "{max_speed: 6.0, max_acceleration: 12.0}\n",
      "w.yaml");
  const trajectory::PiecewisePolynomial traj = planning::plan_waypoints(f).trajectory;
  FlightSettings s;
  s.motor_lag_compensation = true;
  const FlightResult geometric = fly(v, traj, s);
  EXPECT_TRUE(geometric.passed()) << geometric.metrics.max_position_error;
  s.controller = ControllerKind::kHover;
  const FlightResult hover = fly(v, traj, s);
  EXPECT_FALSE(hover.passed());
  EXPECT_GT(hover.metrics.max_position_error, s.criteria.max_position_error);
  // passed() is the conjunction of the criteria listed.
  bool all = true;
  for (const auto& c : hover.criteria) all = all && c.pass;
  EXPECT_EQ(hover.passed(), all);
}

// The progress callback counts the run's physics steps up to their total, 1000 to 2000 calls.
TEST(FlightProgress, CountsPhysicsStepsToTheEnd) {
  const model::Vehicle v = model::preset("crazyflie");
  const trajectory::PiecewisePolynomial traj = three_waypoints();
  FlightSettings s;
  long calls = 0, last = -1, total = 0;
  bool increasing = true;
  s.progress = [&](long done, long of) {
    ++calls;
    increasing = increasing && done > last;
    last = done;
    total = of;
  };
  fly(v, traj, s);
  EXPECT_TRUE(increasing);
  EXPECT_EQ(last, total);
  EXPECT_NEAR(static_cast<double>(total),
              static_cast<double>(estimate_work(traj.total_duration(), s).physics_steps), 1.0);
  EXPECT_GE(calls, 1000);
  EXPECT_LE(calls, 2002);  // steps / (steps / 1000), rounded down, and the end
}

// A trajectory that starts at 2 m/s while the vehicle starts at rest: the mismatch is
// measured before flying (the CLI warns with it).
TEST(FlightCriteria, StartMismatchIsMeasuredFromTheInitialState) {
  const model::Vehicle v = model::preset("crazyflie");
  trajectory::PiecewisePolynomial traj = three_waypoints();
  FlightSettings s;
  EXPECT_TRUE(start_mismatch(v, traj, s).acceptable());
  EXPECT_LT(start_mismatch(v, traj, s).velocity, 1e-9);
  model::State moving = initial_state(v, traj, s);
  moving.velocity = Eigen::Vector3d(0.0, 2.0, 0.0);
  moving.position.x() += 0.3;
  s.initial = moving;
  const StartMismatch m = start_mismatch(v, traj, s);
  EXPECT_NEAR(m.velocity, 2.0, 1e-9);
  EXPECT_NEAR(m.position, 0.3, 1e-9);
  EXPECT_FALSE(m.acceptable());
  EXPECT_NEAR(fly(v, traj, s).start.velocity, 2.0, 1e-9);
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
  EXPECT_EQ(j["passed"], r.passed());
  ASSERT_EQ(j["criteria"].size(), r.criteria.size());
  EXPECT_EQ(j["criteria"][1]["name"], "max_position_error");
  EXPECT_EQ(j["criteria"][1]["value"], r.metrics.max_position_error);
  EXPECT_EQ(j["criteria"][1]["limit"], s.criteria.max_position_error);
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

// Every bundled scenario run end to end through the binary (`flatflight run`): exit 0, every
// criterion passed in summary.json, and the summary's figures recomputed independently from
// the written logs (RMS and maximum position error from the position and reference columns,
// maximum tilt from the quaternion). Each broken variant (scenarios/broken/) exits 4 and
// names the failed criterion.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;
using nlohmann::json;

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) c.names.push_back(f);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream r(line);
    for (std::string f; std::getline(r, f, ',');) row.push_back(std::stod(f));
    c.rows.push_back(row);
  }
  return c;
}

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flatflight_scenarios_" + name);
  fs::remove_all(d);
  return d;
}

json run_scenario(const std::string& file, int expected_exit, std::string* output = nullptr) {
  const fs::path scenario = fs::path(FLATFLIGHT_SOURCE_DIR) / "scenarios" / file;
  const fs::path out = out_dir(fs::path(file).stem().string());
  const auto r = run_cli("run " + scenario.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  if (output) *output = r.output;
  EXPECT_TRUE(fs::exists(out / "summary.json")) << r.output;
  json s = json::parse(slurp(out / "summary.json"));
  s["_dir"] = out.string();
  return s;
}

const json& vehicle(const json& s, const std::string& name) {
  for (const json& v : s["vehicles"])
    if (v["name"] == name) return v;
  ADD_FAILURE() << "no vehicle " << name;
  return s["vehicles"][0];
}

// The summary's tracking figures against the log they came from.
void check_against_log(const json& s, const std::string& name) {
  const json& v = vehicle(s, name);
  const Csv log = read_csv(fs::path(s["_dir"].get<std::string>()) / v["log"].get<std::string>());
  const int x = log.col("x"), xr = log.col("x_ref"), qw = log.col("qw"), phase = log.col("phase");
  ASSERT_GE(x, 0);
  ASSERT_GE(xr, 0);
  ASSERT_GE(phase, 0);
  double max_e = 0.0, max_tilt = 0.0, sum = 0.0;
  long n = 0;
  for (const auto& row : log.rows) {
    double e2 = 0.0;
    for (int k = 0; k < 3; ++k) e2 += std::pow(row[x + k] - row[xr + k], 2);
    const double e = std::sqrt(e2);
    sum += e2;
    ++n;
    max_e = std::max(max_e, e);
    // Tilt from the quaternion: R33 = 1 - 2 (qx^2 + qy^2).
    const double r33 = 1.0 - 2.0 * (std::pow(row[qw + 1], 2) + std::pow(row[qw + 2], 2));
    max_tilt = std::max(max_tilt, std::acos(std::clamp(r33, -1.0, 1.0)));
  }
  const json& m = v["metrics"];
  EXPECT_NEAR(m["max_tilt_rad"].get<double>(), max_tilt, 1e-9);
  // Without attitude-only phases, every sample is tracked.
  bool attitude_phase = false;
  for (const auto& row : log.rows) attitude_phase = attitude_phase || row[phase] != 0.0;
  if (!attitude_phase) {
    EXPECT_NEAR(m["max_position_error_m"].get<double>(), max_e, 1e-9 * (1.0 + max_e));
    EXPECT_NEAR(m["rms_position_error_m"].get<double>(), std::sqrt(sum / static_cast<double>(n)),
                1e-9 * (1.0 + max_e));
  }
}

void expect_all_passed(const json& s) {
  EXPECT_TRUE(s["passed"].get<bool>());
  for (const json& c : s["criteria"]) EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
}

TEST(BundledScenarios, AggressiveTrackingGeometricPassesHoverFails) {
  const json s = run_scenario("aggressive-tracking.yaml", 0);
  expect_all_passed(s);
  check_against_log(s, "geometric");
  check_against_log(s, "hover");
  const json& g = vehicle(s, "geometric")["metrics"];
  const json& h = vehicle(s, "hover")["metrics"];
  // Far from hover: 5 m/s and past 60 degrees of tilt.
  EXPECT_GE(g["max_speed_mps"].get<double>(), 4.8);
  EXPECT_GE(g["max_tilt_rad"].get<double>(), 60.0 * M_PI / 180.0);
  EXPECT_LE(g["rms_position_error_m"].get<double>(), 0.05);
  // The linear controller, on the same reference, loses it.
  EXPECT_GE(h["rms_position_error_m"].get<double>(), 1.0);
}

TEST(BundledScenarios, WindowSequencedPassesWithThreeControllers) {
  const json s = run_scenario("window-sequenced.yaml", 0);
  expect_all_passed(s);
  check_against_log(s, "plus");
  const json& v = vehicle(s, "plus");
  std::vector<std::string> phases;
  for (const json& p : v["phases"]) phases.push_back(p["name"]);
  EXPECT_EQ(phases, (std::vector<std::string>{"momentum", "roll through", "level", "hover"}));
  // The flown clearance against the plan's certified one (the attitude controller holds the
  // passage's constant attitude, so the box flies the planned parabola to within mm).
  const double flown = v["metrics"]["min_window_clearance_m"].get<double>();
  const double planned = v["plan"]["window_clearance_lower_m"].get<double>();
  EXPECT_GT(flown, 0.005);
  EXPECT_NEAR(flown, planned, 0.003);
}

TEST(BundledScenarios, WindowTrackedPassesAndComparesWithSequenced) {
  const json t = run_scenario("window-tracked.yaml", 0);
  expect_all_passed(t);
  check_against_log(t, "plus");
  const json& m = vehicle(t, "plus")["metrics"];
  EXPECT_LE(m["max_position_error_m"].get<double>(), 0.02);
  EXPECT_GT(m["min_window_clearance_m"].get<double>(), 0.005);
}

TEST(BundledScenarios, ObstaclesKeepsTheCertifiedClearanceInFlight) {
  const json s = run_scenario("obstacles.yaml", 0);
  expect_all_passed(s);
  check_against_log(s, "crazyflie");
  const json& v = vehicle(s, "crazyflie");
  // The plan certifies the centre's distance; the sphere's is that minus the radius (66 mm),
  // and the flight departs from the plan by at most its maximum position error.
  const double flown = v["metrics"]["min_obstacle_clearance_m"].get<double>();
  const double certified = v["plan"]["clearance_lower_m"].get<double>() - 0.066;
  const double error = v["metrics"]["max_position_error_m"].get<double>();
  EXPECT_GE(v["plan"]["clearance_lower_m"].get<double>(), 0.15);
  EXPECT_NEAR(flown, certified, error + 1e-6);
}

TEST(BundledScenarios, PicoAtTopSpeedInsideItsBasin) {
  const json s = run_scenario("pico.yaml", 0);
  expect_all_passed(s);
  for (const char* v : {"pico", "crazyflie", "hummingbird"}) check_against_log(s, v);
  const json& p = vehicle(s, "pico")["metrics"];
  EXPECT_GE(p["max_speed_mps"].get<double>(), 5.9);
  EXPECT_DOUBLE_EQ(p["basin_guaranteed_fraction"].get<double>(), 1.0);
  // The same kick in body rate: the pico saturates least.
  EXPECT_LT(p["saturation_time_s"].get<double>(),
            vehicle(s, "crazyflie")["metrics"]["saturation_time_s"].get<double>());
}

// The logged velocities across the first impact against the impulse the contact log reports:
// b gains impulse / m, a loses as much (momentum conserved), to what thrust and gravity add in
// one log period (2 ms: under 0.01 m/s).
TEST(BundledScenarios, CollisionRecoveryBothRecoverAndTheImpulseMatchesTheLogs) {
  const json s = run_scenario("collision-recovery.yaml", 0);
  expect_all_passed(s);
  ASSERT_FALSE(s["contacts"].empty());
  const json& first = s["contacts"][0];
  EXPECT_EQ(first["vehicles"], json::array({"a", "b"}));
  // 2 m/s closing head-on; along the contact normal (tilted by the 1 cm offsets) 1.73 m/s.
  EXPECT_GT(first["relative_speed"].get<double>(), 1.5);
  EXPECT_LE(first["relative_speed"].get<double>(), 2.0 + 1e-9);
  const double t = first["time"].get<double>();
  const double mass = 0.03;  // the crazyflie preset's (docs/vehicles.md)
  const auto velocity_change = [&](const std::string& name) {
    const Csv log = read_csv(fs::path(s["_dir"].get<std::string>()) / ("log-" + name + ".csv"));
    const int ct = log.col("t"), cv = log.col("vx");
    std::size_t k = 0;
    while (k + 1 < log.rows.size() && log.rows[k + 1][ct] < t - 1e-9) ++k;
    std::vector<double> dv(3);
    for (int i = 0; i < 3; ++i) dv[i] = log.rows[k + 1][cv + i] - log.rows[k][cv + i];
    return dv;
  };
  const std::vector<double> da = velocity_change("a"), db = velocity_change("b");
  for (int i = 0; i < 3; ++i) {
    const double j = first["impulse"][i].get<double>();
    EXPECT_NEAR(db[i], j / mass, 0.01) << "axis " << i;
    EXPECT_NEAR(da[i], -j / mass, 0.01) << "axis " << i;
  }
  for (const char* v : {"a", "b"}) {
    check_against_log(s, v);
    EXPECT_LT(vehicle(s, v)["metrics"]["final_position_error_m"].get<double>(), 0.005);
  }
}

// The mean wind's steady offset against the geometric PD law's analytic one, F / (m K_p)
// (no integral term: m K_p e = F_drag), and at every log sample the logged acceleration
// (central differences of the logged velocity) against thrust, gravity and the drag law on the
// air-relative velocity, the wind recomputed here from the 1-cosine formula.
TEST(BundledScenarios, GustRejectionHoldsTheAnalyticOffsetAndTheDragLaw) {
  const json s = run_scenario("gust-rejection.yaml", 0);
  expect_all_passed(s);
  check_against_log(s, "crazyflie");
  const Csv log = read_csv(fs::path(s["_dir"].get<std::string>()) / "log-crazyflie.csv");
  const double m = 0.03, g = 9.81, kp = 16.0;  // the preset's mass, the default K_p
  const double k1 = 0.01, k2 = 0.005, w = 1.5, peak = 3.0, start = 3.0, duration = 1.0;
  const int ct = log.col("t"), cx = log.col("x"), cv = log.col("vx"), cq = log.col("qw"),
            cf = log.col("thrust");
  ASSERT_GE(cf, 0);
  // Settled before the gust: 2.8..3.0 s.
  double x = 0.0, y = 0.0;
  int n = 0;
  for (const auto& row : log.rows) {
    if (row[ct] < 2.8 || row[ct] >= 3.0) continue;
    x += row[cx];
    y += std::abs(row[cx + 1]);
    ++n;
  }
  ASSERT_GT(n, 50);
  const double expected = (k1 + k2 * w) * w / (m * kp);  // 54.7 mm
  EXPECT_NEAR(x / n, expected, 1e-4);
  EXPECT_LT(y / n, 1e-9);
  double worst = 0.0, drag_max = 0.0, gust_push = 0.0;
  for (std::size_t i = 1; i + 1 < log.rows.size(); ++i) {
    const auto& r = log.rows[i];
    const double t = r[ct];
    const double tau = t - start;
    const double gust = tau > 0 && tau < duration
                            ? 0.5 * peak * (1.0 - std::cos(2.0 * M_PI * tau / duration))
                            : 0.0;
    const double va[3] = {r[cv] - w, r[cv + 1] - gust, r[cv + 2]};
    const double speed = std::sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
    const double qw = r[cq], qx = r[cq + 1], qy = r[cq + 2], qz = r[cq + 3];
    const double b3[3] = {2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx),
                          1 - 2 * (qx * qx + qy * qy)};
    const double dt = log.rows[i + 1][ct] - log.rows[i - 1][ct];
    for (int k = 0; k < 3; ++k) {
      const double drag = -(k1 + k2 * speed) * va[k] / m;
      const double predicted = r[cf] * b3[k] / m + drag - (k == 2 ? g : 0.0);
      const double measured = (log.rows[i + 1][cv + k] - log.rows[i - 1][cv + k]) / dt;
      worst = std::max(worst, std::abs(measured - predicted));
      drag_max = std::max(drag_max, std::abs(drag));
    }
    gust_push = std::max(gust_push, std::abs(r[cx + 1]));
  }
  EXPECT_LT(worst, 1e-3);      // m/s^2 (measured: 6e-5)
  EXPECT_GT(drag_max, 2.0);    // the check sees the drag: it reaches 2.26 m/s^2 in the gust
  EXPECT_GT(gust_push, 0.05);  // pushed aside by the gust ...
  // The summary states the air flown in.
  EXPECT_EQ(s["wind"]["velocity_mps"], json::array({1.5, 0.0, 0.0}));
  EXPECT_EQ(s["wind"]["gusts"][0]["peak_mps"], json::array({0.0, 3.0, 0.0}));
  EXPECT_EQ(s["wind"]["drag"]["crazyflie"]["quadratic"].get<double>(), 0.005);
  EXPECT_LT(vehicle(s, "crazyflie")["metrics"]["final_position_error_m"].get<double>(),
            expected + 1e-3);  // ... and back at the windy hover point
}

// A trajectory file the scenario reads is an input: an output folder holding it is refused
// before anything is flown, and the summary lists it.
TEST(BundledScenarios, RunCountsTrajectoryFilesAmongItsInputs) {
  const fs::path dir = out_dir("inputs");
  fs::create_directories(dir / "traj");
  fs::copy_file(fs::path(FLATFLIGHT_SOURCE_DIR) / "tests/data/crazyswarm-traj0.csv",
                dir / "traj/t.csv");
  {
    std::ofstream f(dir / "s.yaml");
    f << "format: flatflight-scenario\nversion: 1\nsettings: {duration: 0.5}\nvehicles:\n"
         "  - {name: a, preset: crazyflie, start: {on_reference: true},\n"
         "     controller: {type: geometric}, reference: {trajectory: traj/t.csv}}\n";
  }
  const std::string scenario = (dir / "s.yaml").string();
  auto r = run_cli("run " + scenario + " --out " + (dir / "traj").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: --out: '" + (dir / "traj").string() + "' holds the input '" +
                          (dir / "traj/t.csv").string() + "'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("scenario s:"), std::string::npos) << "refused before flying";
  EXPECT_TRUE(fs::exists(dir / "traj/t.csv"));
  r = run_cli("run " + scenario + " --out " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = json::parse(slurp(dir / "run/summary.json"));
  EXPECT_EQ(s["inputs"], json::array({(dir / "traj/t.csv").string()}));
  fs::remove_all(dir);
}

// The planar course: the y-z quadrotor far from hover under its geometric controller; its log
// stays in the plane (x = 0, a roll about x), has two rotors, and the hover law loses it.
TEST(BundledScenarios, PlanarGeometricPassesHoverFails) {
  const json s = run_scenario("planar.yaml", 0);
  expect_all_passed(s);
  check_against_log(s, "geometric");
  check_against_log(s, "hover");
  const json& g = vehicle(s, "geometric")["metrics"];
  EXPECT_GE(g["max_speed_mps"].get<double>(), 7.0);
  EXPECT_GE(g["max_tilt_rad"].get<double>(), 60.0 * M_PI / 180.0);
  EXPECT_LE(g["rms_position_error_m"].get<double>(), 0.04);
  EXPECT_EQ(g["saturation_time_s"].get<double>(), 0.0);
  EXPECT_GE(vehicle(s, "hover")["metrics"]["rms_position_error_m"].get<double>(), 1.0);
  const Csv log = read_csv(fs::path(s["_dir"].get<std::string>()) / "log-geometric.csv");
  const int x = log.col("x"), qw = log.col("qw"), wx = log.col("wx");
  EXPECT_GE(log.col("w2"), 0);
  EXPECT_LT(log.col("w3"), 0);
  for (const auto& row : log.rows) {
    ASSERT_EQ(row[x], 0.0);
    ASSERT_EQ(row[qw + 2], 0.0);  // qy, qz: a roll about x
    ASSERT_EQ(row[qw + 3], 0.0);
    ASSERT_EQ(row[wx + 1], 0.0);
  }
}

TEST(BundledScenarios, BrokenVariantsFailWithAReason) {
  for (const char* file :
       {"broken/aggressive-tracking-slow-motor.yaml", "broken/window-sequenced-narrow.yaml",
        "broken/window-tracked-narrow.yaml", "broken/obstacles-slow-motor.yaml",
        "broken/pico-beyond-thrust.yaml", "broken/collision-recovery-hover.yaml",
        "broken/gust-rejection-beyond-thrust.yaml", "broken/planar-slow-motor.yaml"}) {
    SCOPED_TRACE(file);
    std::string output;
    const json s = run_scenario(file, 4, &output);
    EXPECT_FALSE(s["passed"].get<bool>());
    EXPECT_NE(output.find("criterion failed: "), std::string::npos) << output;
    EXPECT_TRUE(s.contains("failure"));
  }
}

}  // namespace

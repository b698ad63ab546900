// fly judges every flight against stated criteria (sim::FlightCriteria) and exits with the
// documented code (docs/errors.md): 0 only when every criterion passed, 4 when a flight ran
// and a criterion failed, 2 for a value out of its range or work beyond a cap, before any work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/run_cli.hpp"

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;

namespace {

const std::string kWindow = std::string(FLATFLIGHT_SOURCE_DIR) + "/scenarios/waypoints/window.yaml";

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() /
         ("flatflight_cli_criteria_" + std::to_string(::getpid()) + "_" + name);
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name);
  std::ofstream(p) << text;
  return p;
}

// A one-piece trajectory: x = vx t, y = 0, z = 1 + vz t over `duration` seconds.
fs::path line(const std::string& name, double duration, double vx, double vz) {
  char text[400];
  std::snprintf(text, sizeof(text),
                R"({"format": "flatflight-trajectory", "version": 1, "dimension": 3, "degree": 1,)"
                R"( "durations": [%.17g], "coefficients": [[[0, %.17g]], [[0, 0]], [[1, %.17g]]]})",
                duration, vx, vz);
  return write(name, text);
}

// A circle-like loop at up to 6 m/s, 12 m/s^2.
fs::path fast_circle() {
  return write("circle.yaml",
               "waypoints: [[0, 0, 1], [2, 2, 1], [4, 0, 1], [2, -2, 1], [0, 0, 1]]\n"
               "time_allocation: {max_speed: 6.0, max_acceleration: 12.0}\n");
}

bool passed(const nlohmann::json& summary, const std::string& name) {
  for (const auto& c : summary["criteria"]) {
    if (c["name"] == name) return c["passed"].get<bool>();
  }
  ADD_FAILURE() << "no criterion " << name;
  return false;
}

}  // namespace

TEST(CliCriteria, HoverOnAFastCircleFailsWithExit4AndSaysWhich) {
  const fs::path dir = scratch("hover");
  const auto r =
      run_cli("fly " + fast_circle().string() + " --controller hover --out " + dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("FAIL  final_position_error (end)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("flatflight fly: error: the flight failed: "), std::string::npos);
  const auto s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_FALSE(passed(s, "final_position_error"));
  EXPECT_GT(s["final_position_error_m"].get<double>(), 1.0);
  fs::remove_all(dir);

  // The geometric controller flies it: exit 0 and every criterion passed.
  const auto ok =
      run_cli("fly " + fast_circle().string() + " --motor-lag-compensation --out " + dir.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("FAIL"), std::string::npos) << ok.output;
  EXPECT_TRUE(nlohmann::json::parse(slurp(dir / "summary.json"))["passed"].get<bool>());
  // Not a terminal: no progress bar drawn.
  EXPECT_EQ(ok.output.find('\r'), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliCriteria, OneHertzControlTiltsOverAndFails) {
  const fs::path dir = scratch("rate1");
  const auto r = run_cli("fly " + kWindow + " --control-rate 1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const auto s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_FALSE(passed(s, "max_tilt"));
  EXPECT_GT(s["max_tilt_rad"].get<double>(), 1.5707963267948966);
  fs::remove_all(dir);
}

TEST(CliCriteria, AStartThatDoesNotMatchIsReportedBeforeFlying) {
  // Starts at 10 m/s along x while the vehicle starts at rest.
  const fs::path t = line("fast_start.json", 1, 10, 1);
  const fs::path dir = scratch("fast_start");
  const auto r = run_cli("fly --trajectory " + t.string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const std::string warning =
      "flatflight fly: warning: the vehicle starts 0 m and 10 m/s away from the trajectory's "
      "start (flown from there)";
  ASSERT_NE(r.output.find(warning), std::string::npos) << r.output;
  EXPECT_LT(r.output.find(warning), r.output.find("criteria ("));
  fs::remove_all(dir);
}

TEST(CliCriteria, BoundsAreOptionsAndTheirWindowsArePrinted) {
  const fs::path dir = scratch("bounds");
  const auto strict = run_cli("fly " + kWindow + " --max-error 0.001 --out " + dir.string());
  EXPECT_EQ(strict.exit_code, 4) << strict.output;
  EXPECT_NE(strict.output.find("criteria (windows: trajectory 0..4.2 s, run 0..5.2 s, end t = "
                               "5.2 s):"),
            std::string::npos)
      << strict.output;
  EXPECT_NE(strict.output.find("FAIL  max_position_error (trajectory)"), std::string::npos);
  const auto tilt = run_cli("fly " + kWindow + " --max-tilt 200 --out " + dir.string());
  EXPECT_EQ(tilt.exit_code, 2);
  EXPECT_EQ(tilt.output, "flatflight fly: error: --max-tilt: must be in [0, 180], got 200\n");
  fs::remove_all(dir);
}

// Class 1 and 4: values out of range, work beyond the caps, and a reference beyond the
// simulator's bounds are refused before any work, naming the option; nothing is written.
TEST(CliCriteria, RangesAndCapsAreCheckedBeforeWork) {
  const fs::path dir = scratch("ranges");
  const auto expect = [&](const std::string& flags, int code, const std::string& message) {
    const auto r = run_cli("fly " + kWindow + " --out " + dir.string() + " " + flags);
    EXPECT_EQ(r.exit_code, code) << flags << "\n" << r.output;
    // The work caps need the trajectory's duration: its plan line may come before.
    EXPECT_NE(r.output.find(message + "\n"), std::string::npos) << flags << "\n" << r.output;
    EXPECT_EQ(r.output.find("criteria ("), std::string::npos) << flags;
    EXPECT_FALSE(fs::exists(dir)) << flags;
  };
  expect("--log-rate 0", 2, "flatflight fly: error: --log-rate: must be in (0, 100000] Hz, got 0");
  expect("--physics-dt 1e-9", 2,
         "flatflight fly: error: --physics-dt: must be in [1e-07, 1] s, got 1e-09");
  expect("--physics-dt 1e-7 --settle 1e5", 2,
         "flatflight fly: error: --physics-dt: 1e-07 s over a run of 100004 s is 1e+12 physics "
         "steps, beyond the cap of 2e+08");
  expect("--log-rate 1e5 --settle 1e4", 2,
         "flatflight fly: error: --log-rate: 100000 Hz over a run of 10004.2 s is 1e+09 log "
         "samples, beyond the cap of 2e+07");
  expect("--log-rate 0.1", 2,
         "flatflight fly: error: --log-rate: 0.1 Hz logs fewer than 2 samples over the "
         "trajectory's 4.2 s: its figures would come from nothing");
  expect("--settle 0x10", 2, "flatflight fly: error: --settle: expected a number, got '0x10'");
  expect("--control-rate 1e300", 2,
         "flatflight fly: error: --control-rate: must be in [0.001, 100000] Hz, got 1e+300");

  const fs::path big = line("big.json", 1, 1e308, 1);
  const auto r = run_cli("fly --trajectory " + big.string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.output,
            "flatflight fly: error: trajectory: reaches 1e+308 m and 1e+308 m/s, beyond the "
            "simulator's bounds (10000 m, 1000 m/s)\n");
  EXPECT_FALSE(fs::exists(dir));
}

// Class 6: flat calls a trajectory whose evaluation overflows what it is, not "free fall" (the
// reader refuses the piece; flat checks each sample's flat output as well).
TEST(CliCriteria, FlatNamesAnOverflowingTrajectory) {
  const fs::path big = write(
      "cubic.json",
      R"({"format": "flatflight-trajectory", "version": 1, "dimension": 3, "degree": 3,)"
      R"( "durations": [2], "coefficients": [[[0, 0, 0, 1e308]], [[0, 0, 0, 0]], [[1, 0, 0, 0]]]})");
  const fs::path out = big.parent_path() / "cubic.csv";
  const auto r = run_cli("flat --trajectory " + big.string() +
                         " --vehicle crazyflie --rate 10 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("piece 0 overflows double precision"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("free fall"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Class 3 and 7: an option where a value belongs, '--' ending the options.
TEST(CliCriteria, AnOptionIsNotAValueAndDoubleDashEndsOptions) {
  const auto r = run_cli("fly " + kWindow + " --out --format");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "flatflight fly: error: --out needs a value, got the option '--format' (write "
            "--out=VALUE for a value that starts with --)\n");
  const auto speeds = run_cli("sim --vehicle crazyflie --rotor-speeds --duration 1 --out x.csv");
  EXPECT_EQ(speeds.exit_code, 2);
  EXPECT_NE(speeds.output.find("--rotor-speeds needs a value, got the option '--duration'"),
            std::string::npos)
      << speeds.output;
  // After '--' a name that looks like an option is a positional (here: a missing file).
  const fs::path dir = scratch("dashdash");
  const auto dd = run_cli("fly --out " + dir.string() + " -- --window.yaml");
  EXPECT_EQ(dd.exit_code, 1) << dd.output;
  EXPECT_NE(dd.output.find("--window.yaml"), std::string::npos) << dd.output;
  EXPECT_EQ(dd.output.find("unknown option"), std::string::npos) << dd.output;
}

TEST(CliCriteria, VersionAndTheExitCodeTableInTheHelp) {
  const auto v = run_cli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.output.rfind("flatflight 0.", 0), 0u) << v.output;
  const auto h = run_cli("--help");
  EXPECT_NE(h.output.find("4 a criterion failed"), std::string::npos) << h.output;
}

// Class 4: flat of a 1e6 s trajectory at 100 Hz would build a 1e11-byte CSV in memory.
TEST(CliCriteria, FlatRefusesAnOutputBeyondTheMemoryCap) {
  const fs::path t = line("long.json", 1e6, 1e-6, 0);
  const fs::path out = scratch("long.csv");
  const auto r = run_cli("flat --trajectory " + t.string() +
                         " --vehicle crazyflie --rate 100 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output,
            "flatflight flat: error: --rate: 100 Hz over 1e+06 s is 1e+08 samples, about 1.1e+11 "
            "bytes of CSV, beyond the cap of 2e+09 bytes (lower --rate or --duration)\n");
  EXPECT_FALSE(fs::exists(out));
}

// Class 7: '-' is standard input or output; an input that is a device is refused before any
// reading (plan /dev/zero would read forever).
TEST(CliCriteria, DashIsStandardInputAndOutputAndDevicesAreRefused) {
  const fs::path out = scratch("stdin.json");
  const auto plan = run_cli("plan - --out " + out.string() + " < " + kWindow);
  EXPECT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_TRUE(fs::exists(out));
  const auto csv = run_cli(
      "sim --vehicle crazyflie --rotor-speeds 1900,1900,1900,1900 --duration 0.1 --out - "
      "2>/dev/null | head -c 6");
  EXPECT_EQ(csv.output, "t,x,y,");
  const auto zero = run_cli("plan /dev/zero --out " + scratch("zero.json").string());
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(zero.output,
            "flatflight plan: error: WAYPOINTS: '/dev/zero' is not a regular file (give a file, "
            "or - for standard input)\n");
  fs::remove(out);
}

// The bad-input catalogue through the file-reading commands (plan, flat, fly, basin): the
// message names the file, line and field, and the exit code is 1 (bad input) or 2 (usage).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../support/run_cli.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::hardening {
namespace {

namespace fs = std::filesystem;
using flatflight::testing::run_cli;

fs::path dir() {
  // One folder per process: ctest runs tests in parallel, and other build trees may too.
  const fs::path d =
      fs::path(::testing::TempDir()) / ("flatflight_hardening_files_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Removes this process's folder when the tests are done.
struct RemoveFolder : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir(), ec);
  }
};
[[maybe_unused]] auto* const kRemoveFolder = ::testing::AddGlobalTestEnvironment(new RemoveFolder);

std::string file(const std::string& name, const std::string& contents) {
  const fs::path p = dir() / name;
  io::write_file_atomically(p, contents);
  return p.string();
}

void expect_cli(const std::string& args, int exit_code, const std::string& message) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, exit_code) << args << "\n" << r.output;
  EXPECT_EQ(r.output, message + "\n") << args;
}

TEST(BadCliFiles, PlanNamesFileLineAndField) {
  const std::string out = (dir() / "t.json").string();
  const std::string nan = file("nan.yaml", "waypoints:\n  - [0, 0, .nan]\n  - [1, 0, 1]\n");
  expect_cli("plan " + nan + " --out " + out, 1,
             "flatflight plan: error: " + nan +
                 ":2: waypoints[0][2]: expected a finite number, "
                 "got '.nan'");
  const std::string utf = file("bad.yaml", "waypoints:\n  - [0, 0, 0]\n  - [1, 0, \xff]\n");
  expect_cli("plan " + utf + " --out " + out, 1,
             "flatflight plan: error: " + utf + ":3: file: not UTF-8 text (byte 0xFF)");
  const std::string rest = file("rest.yaml",
                                "boundary: rest\nwaypoints:\n  - position: [0, 0, 0]\n"
                                "    velocity: [1, 0, 0]\n  - [1, 0, 0]\n");
  expect_cli("plan " + rest + " --out " + out, 1,
             "flatflight plan: error: " + rest +
                 ":4: waypoints[0].velocity: is 1 on axis x but "
                 "the boundary is written as rest (zero)");
  const std::string empty = file("empty.csv", "");
  expect_cli("plan " + empty + " --out " + out, 1,
             "flatflight plan: error: " + empty + ": file: is empty");
  const std::string repeat = file("repeat.csv", "x,y,z\n0,0,0\n0,0,0\n");
  expect_cli(
      "plan " + repeat + " --out " + out, 1,
      "flatflight plan: error: " + repeat +
          ":3: waypoints[1]: repeats the previous "
          "waypoint: time allocation would give a zero duration (give times to hover there)");
  const std::string missing = (dir() / "missing.yaml").string();
  expect_cli("plan " + missing + " --out " + out, 1,
             "flatflight plan: error: " + missing + ": file: cannot open for reading");
  EXPECT_FALSE(fs::exists(out));  // nothing written by any of them
}

TEST(BadCliFiles, PlanUsageErrors) {
  const std::string ok = file("ok.csv", "t,x,y,z\n0,0,0,1\n1,3,0,1\n");
  const std::string out = (dir() / "u.json").string();
  expect_cli("plan " + ok + " " + ok + " --out " + out, 2,
             "flatflight plan: error: expected one WAYPOINTS file, got 2 (see --help)");
  expect_cli("plan " + ok + " --out " + out + " --format png", 2,
             "flatflight plan: error: --format: expected json, crazyflie or samples, got 'png'");
  expect_cli("plan " + ok + " --out " + out + " --order fast", 2,
             "flatflight plan: error: --order: expected acc, jerk or snap, got 'fast'");
  EXPECT_FALSE(fs::exists(out));
}

// Huge numbers of samples are refused before anything is computed or written.
TEST(BadCliFiles, HugeSampleCounts) {
  const std::string ok = file("ok2.csv", "t,x,y,z\n0,0,0,1\n1,3,0,1\n");
  const std::string out = (dir() / "samples.csv").string();
  const auto r = run_cli("plan " + ok + " --out " + out + " --format samples --rate 1e9");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("flatflight plan: error: " + out +
                          ": rate: would give more than 10^8 samples\n"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  const std::string traj = (dir() / "ok2.json").string();
  ASSERT_EQ(run_cli("plan " + ok + " --out " + traj).exit_code, 0);
  expect_cli("flat --trajectory " + traj + " --vehicle crazyflie --rate 1e12 --out " + out, 2,
             "flatflight flat: error: --rate: more than 1e8 samples requested");
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadCliFiles, FlatRefusesSamplesAndMissingFiles) {
  const std::string samples = file("samples_in.csv", "t,x,y,z\n0,0,0,0\n0.1,1,0,0\n");
  const std::string out = (dir() / "flat.csv").string();
  expect_cli("flat --trajectory " + samples + " --vehicle crazyflie --rate 10 --out " + out, 1,
             "flatflight flat: error: " + samples +
                 ":1: file: holds trajectory samples (header "
                 "t,x,y,z,...), not pieces: it cannot be read back as a trajectory");
  const std::string missing = (dir() / "missing.json").string();
  expect_cli("flat --trajectory " + missing + " --vehicle crazyflie --rate 10 --out " + out, 1,
             "flatflight flat: error: " + missing + ": file: cannot open for reading");
  expect_cli("basin --vehicle crazyflie --controller pid --out " + (dir() / "b").string(), 1,
             "flatflight basin: error: controller: must be 'geometric' or 'hover', got 'pid'");
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadCliFiles, FlyAndBasin) {
  const std::string nan = file("fly_nan.yaml", "waypoints:\n  - [0, 0, .nan]\n  - [1, 0, 1]\n");
  const fs::path out = dir() / "fly_out";
  fs::remove_all(out);
  expect_cli("fly " + nan + " --out " + out.string(), 1,
             "flatflight fly: error: " + nan +
                 ":2: waypoints[0][2]: expected a finite number, "
                 "got '.nan'");
  EXPECT_FALSE(fs::exists(out));  // the output folder is not even created
  const std::string ok = file("fly_ok.csv", "t,x,y,z\n0,0,0,1\n4,1,0,1\n");
  expect_cli("fly " + ok + " --out " + out.string() + " --vehicle mavic", 1,
             "flatflight fly: error: vehicle: unknown preset 'mavic' (known: crazyflie, "
             "hummingbird, plus, pico)");
  const std::string b = (dir() / "basin_out").string();
  expect_cli("basin --vehicle crazyflie --controller geometric --trials 0 --out " + b, 1,
             "flatflight basin: error: trials: must be at least 1");
  expect_cli(
      "basin --vehicle crazyflie --controller geometric --trials 10 --duration nan --out " + b, 2,
      "flatflight basin: error: --duration: must be finite, got 'nan'");
  expect_cli(
      "basin --vehicle crazyflie --controller geometric --trials 10 --duration -1 --out " + b, 1,
      "flatflight basin: error: duration: must be positive and finite");
  expect_cli(
      "basin --vehicle crazyflie --controller geometric --trials 10 --max-rate inf --out " + b, 2,
      "flatflight basin: error: --max-rate: must be finite, got 'inf'");
  EXPECT_FALSE(fs::exists(b));
}

// More thrust than the rotors have: reported with the time and the rotor (1-based).
TEST(BadCliFiles, InfeasibleTrajectoryNamesTimeAndRotor) {
  const std::string fast = file("fast.csv", "t,x,y,z\n0,0,0,1\n0.3,3,0,1\n");
  const std::string traj = (dir() / "fast.json").string();
  ASSERT_EQ(run_cli("plan " + fast + " --out " + traj).exit_code, 0);
  const auto r = run_cli("flat --trajectory " + traj + " --vehicle crazyflie --rate 100 --out " +
                         (dir() / "fast_samples.csv").string());
  EXPECT_NE(r.output.find("for the crazyflie: infeasible: first violation at t = 0 s: rotor 3 "
                          "force 4.41776 N above its maximum 0.14375 N by 4.27 N"),
            std::string::npos)
      << r.output;
}

// The catalogue asks for a non-zero exit here; flat and fly report it and exit 0.
TEST(BadCliFiles, InfeasibleTrajectoryExitsNonZero) {
  const std::string fast = file("fast3.csv", "t,x,y,z\n0,0,0,1\n0.3,3,0,1\n");
  const std::string traj = (dir() / "fast3.json").string();
  ASSERT_EQ(run_cli("plan " + fast + " --out " + traj).exit_code, 0);
  EXPECT_NE(run_cli("flat --trajectory " + traj + " --vehicle crazyflie --rate 100 --out " +
                    (dir() / "f3.csv").string())
                .exit_code,
            0);
  EXPECT_NE(run_cli("fly " + fast + " --out " + (dir() / "fly3").string()).exit_code, 0);
}

// apps/flatflight/cmd_sim.cpp + src/sim/simulator.cpp: a duration or rate that asks for an
// impossible number of samples ends in "error: std::bad_alloc" (an abort under ASan), and a
// tiny --rate overflows lround() and logs every step instead of once.
TEST(BadCliFiles, SimRefusesHugeSampleCounts) {
  const auto r = run_cli("sim --vehicle crazyflie --rotor-speeds 1,1,1,1 --duration 1e12 --out " +
                         (dir() / "big.csv").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
  const auto tiny = run_cli(
      "sim --vehicle crazyflie --rotor-speeds 1,1,1,1 --duration 1 --rate "
      "1e-300 --out " +
      (dir() / "tiny.csv").string());
  EXPECT_NE(tiny.output.find("(1 samples)"), std::string::npos) << tiny.output;
}

// src/io/trajectory_json.cpp (see test_known_issues.cpp), as a user meets it.
TEST(BadCliFiles, JsonNumberOverflowNamesTheFile) {
  const std::string over =
      file("over.json", R"({"format": "flatflight-trajectory", "version": 1, )"
                        R"("durations": [1], "coefficients": [[[0, 1e999]]]})");
  const auto r = run_cli("flat --trajectory " + over + " --vehicle crazyflie --rate 10 --out " +
                         (dir() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output.rfind("flatflight flat: error: " + over + ":1: ", 0), 0u) << r.output;
}

}  // namespace
}  // namespace flatflight::hardening

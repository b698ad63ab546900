// The bad-input catalogue at the command line (docs/errors.md): the exact message on
// stderr and the exit code (2 usage, 1 bad input or failed run), via tests/support/run_cli.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../support/run_cli.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/model/presets.hpp"

namespace flatflight::hardening {
namespace {

namespace fs = std::filesystem;
using flatflight::testing::run_cli;

fs::path out_path(const std::string& name) {
  return fs::path(::testing::TempDir()) /
         ("flatflight_hardening_" + std::to_string(::getpid()) + "_" + name);
}

std::string hover_speeds() {
  const model::Vehicle v = model::preset("crazyflie");
  std::string s;
  for (int i = 0; i < v.rotor_count(); ++i) {
    s += (i ? "," : "") + io::format_double(v.hover_rotor_speeds()[i]);
  }
  return s;
}

std::string sim_args(const std::string& extra, const std::string& name = "cli.csv") {
  return "sim --vehicle crazyflie --rotor-speeds " + hover_speeds() + " --out " +
         out_path(name).string() + " " + extra;
}

void expect_cli(const std::string& args, int exit_code, const std::string& message) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, exit_code) << args << "\n" << r.output;
  EXPECT_EQ(r.output, message + "\n") << args;
}

TEST(BadCli, NaNAndInfinity) {
  expect_cli(sim_args("--duration nan"), 2,
             "flatflight sim: error: --duration: must be finite, got 'nan'");
  expect_cli(sim_args("--duration 1 --rate inf"), 2,
             "flatflight sim: error: --rate: must be finite, got 'inf'");
  expect_cli(sim_args("--duration 1 --physics-dt 1e999"), 2,
             "flatflight sim: error: --physics-dt: expected a number, got '1e999'");
  expect_cli(sim_args("--duration 1 --initial-velocity 0,nan,0"), 2,
             "flatflight sim: error: --initial-velocity item 2: must be finite, got 'nan'");
  expect_cli("sim --vehicle crazyflie --rotor-speeds 1,2,-inf,4 --duration 1 --out x.csv", 2,
             "flatflight sim: error: --rotor-speeds item 3: must be finite, got '-inf'");
}

TEST(BadCli, ZeroOrNegativeValues) {
  expect_cli(sim_args("--duration 0"), 2, "flatflight sim: error: --duration: must be positive");
  expect_cli(sim_args("--duration -2"), 2, "flatflight sim: error: --duration: must be positive");
  expect_cli(sim_args("--duration 1 --rate 0"), 2,
             "flatflight sim: error: --rate: must be positive");
  expect_cli(sim_args("--duration 1 --physics-dt 2"), 2,
             "flatflight sim: error: --physics-dt: must be positive and at most the duration");
}

TEST(BadCli, UnknownOptionsCommandsAndPresets) {
  expect_cli(sim_args("--duration 1 --speed 3"), 2,
             "flatflight sim: error: unknown option --speed (see --help)");
  expect_cli("launch --duration 1", 2,
             "flatflight: error: unknown command 'launch' (see flatflight --help)");
  expect_cli("sim --vehicle mavic --rotor-speeds 1,2,3,4 --duration 1 --out x.csv", 1,
             "flatflight sim: error: vehicle: unknown preset 'mavic' (known: crazyflie, "
             "hummingbird, plus, pico)");
  expect_cli(sim_args("--duration 1 extra"), 2,
             "flatflight sim: error: unexpected argument 'extra'");
}

TEST(BadCli, WrongTypesAndCounts) {
  expect_cli(sim_args("--duration one"), 2,
             "flatflight sim: error: --duration: expected a number, got 'one'");
  expect_cli(sim_args("--duration"), 2, "flatflight sim: error: --duration needs a value");
  expect_cli(sim_args("--duration 1 --duration 2"), 2,
             "flatflight sim: error: --duration given twice");
  expect_cli("sim --vehicle crazyflie --rotor-speeds 1,2,3 --duration 1 --out x.csv", 2,
             "flatflight sim: error: --rotor-speeds: the crazyflie has 4 rotors, got 3 speeds");
  expect_cli("sim --vehicle crazyflie --rotor-speeds 1,2,3,4, --duration 1 --out x.csv", 2,
             "flatflight sim: error: --rotor-speeds: trailing comma in '1,2,3,4,'");
  expect_cli(sim_args("--duration 1 --initial-omega 1,2"), 2,
             "flatflight sim: error: --initial-omega: expected 3 numbers, got 2");
  expect_cli("sim --vehicle crazyflie --rotor-speeds 1,2,3,1e6 --duration 1 --out x.csv", 2,
             "flatflight sim: error: --rotor-speeds item 4: 1e+06 rad/s is outside the "
             "crazyflie's range [0, " +
                 format_number(model::preset("crazyflie").rotor(3).max_speed) + "]");
}

// Class 6: the run lasts what it says (a step that does not divide the duration is refused),
// and the final attitude is the tilt (a yaw alone is level).
TEST(BadCli, SimDurationAndTilt) {
  expect_cli(sim_args("--duration 1 --physics-dt 0.3"), 2,
             "flatflight sim: error: --physics-dt: 0.3 s does not divide --duration 1 s (the run "
             "would stop at 0.9 s)");
  const auto r = run_cli(sim_args("--duration 0.5 --initial-omega 0,0,4"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("final tilt      0 rad from level"), std::string::npos) << r.output;
}

TEST(BadCli, MissingRequiredOptions) {
  expect_cli("sim --vehicle crazyflie --rotor-speeds " + hover_speeds() + " --out x.csv", 2,
             "flatflight sim: error: missing required option --duration");
  expect_cli("sim --rotor-speeds 1,2,3,4 --duration 1 --out x.csv", 2,
             "flatflight sim: error: missing required option --vehicle");
}

// The output folder does not exist: an error naming the path, nothing written.
TEST(BadCli, UnwritableOutput) {
  const fs::path out = out_path("no_such_dir") / "log.csv";
  const auto r = run_cli("sim --vehicle crazyflie --rotor-speeds " + hover_speeds() +
                         " --duration 0.01 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.output, "flatflight sim: error: cannot write " + out.string() +
                          ": No such file or directory\n");
  EXPECT_FALSE(fs::exists(out.parent_path()));
}

// A simulation that diverges: reported with the time, exit 1, the log kept up to then.
TEST(BadCli, DivergingSimulationReportsTheTime) {
  const model::Vehicle v = model::preset("crazyflie");
  const std::string w = io::format_double(v.rotor(0).max_speed);
  const fs::path out = out_path("diverged.csv");
  fs::remove(out);
  // One diagonal at full speed, the other stopped: a yaw spin-up (~330 rad/s^2) until |omega|
  // passes the 1e4 rad/s bound, about 30 s in. (With 1 ms steps the integrator fails first,
  // at |omega| h ~ pi: test_known_issues.cpp.)
  const auto r = run_cli("sim --vehicle crazyflie --rotor-speeds " + w + ",0," + w +
                         ",0 --duration 60 --physics-dt 1e-4 --rate 10 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto at = r.output.find("flatflight sim: error: vehicle 0 (crazyflie) diverged at t = ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" s: |omega| = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" rad/s exceeds 10000 rad/s (log kept up to then)\n"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
}

}  // namespace
}  // namespace flatflight::hardening

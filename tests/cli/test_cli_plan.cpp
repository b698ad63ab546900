// flatflight plan, run as a user would: good and bad waypoint files, every output format,
// exit codes and messages, and nothing written on error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "../support/run_cli.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;
namespace io = flatflight::io;

namespace {

const fs::path kScenarios = fs::path(FLATFLIGHT_SOURCE_DIR) / "scenarios" / "waypoints";

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("flatflight_plan_" + std::to_string(::getpid()) + "_" + name);
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// The number printed after `label` in the summary.
double printed(const std::string& output, const std::string& label) {
  const auto p = output.find(label);
  EXPECT_NE(p, std::string::npos) << label << " in\n" << output;
  if (p == std::string::npos) return NAN;
  return std::stod(output.substr(p + label.size()));
}

double dense_max(const flatflight::trajectory::PiecewisePolynomial& t, int derivative) {
  double worst = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    worst = std::max(worst, t.evaluate(t.total_duration() * k / 200000, derivative).head(3).norm());
  }
  return worst;
}

}  // namespace

TEST(CliPlan, WindowScenarioWritesAJsonTrajectoryThatThreadsTheWindow) {
  const fs::path out = temp("window.json");
  const auto r =
      run_cli("plan " + (kScenarios / "window.yaml").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pieces: 4 (degree 7)"), std::string::npos) << r.output;
  EXPECT_EQ(printed(r.output, "total time: "), 4.2);
  EXPECT_GT(printed(r.output, "cost: "), 0.0);
  const auto traj = io::read_trajectory(out);
  EXPECT_EQ(traj.dimension(), 3);
  EXPECT_EQ(traj.piece_count(), 4);
  // The window waypoint at t = 2: position, the fixed velocity on x and z, the acceleration.
  EXPECT_LT((traj.evaluate(2.0) - Eigen::Vector3d(2.0, 0.0, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(traj.evaluate(2.0, 1)[0], 2.0, 1e-10);
  EXPECT_NEAR(traj.evaluate(2.0, 1)[2], 0.0, 1e-10);
  EXPECT_LT((traj.evaluate(2.0, 2) - Eigen::Vector3d(0.0, -9.81, 0.0)).norm(), 1e-9);
  // Rest to rest.
  for (const double t : {0.0, 4.2}) {
    for (int k = 1; k <= 3; ++k) EXPECT_LT(traj.evaluate(t, k).norm(), 1e-9) << t << " " << k;
  }
  // The printed maxima against dense sampling of the written file (6 significant digits).
  EXPECT_NEAR(printed(r.output, "max speed: "), dense_max(traj, 1), 1e-5 * dense_max(traj, 1));
  EXPECT_NEAR(printed(r.output, "max acceleration: "), dense_max(traj, 2),
              1e-5 * dense_max(traj, 2));
  fs::remove(out);
}

TEST(CliPlan, CsvWaypointsToCrazyflieKeepTimesAndYaw) {
  const fs::path out = temp("square.csv");
  const auto r = run_cli("plan " + (kScenarios / "square.csv").string() + " --out " + out.string() +
                         " --order jerk");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("minimum jerk"), std::string::npos) << r.output;
  const std::string text = slurp(out);
  EXPECT_EQ(text.substr(0, text.find('\n')), io::crazyflie_csv_header());
  const auto traj = io::read_crazyflie_csv(out);
  ASSERT_EQ(traj.piece_count(), 4);
  const double pi = std::numbers::pi;
  const double times[] = {0, 2.5, 5, 7.5, 10};
  const double corner[][3] = {{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}, {0, 0, 1}};
  for (int j = 0; j < 5; ++j) {
    const Eigen::VectorXd v = traj.evaluate(times[j]);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(v[d], corner[j][d], 1e-12);
    EXPECT_NEAR(v[3], j * pi / 2, 1e-12);  // unwrapped: no jump back at 2 pi
  }
  // Minimum jerk: degree 5 in position, zero padded to the Crazyflie's 7.
  for (int i = 0; i < 4; ++i) {
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(traj.coefficient(i, d, 6), 0.0);
      EXPECT_EQ(traj.coefficient(i, d, 7), 0.0);
    }
  }
  fs::remove(out);
}

TEST(CliPlan, SamplesAtTheRequestedRate) {
  const fs::path out = temp("samples.csv");
  const auto r = run_cli("plan " + (kScenarios / "square.csv").string() + " --out " + out.string() +
                         " --format samples --rate 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto table = io::read_samples_csv(out);
  EXPECT_EQ(table.columns, io::samples_csv_columns(4));
  ASSERT_EQ(table.values.rows(), 501);
  EXPECT_EQ(table.values(500, 0), 10.0);
  EXPECT_NEAR(table.values(125, 1), 2.0, 1e-12);  // t = 2.5 s: second corner
  fs::remove(out);
}

TEST(CliPlan, UntimedLongPathWarnsForTheCrazyflieAndRefits) {
  std::string yaml = "waypoints:\n";
  for (int j = 0; j < 40; ++j) {
    yaml +=
        "  - [" + std::to_string(j % 2 ? 1.0 : 0.0) + ", " + std::to_string(0.5 * j) + ", 1.0]\n";
  }
  const fs::path in = write("long.yaml", yaml);
  const fs::path out = temp("long.csv");
  const auto r = run_cli("plan " + in.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("durations allocated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("warning: the trajectory has 39 pieces but a Crazyflie holds at most 31"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(io::read_crazyflie_csv(out).piece_count(), 39);  // written anyway

  const auto refit = run_cli("plan " + in.string() + " --out " + out.string() + " --max-pieces 31");
  ASSERT_EQ(refit.exit_code, 0) << refit.output;
  EXPECT_EQ(refit.output.find("warning"), std::string::npos) << refit.output;
  EXPECT_NE(refit.output.find("refit: 31 pieces of degree 7"), std::string::npos) << refit.output;
  EXPECT_LT(printed(refit.output, "max position error "), 0.05);
  EXPECT_EQ(io::read_crazyflie_csv(out).piece_count(), 31);
  fs::remove(in);
  fs::remove(out);
}

TEST(CliPlan, BadWaypointFilesFailWithFileLineAndFieldAndWriteNothing) {
  struct Case {
    std::string name, text, message;
  };
  const Case cases[] = {
      {"one.yaml", "waypoints:\n  - [0, 0, 1]\n", ":2: waypoints: at least 2 waypoints"},
      {"nan.yaml", "waypoints:\n  - [0, 0, 1]\n  - [0, .nan, 2]\n",
       ":3: waypoints[1][1]: expected a finite number"},
      {"times.csv", "t,x,y,z\n0,0,0,1\n2,1,0,1\n2,2,0,1\n",
       ":4: waypoints[2].time: times must increase"},
      {"dup.csv", "x,y,z\n0,0,1\n0,0,1\n", ":3: waypoints[1]: repeats the previous waypoint"},
      {"key.yaml", "waypoints:\n  - [0, 0, 1]\n  - [1, 0, 1]\nspeed: 3\n",
       ":4: speed: unknown key"},
      {"empty.yaml", "", "file: is empty"},
      {"trunc.csv", "t,x,y,z\n0,0,0,1\n1,1,0", ":3: row: expected 4 columns, got 3"},
      {"bytes.yaml", "waypoints:\n  - [0, 0, 1]\n  - [1, 0, 1] # \xfe\n", ":3: file: not UTF-8"},
      {"rest.yaml",
       "boundary: rest\nwaypoints:\n  - [0, 0, 1]\n  - position: [1, 0, 1]\n"
       "    velocity: [1, 0, 0]\n",
       ":5: waypoints[1].velocity: is 1 on axis x but the boundary is written as rest"},
      {"free.yaml", "boundary: free\nwaypoints:\n  - [0, 0, 1]\n  - [1, 0, 1]\n", "constraints"},
      {"overflow.csv", "t,x,y,z\n0,0,0,0\n1e-300,1,0,0\n",
       ": durations: piece 0: duration 1e-300 s is outside the supported 1e-06 .. 1e+06 s"},
      {"far.yaml", "waypoints:\n  - [0, 0, 1e300]\n  - [1e300, 0, -1e300]\n",
       ":3: waypoints[1]: time allocation gives this piece a duration that is not positive"},
  };
  for (const auto& c : cases) {
    const fs::path in = write(c.name, c.text);
    const fs::path out = temp("never.json");
    fs::remove(out);
    const auto r = run_cli("plan " + in.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find("flatflight plan: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(in.string()), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    fs::remove(in);
  }
}

TEST(CliPlan, AContradictionWithTheOrderKeepsTheEarlierOutput) {
  const fs::path out = temp("keep.json");
  std::ofstream(out) << "earlier\n";
  // Minimum acceleration fixes position and velocity only; the window fixes an acceleration.
  const auto r = run_cli("plan " + (kScenarios / "window.yaml").string() + " --out " +
                         out.string() + " --order acc");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("window.yaml:16: waypoints[2].acceleration: cannot be fixed in a "
                          "minimum-acceleration trajectory"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(slurp(out), "earlier\n");
  fs::remove(out);
}

TEST(CliPlan, UsageErrorsExitWithTwo) {
  const std::string w = (kScenarios / "square.csv").string();
  const std::string cases[] = {
      "plan --out x.json",
      "plan " + w,
      "plan " + w + " " + w + " --out x.json",
      "plan " + w + " --out x.json --format yaml",
      "plan " + w + " --out x.json --order crackle",
      "plan " + w + " --out x.json --rate 10",
      "plan " + w + " --out x.json --format samples --rate -1",
      "plan " + w + " --out x.json --max-pieces 0",
      "plan " + w + " --out x.json --bogus",
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c);
    EXPECT_EQ(r.exit_code, 2) << c << ": " << r.output;
    EXPECT_NE(r.output.find("flatflight plan: error: "), std::string::npos) << r.output;
  }
  const auto help = run_cli("plan --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("Usage: flatflight plan WAYPOINTS --out FILE"), std::string::npos);
  EXPECT_NE(help.output.find("--max-pieces"), std::string::npos);
  const auto missing = run_cli("plan " + temp("missing.yaml").string() + " --out x.json");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("cannot open"), std::string::npos) << missing.output;
}

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_cli.hpp"

namespace fs = std::filesystem;

using flatflight::testing::run_cli;
using flatflight::testing::slurp;

TEST(CliSim, HoverRunWritesALogAndASummary) {
  const fs::path out = fs::temp_directory_path() / "flatflight_cli_sim.csv";
  fs::remove(out);
  // Hover speed of the crazyflie: sqrt(0.03 * 9.81 / (4 * 2.3e-8)).
  const double w = std::sqrt(0.03 * 9.81 / (4 * 2.3e-8));
  std::ostringstream speeds;
  speeds.precision(17);
  speeds << w << "," << w << "," << w << "," << w;
  const auto r = run_cli("sim --vehicle crazyflie --rotor-speeds " + speeds.str() +
                        " --duration 2 --rate 50 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("log: " + out.string()), std::string::npos) << r.output;
  const std::string csv = slurp(out);
  EXPECT_EQ(csv.rfind("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1,w2,w3,w4", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 101);
  fs::remove(out);
}

TEST(CliSim, SpinUpAboutZAgreesWithTheAnalyticYawAcceleration) {
  const fs::path out = fs::temp_directory_path() / "flatflight_cli_spin.csv";
  // Rotors 1,3 (spin +1) faster than 2,4: a yaw moment 2 kM (w13^2 - w24^2).
  const auto r = run_cli("sim --vehicle crazyflie --rotor-speeds 1900,1700,1900,1700 "
                        "--duration 0.5 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = slurp(out);
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  std::vector<double> cells;
  std::stringstream ls(last);
  std::string c;
  while (std::getline(ls, c, ',')) cells.push_back(std::stod(c));
  const double yaw_moment = 2 * 7.8e-10 * (1900.0 * 1900.0 - 1700.0 * 1700.0);
  EXPECT_NEAR(cells[13], yaw_moment / 2.926e-5 * 0.5, 1e-9);  // wz at t = 0.5
  fs::remove(out);
}

TEST(CliSim, BadFlagsGiveOneClearLineAndANonZeroExit) {
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3 --duration 1 --out /tmp/x.csv",
       "--rotor-speeds: the crazyflie has 4 rotors, got 3 speeds"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,abc --duration 1 --out /tmp/x.csv",
       "--rotor-speeds item 4: expected a number, got 'abc'"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,9000 --duration 1 --out /tmp/x.csv",
       "--rotor-speeds item 4: 9000 rad/s is outside"},
      {"sim --vehicle blimp --rotor-speeds 1,2,3,4 --duration 1 --out /tmp/x.csv",
       "vehicle: unknown preset 'blimp'"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,4 --duration -1 --out /tmp/x.csv",
       "--duration: must be positive"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,4 --duration nan --out /tmp/x.csv",
       "--duration: must be finite"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,4 --duration 1", "missing required option --out"},
      {"sim --vehicle crazyflie --bogus 3", "unknown option --bogus"},
      {"sim --vehicle crazyflie --rotor-speeds 1,2,3,4 --duration 1 --out /nonexistent/dir/x.csv",
       "cannot write /nonexistent/dir/x.csv"},
      {"hover", "unknown command 'hover'"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  EXPECT_EQ(run_cli("sim --help").exit_code, 0);
  EXPECT_EQ(run_cli("--help").exit_code, 0);
}

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../support/run_cli.hpp"

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;

namespace {
const std::string kWindow = std::string(FLATFLIGHT_SOURCE_DIR) + "/scenarios/waypoints/window.yaml";

// expected_exit < 0: any exit code (a diverging flight exits 1 and still writes its summary).
nlohmann::json fly(const std::string& flags, const fs::path& dir, int expected_exit = 0) {
  fs::remove_all(dir);
  const auto r = run_cli("fly " + kWindow + " --out " + dir.string() + " " + flags);
  if (expected_exit >= 0) {
    EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  }
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}
}  // namespace

TEST(CliFly, ThreadsTheWindowWithTheGeometricControllerAndFeedForward) {
  const fs::path dir = fs::temp_directory_path() / "flatflight_fly_window";
  const auto compensated = fly("--motor-lag-compensation", dir);
  EXPECT_TRUE(compensated["feasible"].get<bool>());
  EXPECT_LT(compensated["rms_position_error_m"].get<double>(), 0.005);
  EXPECT_GT(compensated["max_tilt_rad"].get<double>(), 0.8);  // far from hover (> 45 deg)
  EXPECT_TRUE(fs::exists(dir / "log.csv"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.json"));
  const std::string csv = slurp(dir / "log.csv");
  EXPECT_EQ(csv.rfind("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1,", 0), 0u);
  EXPECT_NE(csv.find(",x_ref,y_ref,z_ref,yaw_ref,position_error,attitude_error\n"),
            std::string::npos);

  // Without motor-lag compensation the 72 ms motor lag costs accuracy; without the body-rate
  // feed-forward more still; the linear hover controller cannot fly it at all.
  const auto plain = fly("", dir);
  const auto no_ff = fly("--no-feed-forward", dir);
  EXPECT_GT(plain["rms_position_error_m"].get<double>(),
            3.0 * compensated["rms_position_error_m"].get<double>());
  EXPECT_GT(no_ff["rms_position_error_m"].get<double>(), plain["rms_position_error_m"].get<double>());
  const auto hover = fly("--controller hover", dir, -1);
  EXPECT_GT(hover["rms_position_error_m"].get<double>(),
            10.0 * plain["rms_position_error_m"].get<double>());
  fs::remove_all(dir);
}

TEST(CliFly, BadInputNamesTheProblem) {
  const auto missing = run_cli("fly /nonexistent/w.yaml --out /tmp/x");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("/nonexistent/w.yaml"), std::string::npos) << missing.output;
  const auto both = run_cli("fly " + kWindow + " --trajectory t.json --out /tmp/x");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.output.find("either one WAYPOINTS file or --trajectory"), std::string::npos);
  const auto controller = run_cli("fly " + kWindow + " --controller pid --out /tmp/x");
  EXPECT_EQ(controller.exit_code, 2);
  EXPECT_NE(controller.output.find("--controller: expected geometric or hover, got 'pid'"),
            std::string::npos);
}

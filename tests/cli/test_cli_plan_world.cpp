// flatflight plan FILE --vehicle NAME on waypoint files with obstacles and a window: the
// printed clearance against the trajectory written, world.json for the report, exit codes
// and messages naming the file, the line and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../planning/independent.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/waypoints.hpp"

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;
namespace io = flatflight::io;
namespace planning = flatflight::planning;

namespace {

const fs::path kScenarios = fs::path(FLATFLIGHT_SOURCE_DIR) / "scenarios" / "waypoints";

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("flatflight_planw_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(p);
  return p;
}

double printed(const std::string& output, const std::string& label) {
  const auto p = output.find(label);
  EXPECT_NE(p, std::string::npos) << label << " in\n" << output;
  if (p == std::string::npos) return -1.0;
  return std::stod(output.substr(p + label.size()));
}

}  // namespace

TEST(CliPlanWorld, ForestPrintsTheCertifiedClearanceThatTheTrajectoryKeeps) {
  const fs::path dir = temp_dir("forest");
  const fs::path file = kScenarios / "forest.yaml";
  const auto r = run_cli("plan " + file.string() + " --vehicle crazyflie --out " +
                         (dir / "trajectory.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("durations chosen by the planner around obstacles"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("clearance required 0.15 m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("feasibility (crazyflie): within every"), std::string::npos) << r.output;
  const double certified = printed(r.output, "clearance: certified >= ");
  EXPECT_GE(certified, 0.15);

  // The written trajectory against the boxes of the file, by clamping, every 2 ms.
  const auto traj = io::read_trajectory(dir / "trajectory.json");
  const io::WaypointFile f = io::read_waypoints(file);
  double closest = 1e300;
  for (double t = 0.0; t <= traj.total_duration(); t += 2e-3) {
    const Eigen::Vector3d x = traj.evaluate(t).head<3>();
    for (const auto& o : f.obstacles) {
      if (const auto* b = std::get_if<planning::AlignedBox>(&o)) {
        closest = std::min(closest, planning::test::clamp_distance(x, b->min, b->max));
      }
    }
  }
  EXPECT_GE(closest, certified - 1e-6);  // 6 printed digits

  // world.json for the report: the file's bounds, 10 boxes, 2 polytopes.
  const auto world = nlohmann::json::parse(slurp(dir / "world.json"));
  EXPECT_EQ(world["bounds"]["max"], nlohmann::json::array({12.0, 8.0, 3.0}));
  EXPECT_EQ(world["boxes"].size(), 10u);
  EXPECT_EQ(world["polytopes"].size(), 2u);
  EXPECT_TRUE(world["windows"].empty());
  EXPECT_TRUE(fs::exists(dir / "report.html") || r.output.find("report") != std::string::npos);
  fs::remove_all(dir);
}

TEST(CliPlanWorld, PlannedWindowPrintsRollSpeedAndTheBoxClearance) {
  const fs::path dir = temp_dir("window");
  const auto r = run_cli("plan " + (kScenarios / "window-planned.yaml").string() +
                         " --vehicle crazyflie --out " + (dir / "trajectory.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double roll = printed(r.output, "window: roll ");
  EXPECT_NEAR(std::abs(roll), 45.0, 10.0) << r.output;  // the slot leans 45 degrees
  EXPECT_GT(printed(r.output, "deg, speed "), 0.0);
  EXPECT_GT(printed(r.output, "the box keeps certified >= "), 0.0);
  const auto world = nlohmann::json::parse(slurp(dir / "world.json"));
  ASSERT_EQ(world["windows"].size(), 1u);
  EXPECT_EQ(world["windows"][0]["short_side"], 0.08);
  EXPECT_EQ(world["windows"][0]["center"], nlohmann::json::array({2.0, 0.0, 1.5}));
  fs::remove_all(dir);
}

TEST(CliPlanWorld, ErrorsNameTheFileTheLineAndTheKey) {
  const fs::path dir = temp_dir("errors");
  const auto plan = [&](const std::string& text, const std::string& vehicle = "crazyflie") {
    const fs::path file = dir / "w.yaml";
    std::ofstream(file) << text;
    return run_cli("plan " + file.string() + " --vehicle " + vehicle + " --out " +
                   (dir / "t.json").string());
  };
  const std::string head = "bounds: {min: [0, 0, 0], max: [6, 4, 3]}\nobstacles:\n";
  // An obstacle holding the start.
  auto r = plan(head +
                "  - box: {min: [0.5, 0.5, 0.5], max: [1.5, 1.5, 1.5]}\n"
                "waypoints: [[1, 1, 1], [5, 3, 1]]\n");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("w.yaml:3: obstacles[0]: contains waypoints[0]"), std::string::npos)
      << r.output;
  // A goal walled off.
  r = plan(head +
           "  - box: {min: [3, 0, 0], max: [3.2, 4, 3]}\n"
           "waypoints:\n  - [1, 1, 1]\n  - [5, 3, 1]\n");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("w.yaml:6: waypoints[1]: cannot be reached"), std::string::npos)
      << r.output;
  // A window no attitude of the Hummingbird (8.5 cm high) passes.
  r = plan(
      "window:\n  centre: [2, 0, 1.5]\n  normal: [1, 0, 0]\n  long_axis: [0, 1, 0]\n"
      "  long_side: 0.8\n  short_side: 0.06\nwaypoints: [[0, 0, 1.5], [4, 0, 1.5]]\n",
      "hummingbird");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("w.yaml:6: window.short_side: impassable"), std::string::npos)
      << r.output;
  // An unknown key in an obstacle, and an unknown vehicle.
  r = plan(head + "  - cylinder: {radius: 1}\nwaypoints: [[1, 1, 1], [5, 3, 1]]\n");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("w.yaml:3: obstacles[0].cylinder: unknown key"), std::string::npos)
      << r.output;
  r = plan(head +
               "  - box: {min: [3, 0, 0], max: [3.2, 1, 3]}\n"
               "waypoints: [[1, 1, 1], [5, 3, 1]]\n",
           "mavic");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("unknown preset 'mavic'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "t.json"));
  fs::remove_all(dir);
}

// Outputs through the real binary: an output that is an input is refused (plan --out FILE, and
// fly --out DIR holding the waypoint file); fly and basin replace their folder as one set,
// refusing a folder that holds other files before any work; a trajectory whose pieces do not
// meet is refused by fly, naming the piece and the axis; and fly SIGKILLed at any moment
// leaves the folder holding the earlier run's set or the new one, never a mix.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../support/files.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/report.hpp"
#include "flatflight/io/output_set.hpp"

namespace flatflight::hardening {
namespace {

namespace fs = std::filesystem;
using flatflight::testing::run_cli;
using flatflight::testing::slurp;
using Files = std::map<std::string, std::string>;

fs::path fresh(const std::string& name) {
  return testing::fresh_folder("outputs_" + name);
}

const char* const kWaypoints =
    "waypoints:\n  - position: [0, 0, 1]\n    time: 0\n  - position: [1, 0, 1.2]\n"
    "    time: 1.5\n  - position: [1, 1, 1]\n    time: 3\n";

Files folder(const fs::path& dir) {
  Files out;
  for (const auto& e : fs::directory_iterator(dir))
    out[e.path().filename().string()] = slurp(e.path());
  return out;
}

std::vector<std::string> leftovers(const fs::path& parent) {
  return testing::temporaries(parent);
}

}  // namespace

TEST(OutputsCli, PlanRefusesToOverwriteItsInput) {
  const fs::path dir = fresh("plan");
  const fs::path w = dir / "w.yaml";
  io::write_file_atomically(w, kWaypoints);
  fs::create_symlink("w.yaml", dir / "link.json");
  for (const std::string& out : std::vector<std::string>{
           w.string(), (dir / "." / "w.yaml").string(), (dir / "link.json").string()}) {
    const auto r = run_cli("plan " + w.string() + " --out " + out + " --format json");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(r.output, "flatflight plan: error: --out: '" + out + "' is the input file '" +
                            w.string() +
                            "': refusing to overwrite an input (choose another output)\n");
  }
  EXPECT_EQ(slurp(w), kWaypoints);
  EXPECT_EQ(run_cli("plan " + w.string() + " --out " + (dir / "t.json").string()).exit_code, 0);
  fs::remove_all(dir);
}

TEST(OutputsCli, FlyReplacesItsFolderAsOneSetAndRefusesOtherFolders) {
  const fs::path dir = fresh("fly");
  const fs::path w = dir / "w.yaml";
  io::write_file_atomically(w, kWaypoints);
  const fs::path run = dir / "run";
  ASSERT_EQ(run_cli("fly " + w.string() + " --out " + run.string()).exit_code, 0);
  const Files first = folder(run);
  // trajectory.json, log.csv, summary.json, the manifest and, with the bundle, report.html
  const std::size_t files = io::report_bundle_available() ? 5u : 4u;
  EXPECT_EQ(first.size(), files);
  if (io::report_bundle_available()) {
    EXPECT_EQ(first.count("report.html"), 1u);
  }
  ASSERT_EQ(run_cli("fly " + w.string() + " --out " + run.string() + " --settle 2").exit_code, 0);
  const Files second = folder(run);
  EXPECT_EQ(second.size(), files);
  EXPECT_NE(second.at("log.csv"), first.at("log.csv"));
  EXPECT_TRUE(leftovers(dir).empty());
  // The waypoint file inside the folder: refused, nothing flown, nothing changed.
  io::write_file_atomically(run / "inside.yaml", kWaypoints);
  auto r = run_cli("fly " + (run / "inside.yaml").string() + " --out " + run.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("flatflight fly: error: --out: '" + run.string() + "' holds the input '" +
                          (run / "inside.yaml").string() + "'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("plan:"), std::string::npos) << "refused before any work";
  // A file that is not the run's: refused.
  r = run_cli("fly " + w.string() + " --out " + run.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("holds 'inside.yaml', which is not part of a flatflight output set"),
            std::string::npos)
      << r.output;
  fs::remove(run / "inside.yaml");
  EXPECT_EQ(folder(run), second);
  // basin into the same folder replaces fly's set whole (no trajectory.json left beside it).
  ASSERT_EQ(run_cli("basin --vehicle crazyflie --controller geometric --trials 2 --duration 0.5 "
                    "--threads 1 --out " +
                    run.string())
                .exit_code,
            0);
  const Files basin = folder(run);
  EXPECT_EQ(basin.size(), files - 1);  // trials.csv, summary.json, the manifest, report.html
  EXPECT_EQ(basin.count("trials.csv"), 1u);
  EXPECT_EQ(basin.count("trajectory.json"), 0u);
  EXPECT_TRUE(leftovers(dir).empty());
  fs::remove_all(dir);
}

TEST(OutputsCli, FlyRefusesPiecesThatDoNotMeetAndWarnsAboutJerk) {
  const fs::path dir = fresh("meet");
  const fs::path jump = dir / "jump.json";
  io::write_file_atomically(jump, R"({"format": "flatflight-trajectory", "version": 1,
  "dimension": 3, "degree": 1, "durations": [1, 1],
  "coefficients": [[[0, 1], [50, 1]], [[0, 0], [0, 0]], [[1, 0], [1, 0]]]})");
  auto r = run_cli("fly --trajectory " + jump.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output.rfind("flatflight fly: error: " + jump.string() +
                               ":3: coefficients[0][1]: x: position jumps by 49 m from piece 0 "
                               "to piece 1",
                           0),
            0u)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
  EXPECT_TRUE(leftovers(dir).empty());
  // A minimum-acceleration plan (C^2) flies, with one warning about its jerk.
  const fs::path w = dir / "w.yaml";
  io::write_file_atomically(w, kWaypoints);
  ASSERT_EQ(
      run_cli("plan " + w.string() + " --order acc --out " + (dir / "acc.json").string()).exit_code,
      0);
  r = run_cli("fly --trajectory " + (dir / "acc.json").string() + " --out " +
              (dir / "run").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flatflight fly: warning: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": jerk jumps by"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// fly SIGKILLed after 0, 5, 10, ... ms: whatever moment the kill lands, the folder holds the
// earlier run's set or the new one, file for file; the next run leaves no leftovers.
TEST(OutputsCli, FlyKilledAtAnyMomentLeavesOneWholeSet) {
  const fs::path dir = fresh("kill");
  const fs::path w = dir / "w.yaml";
  io::write_file_atomically(w, kWaypoints);
  const fs::path run = dir / "run";
  const auto fly = [&](const std::string& settle) {
    return std::vector<std::string>{FLATFLIGHT_CLI, "fly",      w.string(), "--out",
                                    run.string(),   "--settle", settle};
  };
  const auto command = [](const std::vector<std::string>& argv) {
    std::string c;
    for (const auto& a : argv) c += "'" + a + "' ";
    return c + ">/dev/null 2>&1";
  };
  ASSERT_EQ(std::system(command(fly("3")).c_str()), 0);
  const Files next = folder(run);
  ASSERT_EQ(std::system(command(fly("1")).c_str()), 0);
  const Files earlier = folder(run);
  ASSERT_NE(earlier, next);
  int killed = 0, mixed = 0;
  bool finished = false;
  for (int delay_ms = 0; delay_ms < 3000 && !finished; delay_ms += 5) {
    const pid_t pid = testing::spawn_quietly(fly("3"));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    finished = WIFEXITED(status);
    killed += WIFSIGNALED(status);
    const Files now = folder(run);
    if (now != earlier && now != next) ++mixed;
    EXPECT_TRUE(now == earlier || now == next) << "killed after " << delay_ms << " ms";
    if (!finished) continue;
    EXPECT_EQ(now, next);
  }
  EXPECT_TRUE(finished) << "no run finished within 3 s";
  EXPECT_GT(killed, 0);
  EXPECT_EQ(mixed, 0);
  // The finished run removed what the killed ones left.
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir).front();
  std::printf("[ measured ] %d runs killed before one finished\n", killed);
  fs::remove_all(dir);
}

}  // namespace flatflight::hardening

// The fuzz seed corpora (fuzz/corpus/<target>/) replayed through the readers in the normal
// test suite, which also runs under ASan + UBSan: every file, every prefix of it (a file
// truncated at each byte) and every single-byte corruption to 0xFF, '\n', ',' and '~' must
// either parse or throw InputError, never anything else.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "../support/run_cli.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::hardening {
namespace {

using flatflight::testing::input_error;
using flatflight::testing::Thrown;
using flatflight::testing::thrown_by;

namespace fs = std::filesystem;

using Reader = std::function<void(const std::string&)>;

std::vector<std::string> corpus(const std::string& target) {
  std::vector<std::string> files;
  const fs::path dir = fs::path(FLATFLIGHT_SOURCE_DIR) / "fuzz" / "corpus" / target;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(testing::slurp(e.path()));
  return files;
}

// Returns the number of inputs tried.
long replay(const std::string& target, const Reader& read) {
  const auto files = corpus(target);
  EXPECT_FALSE(files.empty()) << target;
  long tried = 0;
  const auto check = [&](const std::string& text, const std::string& what) {
    ++tried;
    const Thrown t = thrown_by([&] { read(text); });
    EXPECT_NE(t.kind, "other") << target << ", " << what << ": " << t.what;
  };
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::string& text = files[f];
    const std::string name = "file " + std::to_string(f);
    check(text, name);
    for (std::size_t n = 0; n < text.size(); ++n) {
      check(text.substr(0, n), name + " cut at " + std::to_string(n));
    }
    for (std::size_t i = 0; i < text.size(); ++i) {
      for (const char c : {'\xff', '\n', ',', '~'}) {
        std::string corrupt = text;
        corrupt[i] = c;
        check(corrupt, name + " byte " + std::to_string(i));
      }
    }
  }
  return tried;
}

TEST(CorpusReplay, WaypointYaml) {
  EXPECT_GT(replay("fuzz_waypoints_yaml",
                   [](const std::string& t) { io::parse_waypoints_yaml(t, "w.yaml"); }),
            1000);
}

TEST(CorpusReplay, WaypointCsv) {
  EXPECT_GT(replay("fuzz_waypoints_csv",
                   [](const std::string& t) { io::parse_waypoints_csv(t, "w.csv"); }),
            100);
}

TEST(CorpusReplay, TrajectoryJson) {
  EXPECT_GT(replay("fuzz_trajectory_json",
                   [](const std::string& t) { io::parse_trajectory_json(t, "t.json"); }),
            100);
}

TEST(CorpusReplay, CrazyflieCsv) {
  EXPECT_GT(replay("fuzz_crazyflie_csv",
                   [](const std::string& t) { io::parse_crazyflie_csv(t, "cf.csv"); }),
            100);
}

TEST(CorpusReplay, SamplesCsv) {
  EXPECT_GT(
      replay("fuzz_samples_csv", [](const std::string& t) { io::parse_samples_csv(t, "s.csv"); }),
      10);
}

// Whole seed files through the planner: InputError, or a trajectory through the waypoints.
TEST(CorpusReplay, WaypointFilesPlan) {
  int planned = 0;
  for (const auto& text : corpus("fuzz_waypoints_yaml")) {
    const Thrown t = thrown_by([&] {
      const auto file = io::parse_waypoints_yaml(text, "w.yaml");
      const auto problem = planning::make_waypoint_problem(file, file.order.value_or(4));
      const auto s = trajectory::solve_minimum_derivative(problem.position);
      for (int j = 0; j < problem.position.waypoint_count(); ++j) {
        const Eigen::VectorXd p = s.trajectory.evaluate(s.trajectory.breakpoints()[j]);
        EXPECT_LT((p - file.waypoints[j].position).norm(), 1e-9 * (1.0 + p.norm()));
      }
      ++planned;
    });
    EXPECT_NE(t.kind, "other") << t.what;
  }
  EXPECT_GE(planned, 4);
}

}  // namespace
}  // namespace flatflight::hardening

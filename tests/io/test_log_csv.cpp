#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/model/presets.hpp"

using namespace flatflight;
namespace fs = std::filesystem;

namespace {
sim::Log tumbling_log() {
  const model::Vehicle v = model::preset("crazyflie");
  model::State s = model::hover_state(v);
  s.omega_B = Eigen::Vector3d(20.0, -5.0, 3.0);
  sim::Agent agent = sim::open_loop_agent(v, s, s.rotor_speeds, 100.0);
  agent.diagnostic_names = {"margin"};
  agent.diagnostics = [](double t, const model::State&, const model::Command&, double* out) {
    out[0] = 2.0 * t;
  };
  const std::vector<sim::Agent> agents{agent};
  sim::Options o;
  o.duration = 1.0;
  o.physics_dt = 1e-3;
  o.log_rate = 100.0;
  return sim::simulate(agents, o).logs[0];
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

TEST(LogCsv, HeaderRowsAndExactNumbers) {
  const sim::Log log = tumbling_log();
  const auto rows = parse_csv(io::log_to_csv(log));
  ASSERT_EQ(rows.size(), log.samples.size() + 1);
  const std::string header =
      "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1,w2,w3,w4,w1_cmd,w2_cmd,w3_cmd,"
      "w4_cmd,margin";
  EXPECT_EQ(io::log_csv_header(log), header);
  double previous_t = -1.0;
  Eigen::Vector4d previous_q = Eigen::Vector4d::Zero();
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 27u);
    const double t = std::stod(rows[k][0]);
    EXPECT_GT(t, previous_t);
    previous_t = t;
    const sim::LogSample& s = log.samples[k - 1];
    EXPECT_EQ(std::stod(rows[k][4]), s.state.velocity.x());  // round-trips exactly
    EXPECT_EQ(std::stod(rows[k][11]), s.state.omega_B.x());
    const Eigen::Vector4d q(std::stod(rows[k][7]), std::stod(rows[k][8]), std::stod(rows[k][9]),
                            std::stod(rows[k][10]));
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    if (k > 1) {
      EXPECT_GT(q.dot(previous_q), 0.0);  // no hemisphere jumps
    }
    previous_q = q;
    EXPECT_DOUBLE_EQ(std::stod(rows[k][26]), 2.0 * s.t);
  }
}

TEST(AtomicFile, ReplacesWholeFilesAndLeavesNoTemporaries) {
  const fs::path dir = fs::temp_directory_path() / "flatflight_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "out.csv";
  io::write_file_atomically(file, "first\n");
  io::write_file_atomically(file, "second\n");
  EXPECT_EQ(io::read_file(file), "second\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  // A target in a missing directory fails with the path in the message.
  try {
    io::write_file_atomically(dir / "missing" / "x.csv", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/x.csv"), std::string::npos);
  }
  EXPECT_EQ(io::read_file(file), "second\n");
  fs::remove_all(dir);
}

TEST(FormatDouble, RoundTripsExactly) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 5e-324}) {
    EXPECT_EQ(std::strtod(io::format_double(v).c_str(), nullptr), v);
  }
}

// flatflight flat, run as the real binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/model/presets.hpp"

namespace {

namespace fs = std::filesystem;

struct FlatRun {
  int code = -1;
  std::string output;
};

FlatRun run_flat(const std::string& arguments) {
  const fs::path log =
      fs::temp_directory_path() / ("flat_cli_" + std::to_string(::getpid()) + ".log");
  const std::string command =
      std::string(FLATFLIGHT_CLI) + " flat " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  FlatRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  fs::remove(log);
  return r;
}

std::vector<std::vector<double>> read_rows(const fs::path& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("flat_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Removes the scratch folder when the test program ends.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(fs::temp_directory_path() / ("flat_cli_" + std::to_string(::getpid())), ignored);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

const char* kHeader =
    "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz,yaw,yaw_rate,yaw_acc,qw,qx,qy,qz,wx,wy,wz,"
    "dwx,dwy,dwz,thrust,thrust_rate,thrust_acc,mx,my,mz,f1,f2,f3,f4";

TEST(CliFlat, ReferenceWritesTheDocumentedColumns) {
  const flatflight::model::Vehicle vehicle = flatflight::model::preset("crazyflie");
  for (const char* name : {"circle", "figure8", "lissajous"}) {
    const fs::path out = scratch(std::string(name) + ".csv");
    const FlatRun r = run_flat(std::string("--reference ") + name +
                               " --vehicle crazyflie --rate 50 --duration 2 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("feasible"), std::string::npos) << r.output;
    std::string header;
    const auto rows = read_rows(out, header);
    EXPECT_EQ(header, kHeader);
    ASSERT_EQ(rows.size(), 101u);
    double yaw_min = 1e9, yaw_max = -1e9;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const auto& row = rows[k];
      ASSERT_EQ(row.size(), 39u);
      EXPECT_NEAR(row[0], 0.02 * static_cast<double>(k), 1e-12);
      // Independent checks of a row: |q| = 1, u1 = m |a + g e3|, sum of forces = u1.
      const double qn = std::hypot(std::hypot(row[19], row[20]), std::hypot(row[21], row[22]));
      EXPECT_NEAR(qn, 1.0, 1e-12);
      const double t_norm = std::sqrt(row[7] * row[7] + row[8] * row[8] +
                                      (row[9] + vehicle.gravity()) * (row[9] + vehicle.gravity()));
      EXPECT_NEAR(row[29], vehicle.mass() * t_norm, 1e-12);
      EXPECT_NEAR(row[35] + row[36] + row[37] + row[38], row[29], 1e-12);
      yaw_min = std::min(yaw_min, row[16]);
      yaw_max = std::max(yaw_max, row[16]);
    }
    EXPECT_GT(yaw_max - yaw_min, 0.1) << name << ": the built-in references move in yaw";
  }
}

TEST(CliFlat, TrajectoryFileIsSampled) {
  // A 4-D quintic: x = t^2, y = 0, z = 1 + 0.1 t^3, yaw = 0.2 t, over 2 s.
  std::vector<double> c(4 * 6, 0.0);
  c[0 * 6 + 2] = 1.0;
  c[2 * 6 + 0] = 1.0;
  c[2 * 6 + 3] = 0.1;
  c[3 * 6 + 1] = 0.2;
  const flatflight::trajectory::PiecewisePolynomial p(4, 5, {2.0}, c);
  const fs::path in = scratch("quintic.json"), out = scratch("quintic.csv");
  flatflight::io::write_trajectory(in, p, flatflight::io::TrajectoryFormat::kJson);
  const FlatRun r = run_flat("--trajectory " + in.string() +
                             " --vehicle hummingbird --rate 10 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::string header;
  const auto rows = read_rows(out, header);
  ASSERT_EQ(rows.size(), 21u);
  const auto& last = rows.back();
  EXPECT_DOUBLE_EQ(last[0], 2.0);
  EXPECT_NEAR(last[1], 4.0, 1e-12);
  EXPECT_NEAR(last[3], 1.8, 1e-12);
  EXPECT_NEAR(last[4], 4.0, 1e-12);   // vx = 2 t
  EXPECT_NEAR(last[12], 0.6, 1e-12);  // jz = 0.6
  EXPECT_NEAR(last[16], 0.4, 1e-12);  // yaw
  EXPECT_NEAR(last[17], 0.2, 1e-12);  // yaw rate
}

TEST(CliFlat, BadInputIsRefusedAndWritesNothing) {
  const fs::path out = scratch("never.csv");
  fs::remove(out);
  const struct {
    std::string args;
    int code;
    const char* message;
  } cases[] = {
      {"--vehicle crazyflie --rate 10", 2, "exactly one"},
      {"--reference circle --trajectory x.json --vehicle crazyflie --rate 10", 2, "exactly one"},
      {"--reference square --vehicle crazyflie --rate 10", 1, "reference"},
      {"--reference circle --vehicle jumbo --rate 10", 1, "vehicle"},
      {"--reference circle --vehicle crazyflie --rate -5", 2, "--rate"},
      {"--reference circle --vehicle crazyflie --rate abc", 2, "rate"},
      {"--reference circle --vehicle crazyflie --rate 10 --duration 0", 2, "--duration"},
      {"--reference circle --vehicle crazyflie --rate 10 --bogus 1", 2, "bogus"},
      {"--reference circle --rate 10", 2, "vehicle"},
      {"--trajectory /nonexistent/t.json --vehicle crazyflie --rate 10", 1, "nonexistent"},
  };
  for (const auto& c : cases) {
    const FlatRun r = run_flat(c.args + " --out " + out.string());
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // A singular sample (free fall from the start) is an error naming the time.
  std::vector<double> coeffs(3 * 3, 0.0);
  coeffs[2 * 3 + 2] = -9.81 / 2.0;  // z = -g t^2 / 2
  const flatflight::trajectory::PiecewisePolynomial fall(3, 2, {1.0}, coeffs);
  const fs::path in = scratch("fall.json");
  flatflight::io::write_trajectory(in, fall, flatflight::io::TrajectoryFormat::kJson);
  const FlatRun r =
      run_flat("--trajectory " + in.string() + " --vehicle plus --rate 10 --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("t = 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

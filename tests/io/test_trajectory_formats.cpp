// Trajectory files: JSON, Crazyflie CSV and sampled CSV, read back bit-exactly, checked
// against an independent parse of the published Crazyswarm file, and refused when malformed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"

namespace fs = std::filesystem;
using flatflight::InputError;
using flatflight::trajectory::PiecewisePolynomial;
namespace io = flatflight::io;

namespace {

const fs::path kTraj0 = fs::path(FLATFLIGHT_TEST_DATA_DIR) / "crazyswarm-traj0.csv";

// Each piece's coefficients of tau^0..tau^3 made the previous piece's end values, so the
// pieces meet in value through jerk, as the readers require (docs/formats.md, "Continuity").
void make_continuous(int dim, int degree, const std::vector<double>& durations,
                     std::vector<double>& coeffs) {
  const int n = degree + 1;
  for (std::size_t i = 1; i < durations.size(); ++i) {
    for (int d = 0; d < dim; ++d) {
      const double* prev = &coeffs[((i - 1) * dim + d) * n];
      double* cur = &coeffs[(i * dim + d) * n];
      double factorial = 1.0;
      for (int r = 0; r <= std::min(3, degree); ++r) {
        if (r > 0) factorial *= r;
        double v = 0.0;
        for (int j = r; j <= degree; ++j) {
          double f = 1.0;
          for (int m = j - r + 1; m <= j; ++m) f *= m;
          v += prev[j] * f * std::pow(durations[i - 1], j - r);
        }
        cur[r] = v / factorial;
      }
    }
  }
}

PiecewisePolynomial random_trajectory(int dim, int degree, int pieces, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> durations, coeffs;
  for (int i = 0; i < pieces; ++i) durations.push_back(0.1 + std::abs(u(gen)) * 3.0);
  for (int k = 0; k < pieces * dim * (degree + 1); ++k) {
    // Awkward doubles: long mantissas, tiny and huge magnitudes, negative zero.
    const double scale = std::pow(10.0, static_cast<int>(u(gen) * 8));
    coeffs.push_back(k % 17 == 5 ? -0.0 : u(gen) * scale / 3.0);
  }
  make_continuous(dim, degree, durations, coeffs);
  return PiecewisePolynomial(dim, degree, durations, coeffs);
}

// Smooth and of moderate size: coefficient j about 1 / j!.
PiecewisePolynomial tame_trajectory(int dim, int degree, int pieces, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> durations, coeffs;
  for (int i = 0; i < pieces; ++i) durations.push_back(0.5 + std::abs(u(gen)));
  for (int i = 0; i < pieces; ++i) {
    for (int d = 0; d < dim; ++d) {
      double f = 1.0;
      for (int j = 0; j <= degree; ++j, f *= j) coeffs.push_back(u(gen) / f);
    }
  }
  make_continuous(dim, degree, durations, coeffs);
  return PiecewisePolynomial(dim, degree, durations, coeffs);
}

void expect_bit_identical(const PiecewisePolynomial& a, const PiecewisePolynomial& b) {
  ASSERT_EQ(a.dimension(), b.dimension());
  ASSERT_EQ(a.degree(), b.degree());
  ASSERT_EQ(a.piece_count(), b.piece_count());
  for (int i = 0; i < a.piece_count(); ++i) EXPECT_EQ(a.duration(i), b.duration(i));
  for (std::size_t k = 0; k < a.coefficients().size(); ++k) {
    EXPECT_EQ(std::signbit(a.coefficients()[k]), std::signbit(b.coefficients()[k]));
    ASSERT_EQ(a.coefficients()[k], b.coefficients()[k]) << "coefficient " << k;
  }
}

// An independent reading of a Crazyflie CSV: what np.loadtxt(skiprows=1, usecols=range(33))
// returns, via std::strtod.
std::vector<std::vector<double>> loadtxt(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',') && row.size() < 33)
      row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

template <class F>
InputError expect_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "");
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("flatflight_io_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

TEST(TrajectoryJson, RoundTripIsBitExactForAwkwardDoubles) {
  for (const int dim : {1, 3, 4, 6}) {
    const auto traj = random_trajectory(dim, dim == 1 ? 0 : 7, 5, 10u + dim);
    const std::string text = io::format_trajectory_json(traj);
    expect_bit_identical(traj, io::parse_trajectory_json(text, "mem.json"));
  }
}

TEST(TrajectoryJson, DocumentedKeysArePresent) {
  const auto traj = random_trajectory(4, 7, 2, 3);
  const std::string text = io::format_trajectory_json(traj);
  for (const char* key :
       {"\"format\": \"flatflight-trajectory\"", "\"version\": 1", "\"dimension\": 4",
        "\"degree\": 7", "\"axes\": [\"x\", \"y\", \"z\", \"yaw\"]", "\"durations\": [",
        "\"coefficients\": ["}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }
}

TEST(TrajectoryJson, MalformedFilesNameTheFieldAndLine) {
  const std::string good = io::format_trajectory_json(random_trajectory(3, 2, 2, 4));
  struct Case {
    std::string text, field;
    int line;
  };
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  };
  const Case cases[] = {
      {replace("\"version\": 1", "\"version\": 2"), "version", 0},
      {replace("\"format\": \"flatflight-trajectory\"", "\"format\": \"other\""), "format", 0},
      {replace("\"degree\": 2", "\"degree\": 3"), "coefficients[0][0]", 0},
      {replace("\"dimension\": 3", "\"dimension\": 4"), "dimension", 0},
      {replace("\"durations\": [", "\"durations\": [-1, "), "durations[0]", 0},
      {replace("\"durations\": [", "\"extra\": 1, \"durations\": ["), "extra", 0},
      {replace("\"durations\": [", "\"durations\": [\"a\", "), "durations[0]", 0},
      {good.substr(0, good.size() / 2), "json", 0},
      // A number beyond a double: nlohmann reports out_of_range, not a syntax error.
      {replace("\"durations\": [", "\"durations\": [1e999, "), "json", 7},
      // The missing comma ends line 4; the parser meets the unexpected key on line 5.
      {replace("\"dimension\": 3,", "\"dimension\": 3"), "json", 5},
  };
  for (const auto& c : cases) {
    const auto e = expect_input_error([&] { io::parse_trajectory_json(c.text, "t.json"); });
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_EQ(e.file(), "t.json");
    if (c.line) {
      EXPECT_EQ(e.line(), c.line) << e.what();
    }
  }
}

TEST(CrazyflieCsv, ReadsThePublishedFileAsNumpyDoes) {
  const auto traj = io::read_crazyflie_csv(kTraj0);
  const auto rows = loadtxt(kTraj0);
  ASSERT_EQ(traj.piece_count(), 32);
  ASSERT_EQ(rows.size(), 32u);
  EXPECT_EQ(traj.dimension(), 4);
  EXPECT_EQ(traj.degree(), 7);
  double total = 0.0;
  for (int i = 0; i < 32; ++i) {
    ASSERT_EQ(rows[i].size(), 33u);
    EXPECT_EQ(traj.duration(i), rows[i][0]);
    for (int c = 1; c < 33; ++c)
      EXPECT_EQ(traj.coefficient(i, (c - 1) / 8, (c - 1) % 8), rows[i][c]);
    total += rows[i][0];
  }
  EXPECT_NEAR(traj.total_duration(), 56.53, 0.005);
  EXPECT_NEAR(traj.total_duration(), total, 1e-12);
  // The published pieces join to about 2e-4 m (6 significant digits): evaluate each piece's
  // end from its own coefficients and compare with the next piece's start.
  double worst = 0.0;
  for (int i = 0; i + 1 < 32; ++i) {
    for (int d = 0; d < 3; ++d) {
      double end = 0.0;
      for (int j = 7; j >= 0; --j) end = end * rows[i][0] + rows[i][1 + 8 * d + j];
      worst = std::max(worst, std::abs(end - rows[i + 1][1 + 8 * d]));
      EXPECT_NEAR(traj.evaluate(traj.start_time(i + 1) - 1e-12)[d], end, 1e-9);
    }
  }
  EXPECT_GT(worst, 1e-6);
  EXPECT_LT(worst, 5e-4);
}

TEST(CrazyflieCsv, RoundTripIsBitExactAndPadsLowerDegrees) {
  const auto traj = random_trajectory(4, 7, 6, 7);
  expect_bit_identical(traj, io::parse_crazyflie_csv(io::format_crazyflie_csv(traj)));

  const auto cubic = random_trajectory(3, 3, 4, 8);
  const std::string text = io::format_crazyflie_csv(cubic);
  EXPECT_EQ(text.substr(0, text.find('\n')), io::crazyflie_csv_header());
  const auto back = io::parse_crazyflie_csv(text);
  ASSERT_EQ(back.piece_count(), 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j <= 7; ++j) {
      for (int d = 0; d < 3; ++d) EXPECT_EQ(back.coefficient(i, d, j), cubic.coefficient(i, d, j));
      EXPECT_EQ(back.coefficient(i, 3, j), 0.0);  // yaw
    }
  }
  // A published file written again reads back identically.
  const auto traj0 = io::read_crazyflie_csv(kTraj0);
  expect_bit_identical(traj0, io::parse_crazyflie_csv(io::format_crazyflie_csv(traj0)));
}

TEST(CrazyflieCsv, HeaderIsTheOneCrazyswarmWrites) {
  std::ifstream in(kTraj0);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(io::crazyflie_csv_header(), header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 32);
}

TEST(CrazyflieCsv, RefusesWhatTheFirmwareCannotHold) {
  const auto e9 =
      expect_input_error([] { io::format_crazyflie_csv(random_trajectory(4, 9, 2, 1)); });
  EXPECT_EQ(e9.field(), "degree");
  const auto e2 =
      expect_input_error([] { io::format_crazyflie_csv(random_trajectory(2, 7, 2, 1)); });
  EXPECT_EQ(e2.field(), "dimension");
}

TEST(CrazyflieCsv, WarnsAboveThirtyOnePiecesAndStillWrites) {
  std::vector<std::string> warnings;
  io::format_crazyflie_csv(random_trajectory(4, 7, 31, 2), &warnings);
  EXPECT_TRUE(warnings.empty());
  const auto traj0 = io::read_crazyflie_csv(kTraj0);
  const fs::path out = temp_path("warn.csv");
  const auto w = io::write_trajectory(out, traj0, io::TrajectoryFormat::kCrazyflie);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("32 pieces"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("31"), std::string::npos) << w[0];
  expect_bit_identical(traj0, io::read_trajectory(out));
  fs::remove(out);
}

TEST(CrazyflieCsv, MalformedRowsNameLineAndColumn) {
  std::ifstream in(kTraj0);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // Truncated in the middle of row 3 (file line 4).
  std::size_t cut = 0;
  for (int k = 0; k < 3; ++k) cut = text.find('\n', cut) + 1;
  const auto trunc =
      expect_input_error([&] { io::parse_crazyflie_csv(text.substr(0, cut + 40), "traj0.csv"); });
  EXPECT_EQ(trunc.line(), 4) << trunc.what();
  EXPECT_EQ(trunc.file(), "traj0.csv");

  std::string bad = text;
  const std::size_t row2 = bad.find('\n') + 1;
  // x^3 of the first piece is field 5.
  std::size_t p = row2;
  for (int k = 0; k < 4; ++k) p = bad.find(',', p) + 1;
  bad.replace(p, bad.find(',', p) - p, "nan");
  const auto nan = expect_input_error([&] { io::parse_crazyflie_csv(bad, "traj0.csv"); });
  EXPECT_EQ(nan.field(), "x^3") << nan.what();
  EXPECT_EQ(nan.line(), 2);

  std::string zero = text;
  zero.replace(row2, zero.find(',', row2) - row2, "0");
  EXPECT_EQ(expect_input_error([&] { io::parse_crazyflie_csv(zero); }).field(), "Duration");
  EXPECT_EQ(expect_input_error([&] { io::parse_crazyflie_csv(""); }).field(), "file");
  EXPECT_EQ(expect_input_error([&] {
              io::parse_crazyflie_csv(io::crazyflie_csv_header() + "\n");
            }).field(),
            "file");
  EXPECT_EQ(expect_input_error([&] { io::parse_crazyflie_csv("Duration\n1,\xff,2\n"); }).field(),
            "file");
}

TEST(CrazyflieCsv, ExtraColumnsAndCommentsAreIgnoredLikeNumpy) {
  const auto traj = random_trajectory(4, 7, 2, 9);
  std::string text = io::format_crazyflie_csv(traj);
  std::string extended;
  std::stringstream ss(text);
  std::string line;
  bool first = true;
  while (std::getline(ss, line)) {
    extended += line + (first ? "" : ",42,43  # note") + "\n\n";
    first = false;
  }
  expect_bit_identical(traj, io::parse_crazyflie_csv(extended));
}

TEST(SamplesCsv, RowsMatchEvaluationAndDerivativesMatchFiniteDifferences) {
  const auto traj = tame_trajectory(4, 7, 3, 11);
  const double rate = 1000.0;
  const auto table = io::parse_samples_csv(io::format_samples_csv(traj, rate));
  ASSERT_EQ(table.columns, io::samples_csv_columns(4));
  ASSERT_EQ(table.columns.size(), 19u);
  const double T = traj.total_duration();
  const auto rows = table.values.rows();
  EXPECT_EQ(rows, static_cast<Eigen::Index>(std::ceil(T * rate)) + 1);
  EXPECT_EQ(table.values(rows - 1, 0), T);
  for (Eigen::Index k = 0; k < rows; k += 97) {
    const double t = table.values(k, 0);
    for (int r = 0; r <= 4; ++r) {
      const Eigen::VectorXd v = traj.evaluate(t, r);
      for (int d = 0; d < 3; ++d) EXPECT_EQ(table.values(k, 1 + 3 * r + d), v[d]);
      if (r <= 2) {
        EXPECT_EQ(table.values(k, 16 + r), v[3]);
      }
    }
  }
  // Column c + 3 is the time derivative of column c (central differences, away from joins).
  const double dt = 1.0 / rate;
  for (Eigen::Index k = 1; k + 1 < rows - 1; k += 53) {
    if (traj.piece_at(table.values(k - 1, 0)) != traj.piece_at(table.values(k + 1, 0))) continue;
    for (int c = 1; c <= 12; ++c) {
      const double fd = (table.values(k + 1, c) - table.values(k - 1, c)) / (2 * dt);
      const double scale = 1.0 + std::abs(table.values(k, c + 3));
      EXPECT_NEAR(table.values(k, c + 3), fd, 1e-3 * scale) << "column " << table.columns[c];
    }
  }
  const auto pos = io::parse_samples_csv(io::format_samples_csv(random_trajectory(3, 5, 2, 1), 10));
  EXPECT_EQ(pos.columns.size(), 16u);
  EXPECT_EQ(expect_input_error([&] { io::format_samples_csv(traj, 0.0); }).field(), "rate");
  EXPECT_EQ(expect_input_error([&] { io::format_samples_csv(traj, NAN); }).field(), "rate");
}

TEST(TrajectoryFiles, ReadTrajectoryPicksTheReader) {
  const auto traj = random_trajectory(4, 7, 3, 5);
  const fs::path json = temp_path("a.json");
  const fs::path txt = temp_path("a.txt");
  const fs::path csv = temp_path("a.csv");
  const fs::path samples = temp_path("s.csv");
  io::write_trajectory(json, traj, io::TrajectoryFormat::kJson);
  io::write_file_atomically(txt, io::format_trajectory_json(traj));
  io::write_trajectory(csv, traj, io::TrajectoryFormat::kCrazyflie);
  io::write_trajectory(samples, traj, io::TrajectoryFormat::kSamples, {50.0});
  expect_bit_identical(traj, io::read_trajectory(json));
  expect_bit_identical(traj, io::read_trajectory(txt));
  expect_bit_identical(traj, io::read_trajectory(csv));
  const auto e = expect_input_error([&] { io::read_trajectory(samples); });
  EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
  EXPECT_EQ(expect_input_error([&] { io::read_trajectory(temp_path("missing.json")); }).field(),
            "file");
  for (const auto& p : {json, txt, csv, samples}) fs::remove(p);
  EXPECT_EQ(io::parse_trajectory_format("samples"), io::TrajectoryFormat::kSamples);
  EXPECT_EQ(expect_input_error([] { io::parse_trajectory_format("yaml"); }).field(), "format");
}

TEST(TrajectoryFiles, AFailedWriteLeavesTheEarlierFileUntouched) {
  const fs::path out = temp_path("keep.csv");
  io::write_file_atomically(out, "earlier\n");
  EXPECT_THROW(
      io::write_trajectory(out, random_trajectory(4, 9, 2, 3), io::TrajectoryFormat::kCrazyflie),
      InputError);
  std::ifstream in(out);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "earlier");
  fs::remove(out);
  EXPECT_ANY_THROW(io::write_trajectory(temp_path("no/such/dir/x.json"),
                                        random_trajectory(3, 3, 1, 1), io::TrajectoryFormat::kJson));
}

// No output holds nan, inf or null in place of a number: every writer in io/ is fed a NaN, +inf
// and -inf in every field it writes and must refuse with an InputError naming that field (and
// the line, for CSV), leaving no file behind. The positions are checked against the files'
// own headers (an independent list of what each column is).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "../support/files.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/csv_table.hpp"
#include "flatflight/io/json_output.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/model/presets.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = flatflight::io;
using flatflight::InputError;
using flatflight::trajectory::PiecewisePolynomial;

const double kBad[] = {std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()};

using Refusal = flatflight::testing::Thrown;

template <class F>
Refusal refusal(F&& f) {
  return flatflight::testing::thrown_by(f);
}

// A 4-axis, degree-7, 3-piece trajectory whose pieces meet (every coefficient zero but the
// constant ones, which are equal along each axis).
PiecewisePolynomial flat_trajectory() {
  std::vector<double> c(3 * 4 * 8, 0.0);
  for (int i = 0; i < 3; ++i) {
    for (int d = 0; d < 4; ++d) c[(i * 4 + d) * 8] = 0.25 * (d + 1);
  }
  return PiecewisePolynomial(4, 7, {1.0, 2.0, 0.5}, c);
}

// The trajectory class keeps its coefficients finite; a corrupted copy stands for what the
// solver's raw access could hand a writer. The object is not const, so writing through the
// span is defined.
PiecewisePolynomial corrupted(int piece, int axis, int power, double value) {
  PiecewisePolynomial p = flat_trajectory();
  auto c = p.coefficients();
  const_cast<double&>(c[(static_cast<std::size_t>(piece) * 4 + axis) * 8 + power]) = value;
  return p;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) {
    out.push_back(line.substr(a, b - a));
  }
  out.push_back(line.substr(a));
  return out;
}

}  // namespace

TEST(WritersRefuseNonFinite, TrajectoryJsonNamesTheCoefficientOrDuration) {
  for (const double bad : kBad) {
    for (int i = 0; i < 3; ++i) {
      for (int d = 0; d < 4; ++d) {
        for (const int j : {0, 3, 7}) {
          const Refusal r = refusal([&] { io::format_trajectory_json(corrupted(i, d, j, bad)); });
          ASSERT_TRUE(r.kind == "InputError");
          EXPECT_EQ(r.field, "coefficients[" + std::to_string(d) + "][" + std::to_string(i) + "][" +
                                 std::to_string(j) + "]");
          EXPECT_EQ(r.message.rfind("is " + flatflight::format_number(bad) + ": ", 0), 0u)
              << r.message;
        }
      }
    }
    PiecewisePolynomial p = flat_trajectory();
    const_cast<double&>(p.durations()[1]) = bad;
    EXPECT_EQ(refusal([&] { io::format_trajectory_json(p); }).field, "durations[1]");
  }
}

TEST(WritersRefuseNonFinite, CrazyflieCsvNamesColumnAndLine) {
  const std::vector<std::string> header = split(io::crazyflie_csv_header());
  ASSERT_EQ(header.size(), 33u);
  for (const double bad : kBad) {
    for (int i = 0; i < 3; ++i) {
      for (int d = 0; d < 4; ++d) {
        for (int j = 0; j < 8; ++j) {
          const Refusal r = refusal([&] { io::format_crazyflie_csv(corrupted(i, d, j, bad)); });
          ASSERT_TRUE(r.kind == "InputError");
          EXPECT_EQ(r.field, header[1 + 8 * d + j]);
          EXPECT_EQ(r.line, i + 2);  // the header is line 1
        }
      }
    }
    PiecewisePolynomial p = flat_trajectory();
    const_cast<double&>(p.durations()[2]) = bad;
    const Refusal r = refusal([&] { io::format_crazyflie_csv(p); });
    EXPECT_EQ(r.field, "Duration");
    EXPECT_EQ(r.line, 4);
  }
}

// Finite coefficients whose values overflow: x = 1e300 t^7 on a piece of 1e10 s is inf at its
// end. The samples writer refuses the first sample that is not finite, naming its column.
TEST(WritersRefuseNonFinite, SamplesCsvRefusesValuesThatOverflow) {
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> c(4 * 8, 0.0);
    c[axis * 8 + 7] = 1e300;
    const PiecewisePolynomial p(4, 7, {1e10}, c);
    const Refusal r = refusal([&] { io::format_samples_csv(p, 1e-9); });
    ASSERT_TRUE(r.kind == "InputError");
    const std::string names[] = {"x", "y", "z"};
    EXPECT_EQ(r.field, names[axis]);  // the value, first in its row to overflow
    EXPECT_EQ(r.line, 3);             // the last row: t = 1e10, after t = 0 (line 2)
  }
  for (const double bad : kBad) {
    const std::vector<std::string> cols = io::samples_csv_columns(4);
    for (int d = 0; d < 4; ++d) {
      const Refusal r = refusal([&] { io::format_samples_csv(corrupted(0, d, 0, bad), 1.0); });
      ASSERT_TRUE(r.kind == "InputError");
      EXPECT_EQ(r.field, d < 3 ? cols[1 + d] : std::string("yaw"));
      EXPECT_EQ(r.line, 2);
    }
  }
}

TEST(WritersRefuseNonFinite, LogCsvNamesEveryColumn) {
  const auto vehicle = flatflight::model::preset("crazyflie");
  flatflight::sim::Log log;
  log.rotor_count = vehicle.rotor_count();
  log.diagnostic_names = {"psi", "margin"};
  for (int k = 0; k < 3; ++k) {
    flatflight::sim::LogSample s;
    s.t = 0.01 * k;
    s.state = flatflight::model::hover_state(vehicle);
    s.rotor_setpoints = s.state.rotor_speeds;
    log.samples.push_back(s);
    log.diagnostics.insert(log.diagnostics.end(), {0.1, 0.2});
  }
  const std::string good = io::log_to_csv(log);
  const std::vector<std::string> header = split(good.substr(0, good.find('\n')));
  ASSERT_EQ(header.size(), 18u + 8u + 2u);
  // Where each column's value lives in a sample.
  const auto poke = [&](flatflight::sim::Log& l, std::size_t column, double v) {
    flatflight::sim::LogSample& s = l.samples[1];
    if (column == 0) s.t = v;
    if (column >= 1 && column <= 3) s.state.position[column - 1] = v;
    if (column >= 4 && column <= 6) s.state.velocity[column - 4] = v;
    if (column >= 7 && column <= 10) s.state.R_WB(0, 0) = v;  // the quaternion from R_WB
    if (column >= 11 && column <= 13) s.state.omega_B[column - 11] = v;
    if (column >= 14 && column <= 17) s.wrench[column - 14] = v;
    if (column >= 18 && column <= 21) s.state.rotor_speeds[column - 18] = v;
    if (column >= 22 && column <= 25) s.rotor_setpoints[column - 22] = v;
    if (column >= 26) l.diagnostics[2 + column - 26] = v;
  };
  for (const double bad : kBad) {
    for (std::size_t column = 0; column < header.size(); ++column) {
      if (column > 7 && column <= 10) continue;  // the quaternion: one R_WB entry stands for all
      flatflight::sim::Log l = log;
      poke(l, column, bad);
      const Refusal r = refusal([&] { io::log_to_csv(l); });
      ASSERT_TRUE(r.kind == "InputError") << header[column];
      if (column == 7) {  // a spoilt R_WB spoils some quaternion component
        EXPECT_EQ(r.field.front(), 'q');
        EXPECT_EQ(r.field.size(), 2u);
      } else {
        EXPECT_EQ(r.field, header[column]);
      }
      EXPECT_EQ(r.line, 3);  // sample 1, after the header and sample 0
    }
  }
}

TEST(WritersRefuseNonFinite, JsonTextNamesTheKeyPath) {
  for (const double bad : kBad) {
    nlohmann::json j = {{"a", 1.5}, {"gains", {{"position", {1.0, 2.0, bad}}}}};
    const Refusal r = refusal([&] { io::json_text(j, "summary.json"); });
    ASSERT_TRUE(r.kind == "InputError");
    EXPECT_EQ(r.field, "gains.position[2]");
    EXPECT_EQ(r.file, "summary.json");
    EXPECT_EQ(r.message.rfind("is " + flatflight::format_number(bad) + ": ", 0), 0u);
    EXPECT_EQ(refusal([&] { io::json_text(nlohmann::json(bad)); }).field, "(top level)");
    EXPECT_EQ(refusal([&] { io::json_text(nlohmann::json::array({0.0, bad})); }).field, "[1]");
  }
  // nlohmann::json would write these as null: null is refused too.
  EXPECT_EQ(refusal([&] { io::json_text(nlohmann::json{{"x", nullptr}}); }).field, "x");
  EXPECT_EQ(io::json_text(nlohmann::json{{"x", 0.1}, {"n", 3}, {"s", "\xff"}}),
            "{\n  \"n\": 3,\n  \"s\": \"\xEF\xBF\xBD\",\n  \"x\": 0.1\n}\n");
}

TEST(WritersRefuseNonFinite, CsvTableNamesColumnAndLineAndStaysWhole) {
  io::CsvTable t({"t", "a", "b"});
  t.add_row({0.0, 1.0, 2.0});
  const std::string before = t.text();
  for (const double bad : kBad) {
    for (int c = 0; c < 3; ++c) {
      std::vector<double> row = {1.0, 2.0, 3.0};
      row[static_cast<std::size_t>(c)] = bad;
      const Refusal r = refusal([&] { t.add_row(row); });
      ASSERT_TRUE(r.kind == "InputError");
      EXPECT_EQ(r.field, std::string(1, "tab"[c]));
      EXPECT_EQ(r.line, 3);
      EXPECT_EQ(t.text(), before);
    }
  }
  EXPECT_EQ(refusal([&] { t.add_row({1.0}); }).field, "row");
  EXPECT_EQ(refusal([] { io::CsvTable bad({"a,b"}); }).field, "columns");
  t.add_row({0.5, -0.0, 1e-300});
  EXPECT_EQ(t.text(), "t,a,b\n0,1,2\n0.5,-0,1e-300\n");
}

// Through the path-taking writers: the refusal names the file, and nothing is written (an
// earlier file stays as it was).
TEST(WritersRefuseNonFinite, FileWritersNameTheFileAndWriteNothing) {
  const fs::path dir = flatflight::testing::fresh_folder("finite_files");
  const PiecewisePolynomial bad = corrupted(1, 2, 3, std::nan(""));
  const std::string earlier = "earlier\n";
  for (const auto format : {io::TrajectoryFormat::kJson, io::TrajectoryFormat::kCrazyflie,
                            io::TrajectoryFormat::kSamples}) {
    const fs::path out = dir / ("t." + io::to_string(format));
    io::write_file_atomically(out, earlier);
    const Refusal r = refusal([&] { io::write_trajectory(out, bad, format); });
    ASSERT_TRUE(r.kind == "InputError") << io::to_string(format);
    EXPECT_EQ(r.file, out.string());
    std::ifstream in(out);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), earlier);
  }
  const fs::path json = dir / "j.json";
  EXPECT_EQ(refusal([&] { io::write_trajectory_json(json, bad); }).file, json.string());
  EXPECT_EQ(refusal([&] { io::write_crazyflie_csv(json, bad); }).file, json.string());
  EXPECT_EQ(refusal([&] { io::write_samples_csv(json, bad, 10.0); }).file, json.string());
  EXPECT_FALSE(fs::exists(json));
  // An output set: the refusal names the file in the folder; the set is never committed.
  {
    io::OutputSet set(dir / "set", {"summary.json"});
    const Refusal r = refusal([&] {
      set.add_formatted("summary.json", [] {
        return io::json_text(nlohmann::json{{"rms", std::nan("")}});
      });
    });
    EXPECT_EQ(r.file, (dir / "set" / "summary.json").string());
    EXPECT_EQ(r.field, "rms");
  }
  EXPECT_FALSE(fs::exists(dir / "set"));
  std::size_t left = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++left;
  EXPECT_EQ(left, 3u);  // the three earlier files, no temporaries
  fs::remove_all(dir);
}

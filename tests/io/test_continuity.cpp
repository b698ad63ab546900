// Readers check that pieces meet (docs/formats.md, "Continuity between pieces"): every reader
// fed a jump in every axis and derivative at a junction; the tolerance follows the printed
// precision (six significant digits as Crazyswarm prints them, seventeen as we do, fixed
// decimals); the published Crazyswarm file loads without a word; our own planner's outputs
// read back. The jumps are injected as known changes of one coefficient, so the size the
// message reports is checked against what was put in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/refit.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = flatflight::io;
using flatflight::InputError;
using flatflight::trajectory::PiecewisePolynomial;

const fs::path kTraj0 = fs::path(FLATFLIGHT_TEST_DATA_DIR) / "crazyswarm-traj0.csv";
const char* const kAxes[] = {"x", "y", "z", "yaw"};
const char* const kQuantity[4][5] = {
    {"position", "velocity", "acceleration", "jerk", "snap"},
    {"position", "velocity", "acceleration", "jerk", "snap"},
    {"position", "velocity", "acceleration", "jerk", "snap"},
    {"yaw", "yaw rate", "yaw acceleration", "yaw jerk", "yaw snap"}};

// A minimum-derivative trajectory through random waypoints (about 1 m apart, about 1 s per
// piece), `dim` axes planned together.
PiecewisePolynomial planned(int order, int dim, int pieces, unsigned seed, double spread = 1.0) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd w(dim, pieces + 1);
  for (int k = 0; k <= pieces; ++k) {
    for (int d = 0; d < dim; ++d) w(d, k) = u(gen);
  }
  std::vector<double> durations;
  for (int i = 0; i < pieces; ++i) durations.push_back(std::pow(spread, u(gen)));
  const flatflight::trajectory::MinimumDerivativeProblem problem(order, w, durations);
  return flatflight::trajectory::solve_minimum_derivative(problem).trajectory;
}

// The same trajectory with coefficient tau^r of `piece` on `axis` moved so that derivative r
// at the piece's start changes by `jump` (and nothing else there).
PiecewisePolynomial with_jump(const PiecewisePolynomial& p, int piece, int axis, int r,
                              double jump) {
  std::vector<double> c(p.coefficients().begin(), p.coefficients().end());
  double factorial = 1.0;
  for (int m = 2; m <= r; ++m) factorial *= m;
  c[(static_cast<std::size_t>(piece) * p.dimension() + axis) * (p.degree() + 1) + r] +=
      jump / factorial;
  return PiecewisePolynomial(p.dimension(), p.degree(), p.durations(), c);
}

struct Read {
  bool error = false;
  std::string field, message;
  int line = 0;
  std::vector<std::string> warnings;
};

Read read_text(const std::string& text, bool json) {
  Read r;
  try {
    if (json) {
      io::parse_trajectory_json(text, "t.json", &r.warnings);
    } else {
      io::parse_crazyflie_csv(text, "t.csv", &r.warnings);
    }
  } catch (const InputError& e) {
    r.error = true;
    r.field = e.field();
    r.message = e.message();
    r.line = e.line();
  }
  return r;
}

std::string text_of(const PiecewisePolynomial& p, bool json) {
  return json ? io::format_trajectory_json(p) : io::format_crazyflie_csv(p);
}

std::string line_of(const std::string& text, int line) {
  std::istringstream in(text);
  std::string l;
  for (int k = 0; k < line && std::getline(in, l); ++k) {
  }
  return l;
}

// A Crazyflie CSV with every number printed by printf(format), as other tools write them.
std::string printed_csv(const PiecewisePolynomial& p, const char* format) {
  std::string out = io::crazyflie_csv_header() + "\n";
  char buf[64];
  for (int i = 0; i < p.piece_count(); ++i) {
    std::snprintf(buf, sizeof buf, format, p.duration(i));
    out += buf;
    for (int d = 0; d < 4; ++d) {
      for (int j = 0; j < 8; ++j) {
        std::snprintf(buf, sizeof buf, format, d < p.dimension() ? p.coefficient(i, d, j) : 0.0);
        out += std::string(",") + buf;
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace

// Every reader, every axis, every derivative: a jump at the last junction (so nothing after it
// moves) in position, velocity or acceleration is an error naming the piece, the axis and the
// line; in jerk a warning; in snap nothing.
TEST(Continuity, EveryReaderRefusesAJumpInEveryAxisAndDerivative) {
  const PiecewisePolynomial base = planned(4, 4, 4, 1);  // degree 7, C^6
  const int last = base.piece_count() - 1;
  for (const bool json : {true, false}) {
    ASSERT_FALSE(read_text(text_of(base, json), json).error);
    ASSERT_TRUE(read_text(text_of(base, json), json).warnings.empty());
    for (int axis = 0; axis < 4; ++axis) {
      for (int r = 0; r <= 4; ++r) {
        for (const double jump : {0.05, -0.05}) {
          const PiecewisePolynomial p = with_jump(base, last, axis, r, jump);
          const std::string text = text_of(p, json);
          const Read got = read_text(text, json);
          const std::string where = std::string(json ? "json" : "csv") + " axis " + kAxes[axis] +
                                    " derivative " + std::to_string(r);
          if (r <= 2) {
            ASSERT_TRUE(got.error) << where;
            const std::string expected_start =
                std::string(kAxes[axis]) + ": " + kQuantity[axis][r] + " jumps by 0.05";
            EXPECT_EQ(got.message.rfind(expected_start, 0), 0u) << where << ": " << got.message;
            EXPECT_NE(got.message.find("from piece " + std::to_string(last - 1) + " to piece " +
                                       std::to_string(last)),
                      std::string::npos)
                << got.message;
            if (json) {
              EXPECT_EQ(got.field,
                        "coefficients[" + std::to_string(axis) + "][" + std::to_string(last) + "]");
              // The line named holds the moved coefficient.
              const double moved = p.coefficient(last, axis, r);
              EXPECT_NE(line_of(text, got.line).find(io::format_double(moved)), std::string::npos)
                  << where << " line " << got.line;
            } else {
              EXPECT_EQ(got.field, std::string(kAxes[axis]) + "^" + std::to_string(r));
              EXPECT_EQ(got.line, last + 2);  // the header is line 1, piece 0 line 2
            }
          } else if (r == 3) {
            ASSERT_FALSE(got.error) << where << ": " << got.message;
            ASSERT_EQ(got.warnings.size(), 1u) << where;
            EXPECT_EQ(
                got.warnings[0].rfind(
                    std::string(kAxes[axis]) + ": " + kQuantity[axis][3] + " jumps by 0.05", 0),
                0u)
                << got.warnings[0];
            EXPECT_NE(got.warnings[0].find("body rates step"), std::string::npos);
          } else {
            EXPECT_FALSE(got.error) << where << ": " << got.message;
            EXPECT_TRUE(got.warnings.empty()) << where;
          }
        }
      }
    }
  }
}

// The first junction too, in a file of two pieces; and a jump far below the tolerance reads.
TEST(Continuity, FirstJunctionAndJumpsBelowTheTolerance) {
  const PiecewisePolynomial base = planned(3, 3, 2, 2);  // degree 5, C^4
  for (const bool json : {true, false}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int r = 0; r <= 2; ++r) {
        const Read big = read_text(text_of(with_jump(base, 1, axis, r, 1e-3), json), json);
        EXPECT_TRUE(big.error) << axis << " " << r;
        EXPECT_NE(big.message.find("from piece 0 to piece 1"), std::string::npos);
        const Read tiny = read_text(text_of(with_jump(base, 1, axis, r, 1e-10), json), json);
        EXPECT_FALSE(tiny.error) << axis << " " << r << ": " << tiny.message;
      }
    }
  }
}

// The issue's example: a JSON whose position jumps from 1 to 50 m between two pieces.
TEST(Continuity, PositionJumpingFromOneToFiftyMetresIsAnError) {
  const std::string text = R"({
  "format": "flatflight-trajectory", "version": 1, "dimension": 3, "degree": 1,
  "durations": [1, 1],
  "coefficients": [
    [[0, 1], [50, 1]],
    [[0, 0], [0, 0]],
    [[1, 0], [1, 0]]
  ]
})";
  const Read r = read_text(text, true);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.field, "coefficients[0][1]");
  EXPECT_EQ(r.line, 5);
  EXPECT_EQ(r.message.rfind("x: position jumps by 49 m from piece 0 to piece 1 (piece 0 ends at "
                            "1 m, piece 1 starts at 50 m;",
                            0),
            0u)
      << r.message;
}

// The published Crazyswarm file (6 significant digits; its pieces meet to about 2e-4 m and
// 3e-3 m/s^3) loads without an error or a warning; the same file with one position moved by
// 1 cm (beyond what 6 digits allow there) is an error naming that row and column, and moved
// by 1e-6 m it still loads.
TEST(Continuity, CrazyswarmFileLoadsAndAMovedPositionIsFound) {
  std::vector<std::string> warnings;
  const PiecewisePolynomial traj0 = io::read_crazyflie_csv(kTraj0, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  std::vector<std::string> lines;
  {
    std::istringstream in(io::read_file(kTraj0));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  const auto moved = [&](double by) {
    std::vector<std::string> copy = lines;
    std::string& row = copy[6];  // piece 5, line 7
    const std::size_t a = row.find(',') + 1, b = row.find(',', a);
    const double x0 = std::stod(row.substr(a, b - a));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x0 + by);
    row.replace(a, b - a, buf);
    std::string text;
    for (const auto& l : copy) text += l + "\n";
    return text;
  };
  const Read far = read_text(moved(0.01), false);
  ASSERT_TRUE(far.error);
  EXPECT_EQ(far.line, 7);
  EXPECT_EQ(far.field, "x^0");
  EXPECT_EQ(far.message.rfind("x: position jumps by 0.01", 0), 0u) << far.message;
  EXPECT_NE(far.message.find("from piece 4 to piece 5"), std::string::npos);
  EXPECT_NE(far.message.find("printed with 6 significant digits"), std::string::npos);
  const Read near = read_text(moved(1e-6), false);
  EXPECT_FALSE(near.error) << near.message;
}

// The tolerance follows the printed digits: the same planned trajectory printed with 6
// significant digits reads (its pieces meet only to the rounding), while a jump of 1e-4 m,
// within what 6 digits allow on a scale of metres, is an error in the file printed exactly.
TEST(Continuity, ToleranceFollowsThePrintedDigits) {
  const PiecewisePolynomial p = planned(4, 4, 6, 3);
  const Read six = read_text(printed_csv(p, "%.6g"), false);
  EXPECT_FALSE(six.error) << six.message;
  EXPECT_TRUE(six.warnings.empty());
  for (const double jump : {1e-4, 1e-2}) {
    const PiecewisePolynomial q = with_jump(p, 5, 0, 0, jump);
    EXPECT_TRUE(read_text(text_of(q, false), false).error) << jump;
    const Read six_jump = read_text(printed_csv(q, "%.6g"), false);
    EXPECT_EQ(six_jump.error, jump > 1e-3) << jump << ": " << six_jump.message;
  }
  // Printed with 10 digits: the tolerance is in between.
  const Read ten = read_text(printed_csv(with_jump(p, 5, 0, 0, 1e-4), "%.10g"), false);
  EXPECT_TRUE(ten.error);
  EXPECT_NE(ten.message.find("printed with 10 significant digits"), std::string::npos)
      << ten.message;
  // Fixed decimals (%.6f): small coefficients keep only their absolute precision, 5e-7.
  const Read fixed = read_text(printed_csv(p, "%.6f"), false);
  EXPECT_FALSE(fixed.error) << fixed.message;
  EXPECT_TRUE(read_text(printed_csv(with_jump(p, 5, 1, 1, 1e-2), "%.6f"), false).error);
}

// A yaw that turns by whole turns between pieces keeps its heading: read, with a warning;
// by one radian it is an error.
TEST(Continuity, YawMayTurnByWholeTurns) {
  const auto text = [](double yaw1) {
    std::vector<double> c(2 * 4 * 2, 0.0);
    c[(0 * 4 + 3) * 2] = 0.9 * std::numbers::pi;
    c[(1 * 4 + 3) * 2] = yaw1;
    return io::format_trajectory_json(PiecewisePolynomial(4, 1, {1.0, 1.0}, c));
  };
  const Read turned = read_text(text(0.9 * std::numbers::pi - 2.0 * std::numbers::pi), true);
  EXPECT_FALSE(turned.error) << turned.message;
  ASSERT_EQ(turned.warnings.size(), 1u);
  EXPECT_NE(turned.warnings[0].find("whole turns"), std::string::npos) << turned.warnings[0];
  EXPECT_TRUE(read_text(text(0.9 * std::numbers::pi + 4.0 * std::numbers::pi), true)
                  .warnings[0]
                  .find("yaw turns by 4 pi") != std::string::npos);
  const Read jumped = read_text(text(0.9 * std::numbers::pi + 1.0), true);
  EXPECT_TRUE(jumped.error);
  EXPECT_EQ(jumped.message.rfind("yaw: yaw jumps by 1 rad", 0), 0u) << jumped.message;
}

// Coefficients that are finite but whose values overflow over the piece are refused.
TEST(Continuity, PiecesThatOverflowAreRefused) {
  std::vector<double> c(3 * 8, 0.0);
  c[1 * 8 + 7] = 1e300;
  const std::string text = io::format_trajectory_json(PiecewisePolynomial(3, 7, {1e10}, c));
  const Read r = read_text(text, true);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.field, "coefficients[1][0]");
  EXPECT_NE(r.message.find("y: piece 0 overflows double precision"), std::string::npos)
      << r.message;
}

// What our own planner writes reads back: minimum acceleration (C^2: a warning for its jerk),
// jerk and snap (none), neighbouring durations up to 1000x apart, and re-fitted pieces.
TEST(Continuity, OurOwnOutputsReadBack) {
  int jerk_warnings = 0;
  for (int order = 2; order <= 4; ++order) {
    for (unsigned seed = 0; seed < 20; ++seed) {
      const PiecewisePolynomial p = planned(order, 4, 8, seed, seed % 2 ? 31.6 : 1.5);
      for (const bool json : {true, false}) {
        const Read r = read_text(text_of(p, json), json);
        ASSERT_FALSE(r.error) << "order " << order << " seed " << seed << ": " << r.message;
        if (order == 2) {
          EXPECT_EQ(r.warnings.size(), 1u);
          jerk_warnings += static_cast<int>(r.warnings.size());
        } else {
          EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
        }
      }
    }
  }
  EXPECT_EQ(jerk_warnings, 40);
  flatflight::trajectory::RefitOptions o;
  o.max_pieces = 5;
  const PiecewisePolynomial refit =
      flatflight::trajectory::refit(planned(4, 4, 12, 7), o).trajectory;
  for (const bool json : {true, false}) {
    const Read r = read_text(text_of(refit, json), json);
    EXPECT_FALSE(r.error) << r.message;
    EXPECT_TRUE(r.warnings.empty());
  }
}

// read_trajectory passes the warnings on.
TEST(Continuity, ReadTrajectoryReturnsTheWarnings) {
  const fs::path path =
      fs::temp_directory_path() / ("flatflight_continuity_" + std::to_string(::getpid()) + ".json");
  io::write_trajectory(path, planned(2, 3, 3, 4), io::TrajectoryFormat::kJson);
  std::vector<std::string> warnings;
  io::read_trajectory(path, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("jerk"), std::string::npos);
  io::read_trajectory(path);  // no sink: still reads
  fs::remove(path);
}

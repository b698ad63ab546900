// The bad-input catalogue (docs/errors.md), files and the planner: waypoint YAML
// and CSV, trajectory JSON, Crazyflie CSV, sampled CSV, the minimum-derivative solver. Each
// case checks the exact message a user sees: "FILE:LINE: FIELD: MESSAGE".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "../support/expect_error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::hardening {
namespace {

using flatflight::testing::input_error;
using flatflight::testing::Thrown;
using flatflight::testing::thrown_by;

std::string yaml(const std::string& text) {
  return input_error([&] { io::parse_waypoints_yaml(text, "w.yaml"); });
}
std::string csv(const std::string& text) {
  return input_error([&] { io::parse_waypoints_csv(text, "w.csv"); });
}
std::string json(const std::string& text) {
  return input_error([&] { io::parse_trajectory_json(text, "t.json"); });
}
std::string crazyflie(const std::string& text) {
  return input_error([&] { io::parse_crazyflie_csv(text, "cf.csv"); });
}
std::string problem_error(const io::WaypointFile& f, int order) {
  return input_error([&] { planning::make_waypoint_problem(f, order); });
}

const std::string kCrazyflieHeader =
    "Duration,x^0,x^1,x^2,x^3,x^4,x^5,x^6,x^7,y^0,y^1,y^2,y^3,y^4,y^5,y^6,y^7,z^0,z^1,z^2,"
    "z^3,z^4,z^5,z^6,z^7,yaw^0,yaw^1,yaw^2,yaw^3,yaw^4,yaw^5,yaw^6,yaw^7\n";
// One piece with `value` in column `column` (0 = Duration) and zeros elsewhere.
std::string crazyflie_row(int column, const std::string& value) {
  std::string row;
  for (int c = 0; c < 33; ++c) {
    row += (c ? "," : "") + (c == column ? value : c == 0 ? std::string("1") : std::string("0"));
  }
  return row + "\n";
}

const std::string kJsonHead =
    R"({"format": "flatflight-trajectory", "version": 1, "dimension": 1, "degree": 1,)";

// --- NaN and infinity anywhere -------------------------------------------------------------

TEST(BadFiles, NaNAndInfinity) {
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, .nan]\n  - [1, 0, 1]\n"),
            "w.yaml:2: waypoints[0][2]: expected a finite number, got '.nan'");
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, 0]\n  - {position: [1, 0, 1], time: .inf}\n"),
            "w.yaml:3: waypoints[1].time: expected a finite number, got '.inf'");
  EXPECT_EQ(csv("x,y,z\n0,0,0\n1,inf,0\n"), "w.csv:3: y: expected a finite number, got 'inf'");
  EXPECT_EQ(csv("t,x,y,z\nnan,0,0,0\n1,1,0,0\n"),
            "w.csv:2: t: expected a finite number, got 'nan'");
  EXPECT_EQ(csv("x,y,z\n0,0,0\n1e999,0,0\n"),  // overflows a double
            "w.csv:3: x: expected a finite number, got '1e999'");
  EXPECT_EQ(json(kJsonHead + R"( "durations": [NaN], "coefficients": [[[0, 1]]]})")
                .rfind("t.json:1: json: syntax error", 0),
            0u);
  EXPECT_EQ(crazyflie(kCrazyflieHeader + crazyflie_row(12, "nan")),
            "cf.csv:2: y^3: expected a finite number, got 'nan'");
  EXPECT_EQ(crazyflie(kCrazyflieHeader + crazyflie_row(0, "inf")),
            "cf.csv:2: Duration: expected a finite number, got 'inf'");
  EXPECT_EQ(input_error([] { io::parse_samples_csv("t,x\n0,1\n0.1,-inf\n", "s.csv"); }),
            "s.csv:3: x: expected a finite number, got '-inf'");
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(3, 3);
  points(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(input_error([&] {
              trajectory::MinimumDerivativeProblem(4, points, {1.0, 1.0});
            }),
            "waypoints: waypoint 1: coordinate 1 must be finite");
  trajectory::MinimumDerivativeProblem p(4, Eigen::MatrixXd::Zero(3, 3), {1.0, 1.0});
  EXPECT_EQ(input_error([&] { p.fix(1, 2, 0, std::numeric_limits<double>::infinity()); }),
            "waypoints: waypoint 1: derivative 2 must be finite");
}

// --- zero or negative durations ------------------------------------------------------------

TEST(BadFiles, ZeroOrNegativeDurations) {
  EXPECT_EQ(input_error([] {
              trajectory::MinimumDerivativeProblem(4, Eigen::MatrixXd::Zero(3, 3), {1.0, 0.0});
            }),
            "durations: piece 1: duration must be positive and finite");
  EXPECT_EQ(input_error([] {
              trajectory::MinimumDerivativeProblem(4, Eigen::MatrixXd::Zero(3, 3), {-1.0, 1.0});
            }),
            "durations: piece 0: duration must be positive and finite");
  EXPECT_EQ(yaml("waypoints:\n  - {position: [0, 0, 0], time: 0}\n"
                 "  - {position: [1, 0, 0], time: 2}\n  - {position: [2, 0, 0], time: 2}\n"),
            "w.yaml:4: waypoints[2].time: times must increase: 2 follows 2");
  EXPECT_EQ(csv("t,x,y,z\n0,0,0,0\n-1,1,0,0\n"),
            "w.csv:3: waypoints[1].time: times must increase: -1 follows 0");
  EXPECT_EQ(csv("x,y,z\n0,0,0\n0,0,0\n"),
            "w.csv:3: waypoints[1]: repeats the previous waypoint: time allocation would give a "
            "zero duration (give times to hover there)");
  EXPECT_EQ(json(kJsonHead + R"( "durations": [1, 0], "coefficients": [[[0, 1], [1, 1]]]})"),
            "t.json:1: durations[1]: must be positive");
  EXPECT_EQ(crazyflie(kCrazyflieHeader + crazyflie_row(0, "0")),
            "cf.csv:2: Duration: must be positive");
  EXPECT_EQ(crazyflie(kCrazyflieHeader + crazyflie_row(0, "1") + crazyflie_row(0, "-0.5")),
            "cf.csv:3: Duration: must be positive");
}

// --- fewer than two waypoints --------------------------------------------------------------

TEST(BadFiles, FewerThanTwoWaypoints) {
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, 1]\n"),
            "w.yaml:2: waypoints: at least 2 waypoints are needed, got 1");
  EXPECT_EQ(yaml("waypoints: []\n"), "w.yaml: waypoints: at least 2 waypoints are needed, got 0");
  EXPECT_EQ(csv("x,y,z\n1,2,3\n"), "w.csv:2: waypoints: at least 2 waypoints are needed, got 1");
  EXPECT_EQ(csv("x,y,z\n"), "w.csv:1: waypoints: at least 2 waypoints are needed, got 0");
  EXPECT_EQ(
      input_error([] { trajectory::MinimumDerivativeProblem(4, Eigen::MatrixXd::Zero(3, 1), {}); }),
      "waypoints: need at least 2 waypoints");
}

// --- constraints that contradict -----------------------------------------------------------

TEST(BadFiles, ContradictoryConstraints) {
  const auto rest_but_moving = io::parse_waypoints_yaml(
      "boundary: rest\nwaypoints:\n  - position: [0, 0, 0]\n    velocity: [1, 0, 0]\n"
      "  - [1, 0, 0]\n",
      "w.yaml");
  EXPECT_EQ(problem_error(rest_but_moving, 4),
            "w.yaml:4: waypoints[0].velocity: is 1 on axis x but the boundary is written as rest "
            "(zero)");
  const auto jerk_fixed = io::parse_waypoints_yaml(
      "waypoints:\n  - [0, 0, 0]\n  - position: [1, 0, 0]\n    jerk: [0, 0, 0]\n  - [2, 0, 0]\n",
      "w.yaml");
  EXPECT_EQ(problem_error(jerk_fixed, 2),
            "w.yaml:4: waypoints[1].jerk: cannot be fixed in a minimum-acceleration trajectory (it "
            "fixes position, velocity only)");
  EXPECT_EQ(yaml("yaw: {mode: face_travel}\nwaypoints:\n  - [0, 0, 0]\n"
                 "  - {position: [1, 0, 0], yaw: 1}\n"),
            "w.yaml:4: waypoints[1].yaw: contradicts yaw mode face_travel");
  EXPECT_EQ(
      yaml("yaw: {mode: none}\nwaypoints:\n  - [0, 0, 0]\n  - {position: [1, 0, 0], yaw: 1}\n"),
      "w.yaml:1: yaw.mode: is none but waypoints give a yaw");
  EXPECT_EQ(yaml("waypoints:\n  - {position: [0, 0, 0], time: 0}\n  - [1, 0, 0]\n"),
            "w.yaml:3: waypoints[1].time: missing: give a time on every waypoint or on none");
  // Solver level: every derivative free at both ends of one piece leaves it non-unique.
  trajectory::MinimumDerivativeProblem free(4, Eigen::MatrixXd::Zero(3, 2), {1.0});
  for (int r = 0; r < 4; ++r) {
    free.set_free(0, r);
    free.set_free(1, r);
  }
  EXPECT_EQ(
      input_error([&] { trajectory::solve_minimum_derivative(free); }).rfind("constraints: ", 0),
      0u)
      << input_error([&] { trajectory::solve_minimum_derivative(free); });
  EXPECT_EQ(input_error([] {
              trajectory::MinimumDerivativeProblem(5, Eigen::MatrixXd::Zero(3, 2), {1.0});
            }),
            "order: must be 2 (acceleration), 3 (jerk) or 4 (snap)");
}

// --- unknown keys, wrong types -------------------------------------------------------------

TEST(BadFiles, UnknownKeys) {
  EXPECT_EQ(yaml("waypoints: [[0, 0, 0], [1, 0, 0]]\nspeed: 3\n"),
            "w.yaml:2: speed: unknown key (expected one of: boundary, format, order, "
            "time_allocation, version, waypoints, yaw)");
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, 0]\n  - {position: [1, 0, 0], velocty: [0, 0, 0]}\n"),
            "w.yaml:3: waypoints[1].velocty: unknown key (expected one of: acceleration, jerk, "
            "position, time, velocity, yaw)");
  EXPECT_EQ(csv("x,y,z,vx\n0,0,0,0\n1,0,0,0\n"),
            "w.csv:1: header: unknown column 'vx' (expected t, x, y, z and optionally yaw)");
  EXPECT_EQ(json(kJsonHead + R"( "durations": [1], "coefficients": [[[0, 1]]], "units": "m"})"),
            "t.json:1: units: unknown key");
}

TEST(BadFiles, WrongTypes) {
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, zero]\n  - [1, 0, 0]\n"),
            "w.yaml:2: waypoints[0][2]: expected a finite number, got 'zero'");
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0]\n  - [1, 0, 0]\n"),
            "w.yaml:2: waypoints[0]: expected [x, y, z], got a list");
  EXPECT_EQ(yaml("waypoints: 3\n"), "w.yaml:1: waypoints: expected a list, got '3'");
  EXPECT_EQ(yaml("order: fast\nwaypoints: [[0, 0, 0], [1, 0, 0]]\n"),
            "w.yaml:1: order: expected acc, jerk or snap, got 'fast'");
  EXPECT_EQ(yaml("- [0, 0, 0]\n- [1, 0, 0]\n"),
            "w.yaml:1: document: expected a mapping with a 'waypoints' list at the top level, "
            "got a list");
  EXPECT_EQ(json(kJsonHead + R"( "durations": ["1"], "coefficients": [[[0, 1]]]})"),
            "t.json:1: durations[0]: expected a number");
  EXPECT_EQ(json(R"({"format": "flatflight-trajectory", "version": 1, "degree": 1.5,)"
                 R"( "durations": [1], "coefficients": [[[0, 1]]]})"),
            "t.json:1: degree: expected an integer");
  EXPECT_EQ(json(kJsonHead + R"( "durations": [1], "coefficients": [[[0, 1, 2]]]})"),
            "t.json:1: coefficients[0][0]: expected 2 coefficients (degree + 1)");
  EXPECT_EQ(json(R"({"format": "flatflight-trajectory", "version": 1, "dimension": 2,)"
                 R"( "degree": 1, "durations": [1], "coefficients": [[[0, 1]]]})"),
            "t.json:1: dimension: says 2 but \"coefficients\" has 1 axes");
  EXPECT_EQ(json("[1, 2]"), "t.json: json: expected an object at the top level");
  EXPECT_EQ(crazyflie(kCrazyflieHeader + crazyflie_row(5, "0x10")),
            "cf.csv:2: x^4: expected a finite number, got '0x10'");
}

// --- empty, truncated, not UTF-8 -----------------------------------------------------------

TEST(BadFiles, EmptyFiles) {
  EXPECT_EQ(yaml(""), "w.yaml: file: is empty");
  EXPECT_EQ(yaml("  \t "), "w.yaml: file: is empty");
  EXPECT_EQ(yaml("  \n\t\n\n"), "w.yaml: file: is empty");
  EXPECT_EQ(csv("\r\n\r\n"), "w.csv: file: is empty");
  EXPECT_EQ(csv(""), "w.csv: file: is empty");
  EXPECT_EQ(json(""), "t.json: file: is empty");
  EXPECT_EQ(crazyflie(""), "cf.csv: file: is empty");
  EXPECT_EQ(crazyflie(kCrazyflieHeader), "cf.csv:1: file: holds a header but no pieces");
  EXPECT_EQ(input_error([] { io::parse_samples_csv("", "s.csv"); }), "s.csv: file: is empty");
}

TEST(BadFiles, TruncatedFiles) {
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, 0]\n  - [1, 0"),
            "w.yaml:3: yaml: end of sequence flow not found");
  EXPECT_EQ(csv("x,y,z\n0,0,0\n1,0\n"), "w.csv:3: row: expected 3 columns, got 2");
  EXPECT_EQ(json(kJsonHead + R"( "durations": [1], "coeff)"),
            "t.json:1: json: syntax error while parsing object key - invalid string: missing "
            "closing quote; last read: '\"coeff'; expected string literal");
  std::string cut = kCrazyflieHeader + crazyflie_row(0, "1");
  cut = cut.substr(0, cut.size() - 20);
  EXPECT_EQ(crazyflie(cut), "cf.csv:2: row: expected 33 columns, got 24 (truncated file?)");
}

TEST(BadFiles, NotUtf8) {
  EXPECT_EQ(yaml("waypoints:\n  - [0, 0, 0]\n  - [1, 0, \xff]\n"),
            "w.yaml:3: file: not UTF-8 text (byte 0xFF)");
  EXPECT_EQ(csv("x,y,z\n0,0,0\n\xc3\x28,0,0\n"), "w.csv:3: file: not UTF-8 text (byte 0xC3)");
  EXPECT_EQ(json("{\"comment\": \"\xed\xa0\x80\"}"),  // a UTF-16 surrogate
            "t.json:1: file: not UTF-8 text (byte 0xED)");
  EXPECT_EQ(crazyflie(kCrazyflieHeader + "\xc0\xaf"),  // overlong '/'
            "cf.csv:2: file: not UTF-8 text (byte 0xC0)");
  // UTF-16 with a byte order mark, as some editors save "Unicode" text.
  EXPECT_EQ(csv(std::string("\xff\xfex\0,\0y\0", 8)), "w.csv:1: file: not UTF-8 text (byte 0xFF)");
}

// --- huge numbers of pieces ----------------------------------------------------------------

TEST(BadFiles, HugeNumbersOfPieces) {
  EXPECT_EQ(json(R"({"format": "flatflight-trajectory", "version": 1, "degree": 1000001,)"
                 R"( "durations": [1], "coefficients": [[[0, 1]]]})"),
            "t.json:1: degree: out of range");
  // A sampled file of more than 10^8 rows is refused before anything is allocated.
  const trajectory::PiecewisePolynomial line(3, 1, {1e3}, {0.0, 1.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(input_error([&] { io::format_samples_csv(line, 1e6); }).rfind("rate: ", 0), 0u)
      << input_error([&] { io::format_samples_csv(line, 1e6); });
  // More pieces than a Crazyflie holds: written, with a warning naming the limit.
  std::vector<double> durations(40, 0.5), coefficients(40 * 4 * 8, 0.0);
  const trajectory::PiecewisePolynomial many(4, 7, durations, coefficients);
  std::vector<std::string> warnings;
  io::format_crazyflie_csv(many, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "the trajectory has 40 pieces but a Crazyflie holds at most 31 (4096 bytes); the "
            "file is written anyway, re-fit it into 31 pieces to fly it");
}

TEST(BadFiles, MissingAndDirectoryPaths) {
  const auto missing = std::filesystem::path(::testing::TempDir()) / "no-such-waypoints.yaml";
  EXPECT_EQ(input_error([&] { io::read_waypoints(missing); }),
            missing.string() + ": file: cannot open for reading");
  EXPECT_EQ(input_error([&] {
              io::read_trajectory(::testing::TempDir());
            }).find(": file: is a directory, not a file"),
            std::string(input_error([&] { io::read_trajectory(::testing::TempDir()); })).size() -
                std::string(": file: is a directory, not a file").size());
}

}  // namespace
}  // namespace flatflight::hardening

#pragma once
// The Crazyflie piecewise-polynomial CSV, as Crazyswarm's uav_trajectory.py reads it
// (np.loadtxt(path, delimiter=",", skiprows=1, usecols=range(33))) and uav_trajectories
// writes it:
//
//   Duration,x^0,...,x^7,y^0,...,y^7,z^0,...,z^7,yaw^0,...,yaw^7
//
// one row per piece, the piece's duration (s) then 4 x 8 coefficients in ascending powers of
// piece-local time, metres and radians. Trajectories of lower degree are padded with zeros;
// a 3-dimensional one gets a zero yaw.
//
// The firmware keeps uploaded pieces as 33 floats (132 bytes) in a 4096-byte memory, so at
// most kCrazyflieMaxPieces fit; longer files are still written (they have uses off-board) and
// a warning says so. trajectory/refit.hpp re-fits into fewer pieces.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::io {

inline constexpr int kCrazyflieDegree = 7;
inline constexpr int kCrazyflieColumns = 33;
inline constexpr int kCrazyflieMaxPieces = 31;  // floor(4096 / (33 * 4))

std::string crazyflie_csv_header();

// Throws InputError("degree") above degree 7, InputError("dimension") unless the dimension
// is 3 (x y z) or 4 (x y z yaw), and InputError(column, ..., line) for a non-finite number
// (the line it would have gone on). Appends to *warnings (when given) if the trajectory has more
// pieces than a Crazyflie holds.
std::string format_crazyflie_csv(const trajectory::PiecewisePolynomial& trajectory,
                                 std::vector<std::string>* warnings = nullptr);

// Reads as numpy would: the first line is skipped whatever it holds, blank lines and '#'
// comments are skipped, the first 33 comma-separated fields of each row are used (extra
// columns ignored). Unlike numpy, a row with fewer than 33 fields, a field that is not a
// finite number and a non-positive duration are errors naming the line and the column
// ("x^3"). Pieces must meet as in the JSON reader (docs/formats.md, "Continuity between
// pieces"; Crazyswarm's files, printed with 6 significant digits, meet to about 1e-5 of their
// scale and are read without a word): a jump is an error naming the later piece's line and the
// column of the derivative that jumps ("x^1" for a velocity), a jump in jerk a warning
// appended to *warnings. The result is 4-dimensional (x, y, z, yaw), degree 7.
trajectory::PiecewisePolynomial parse_crazyflie_csv(std::string_view text,
                                                    const std::string& source = {},
                                                    std::vector<std::string>* warnings = nullptr);

trajectory::PiecewisePolynomial read_crazyflie_csv(const std::filesystem::path& path,
                                                   std::vector<std::string>* warnings = nullptr);
// Returns the warnings of format_crazyflie_csv; the file is written either way (atomically).
std::vector<std::string> write_crazyflie_csv(const std::filesystem::path& path,
                                             const trajectory::PiecewisePolynomial& trajectory);

}  // namespace flatflight::io

#pragma once
// The flatflight JSON trajectory (schema in docs/formats.md): a PiecewisePolynomial written
// exactly, every double in its shortest round-trip form, so reading a written file gives back
// bit-identical durations and coefficients.
//
//   {"format": "flatflight-trajectory", "version": 1, "dimension": 4, "degree": 7,
//    "axes": ["x", "y", "z", "yaw"], "durations": [T_0, ...],
//    "coefficients": [[[c_000, ..., c_007], ...per piece], ...per axis]}
//
// coefficients[d][i][j] is the coefficient of tau^j (ascending powers, piece-local time) of
// axis d on piece i, the PiecewisePolynomial convention.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::io {

inline constexpr const char* kTrajectoryJsonFormat = "flatflight-trajectory";
inline constexpr int kTrajectoryJsonVersion = 1;

// Axis names written for a trajectory of this dimension: x y z (3), x y z yaw (4), yaw (1),
// q0 .. q{n-1} otherwise.
std::vector<std::string> trajectory_axis_names(int dimension);

// Throws InputError("durations[i]" / "coefficients[d][i][j]", ...) for a non-finite number
// (JSON has no text for one).
std::string format_trajectory_json(const trajectory::PiecewisePolynomial& trajectory);

// Throws InputError naming the field (e.g. "coefficients[1][3]"), the source and the line.
// Unknown keys, a key given twice, a wrong format/version, a shape that disagrees with
// "dimension"/"degree"/"durations", non-positive durations, non-numbers, and pieces that do not
// meet (position, velocity or acceleration jumping between pieces beyond what the file's
// printed precision allows; docs/formats.md, "Continuity between pieces") are errors. A jump
// in jerk, or a yaw that turns by whole turns between pieces, is read with a warning appended
// to *warnings (when given).
trajectory::PiecewisePolynomial parse_trajectory_json(std::string_view text,
                                                      const std::string& source = {},
                                                      std::vector<std::string>* warnings = nullptr);

trajectory::PiecewisePolynomial read_trajectory_json(const std::filesystem::path& path,
                                                     std::vector<std::string>* warnings = nullptr);
void write_trajectory_json(const std::filesystem::path& path,
                           const trajectory::PiecewisePolynomial& trajectory);

}  // namespace flatflight::io

#pragma once
// A trajectory sampled at a fixed rate, for plotting (pandas, PlotJuggler):
//
//   t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz[,yaw,yaw_rate,yaw_acceleration]
//
// position through snap (m, m/s, ..., m/s^4) and, for a 4-dimensional trajectory, yaw (rad),
// its rate and acceleration. Rows at t = k / rate for k = 0, 1, ... while t < total duration,
// then one at exactly the total duration. Not a trajectory format: it cannot be read back
// into pieces.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::io {

// Column names for a 3- or 4-dimensional trajectory; InputError("dimension") otherwise.
std::vector<std::string> samples_csv_columns(int dimension);

// rate in Hz, positive and finite (InputError("rate")); at most 10^8 rows (InputError("rate")).
// A sample that is not finite (coefficients whose derivatives overflow) is refused with
// InputError(column, ..., line) naming the line it would have gone on.
std::string format_samples_csv(const trajectory::PiecewisePolynomial& trajectory, double rate);
void write_samples_csv(const std::filesystem::path& path,
                       const trajectory::PiecewisePolynomial& trajectory, double rate);

// A sampled file read back (for tests and tools): the header's names and one row per sample.
struct SampledTrajectory {
  std::vector<std::string> columns;
  Eigen::MatrixXd values;  // rows x columns
};
SampledTrajectory parse_samples_csv(std::string_view text, const std::string& source = {});
SampledTrajectory read_samples_csv(const std::filesystem::path& path);

}  // namespace flatflight::io

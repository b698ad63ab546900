#pragma once
// One entry point for trajectory files: the reader is chosen from the file's extension and
// contents, the writer from a TrajectoryFormat.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::io {

enum class TrajectoryFormat {
  kJson,       // io/trajectory_json.hpp
  kCrazyflie,  // io/crazyflie_csv.hpp
  kSamples,    // io/samples_csv.hpp (write only)
};

// "json", "crazyflie", "samples"; InputError("format") otherwise.
TrajectoryFormat parse_trajectory_format(const std::string& name);
std::string to_string(TrajectoryFormat format);

// Reads a JSON trajectory or a Crazyflie CSV: ".json", or contents starting with '{', is
// JSON; ".csv" (or anything else) is the Crazyflie CSV, except that a sampled CSV (header
// starting "t,") is refused with an InputError saying it holds samples, not pieces. Warnings
// of the reader (a jump in jerk between pieces) are appended to *warnings when given.
trajectory::PiecewisePolynomial read_trajectory(const std::filesystem::path& path,
                                                std::vector<std::string>* warnings = nullptr);

struct TrajectoryWriteOptions {
  double sample_rate = 100.0;  // Hz, for TrajectoryFormat::kSamples
};

// The file's text, as write_trajectory writes it (for io::OutputSet); warnings appended.
std::string format_trajectory(const trajectory::PiecewisePolynomial& trajectory,
                              TrajectoryFormat format, const TrajectoryWriteOptions& options = {},
                              std::vector<std::string>* warnings = nullptr);

// Writes atomically (nothing partial on any error) and returns the warnings (e.g. more pieces
// than a Crazyflie holds) for the caller to show. A non-finite number is refused naming the
// file, field and line.
std::vector<std::string> write_trajectory(const std::filesystem::path& path,
                                          const trajectory::PiecewisePolynomial& trajectory,
                                          TrajectoryFormat format,
                                          const TrajectoryWriteOptions& options = {});

}  // namespace flatflight::io

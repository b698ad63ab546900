#include "flatflight/io/trajectory_files.hpp"

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_json.hpp"

namespace flatflight::io {

TrajectoryFormat parse_trajectory_format(const std::string& name) {
  if (name == "json") return TrajectoryFormat::kJson;
  if (name == "crazyflie") return TrajectoryFormat::kCrazyflie;
  if (name == "samples") return TrajectoryFormat::kSamples;
  throw InputError("format", "expected json, crazyflie or samples, got " + quote_token(name));
}

std::string to_string(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kJson:
      return "json";
    case TrajectoryFormat::kCrazyflie:
      return "crazyflie";
    case TrajectoryFormat::kSamples:
      return "samples";
  }
  return "unknown";
}

trajectory::PiecewisePolynomial read_trajectory(const std::filesystem::path& path,
                                                std::vector<std::string>* warnings) {
  const std::string text = read_file(path);
  const std::string source = path.string();
  const std::string_view body = detail::trim(text);
  if (path.extension() == ".json" || (!body.empty() && body.front() == '{')) {
    return parse_trajectory_json(text, source, warnings);
  }
  const std::string_view first_line = detail::trim(body.substr(0, body.find('\n')));
  if (first_line.substr(0, 2) == "t,") {
    throw InputError("file",
                     "holds trajectory samples (header t,x,y,z,...), not pieces: it cannot be "
                     "read back as a trajectory",
                     source, 1);
  }
  return parse_crazyflie_csv(text, source, warnings);
}

std::string format_trajectory(const trajectory::PiecewisePolynomial& trajectory,
                              TrajectoryFormat format, const TrajectoryWriteOptions& options,
                              std::vector<std::string>* warnings) {
  switch (format) {
    case TrajectoryFormat::kJson:
      return format_trajectory_json(trajectory);
    case TrajectoryFormat::kCrazyflie:
      return format_crazyflie_csv(trajectory, warnings);
    case TrajectoryFormat::kSamples:
      return format_samples_csv(trajectory, options.sample_rate);
  }
  throw InputError("format", "unknown trajectory format");
}

std::vector<std::string> write_trajectory(const std::filesystem::path& path,
                                          const trajectory::PiecewisePolynomial& trajectory,
                                          TrajectoryFormat format,
                                          const TrajectoryWriteOptions& options) {
  std::vector<std::string> warnings;
  write_file_atomically(path, detail::naming_file(path, [&] {
                          return format_trajectory(trajectory, format, options, &warnings);
                        }));
  return warnings;
}

}  // namespace flatflight::io

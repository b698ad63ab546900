#include "flatflight/io/samples_csv.hpp"

#include <cmath>

#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io {

std::vector<std::string> samples_csv_columns(int dimension) {
  if (dimension != 3 && dimension != 4) {
    throw InputError("dimension",
                     "a sampled trajectory has 3 (x y z) or 4 (x y z yaw) axes, "
                     "this one has " +
                         std::to_string(dimension));
  }
  std::vector<std::string> cols = {"t"};
  for (const char* prefix : {"", "v", "a", "j", "s"}) {
    for (const char* axis : {"x", "y", "z"}) cols.push_back(std::string(prefix) + axis);
  }
  if (dimension == 4) {
    cols.insert(cols.end(), {"yaw", "yaw_rate", "yaw_acceleration"});
  }
  return cols;
}

std::string format_samples_csv(const trajectory::PiecewisePolynomial& trajectory, double rate) {
  if (trajectory.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (!std::isfinite(rate) || !(rate > 0.0)) {
    throw InputError("rate", "must be a positive, finite sample rate in Hz");
  }
  const int dim = trajectory.dimension();
  const auto cols = samples_csv_columns(dim);
  const double total = trajectory.total_duration();
  const double steps = std::floor(total * rate);
  if (!(steps < 1e8)) throw InputError("rate", "would give more than 10^8 samples");
  std::string out;
  for (std::size_t c = 0; c < cols.size(); ++c) out += (c ? "," : "") + cols[c];
  out += "\n";
  double derivs[5 * 4];
  int line = 1;
  const auto row = [&](double t) {
    ++line;
    trajectory.evaluate_derivatives(t, 4, derivs);
    detail::append_csv_number(out, t, cols[0], line, true);
    std::size_t column = 1;
    for (int r = 0; r <= 4; ++r) {
      for (int d = 0; d < 3; ++d) {
        detail::append_csv_number(out, derivs[r * dim + d], cols[column++], line);
      }
    }
    if (dim == 4) {
      for (int r = 0; r <= 2; ++r) {
        detail::append_csv_number(out, derivs[r * dim + 3], cols[column++], line);
      }
    }
    out += "\n";
  };
  const auto count = static_cast<long long>(steps);
  for (long long k = 0; k <= count; ++k) {
    const double t = static_cast<double>(k) / rate;
    if (t >= total) break;
    row(t);
  }
  row(total);
  return out;
}

void write_samples_csv(const std::filesystem::path& path,
                       const trajectory::PiecewisePolynomial& trajectory, double rate) {
  write_file_atomically(
      path, detail::naming_file(path, [&] { return format_samples_csv(trajectory, rate); }));
}

SampledTrajectory parse_samples_csv(std::string_view text, const std::string& source) {
  detail::require_utf8(text, source);
  const auto rows = detail::split_csv(text);
  if (rows.empty()) throw InputError("file", "is empty", source);
  SampledTrajectory out;
  for (const auto f : rows[0].fields) out.columns.emplace_back(f);
  if (out.columns.empty() || out.columns[0] != "t") {
    throw InputError("header", "expected a sampled trajectory starting with column t", source,
                     rows[0].line);
  }
  const auto width = static_cast<Eigen::Index>(out.columns.size());
  out.values.resize(static_cast<Eigen::Index>(rows.size() - 1), width);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (static_cast<Eigen::Index>(rows[r].fields.size()) != width) {
      throw InputError("row",
                       "expected " + std::to_string(width) + " columns, got " +
                           std::to_string(rows[r].fields.size()),
                       source, rows[r].line);
    }
    for (Eigen::Index c = 0; c < width; ++c) {
      out.values(static_cast<Eigen::Index>(r - 1), c) =
          detail::parse_finite_or_throw(rows[r].fields[c], out.columns[c], source, rows[r].line);
    }
  }
  return out;
}

SampledTrajectory read_samples_csv(const std::filesystem::path& path) {
  return parse_samples_csv(read_file(path), path.string());
}

}  // namespace flatflight::io

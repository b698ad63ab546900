#include "flatflight/io/crazyflie_csv.hpp"

#include "continuity.hpp"
#include "csv_text.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io {
namespace {

// "Duration", "x^0", ..., "yaw^7": the name of column `column` (0-based).
std::string column_name(int column) {
  if (column == 0) return "Duration";
  static const char* axes[] = {"x", "y", "z", "yaw"};
  const int k = column - 1;
  return std::string(axes[k / 8]) + "^" + std::to_string(k % 8);
}

}  // namespace

std::string crazyflie_csv_header() {
  std::string h;
  for (int c = 0; c < kCrazyflieColumns; ++c) h += (c ? "," : "") + column_name(c);
  return h;
}

std::string format_crazyflie_csv(const trajectory::PiecewisePolynomial& trajectory,
                                 std::vector<std::string>* warnings) {
  if (trajectory.empty()) throw InputError("trajectory", "is empty (no pieces)");
  if (trajectory.degree() > kCrazyflieDegree) {
    throw InputError("degree",
                     "a Crazyflie trajectory holds polynomials of degree at most 7, this one has "
                     "degree " +
                         std::to_string(trajectory.degree()) +
                         " (re-fit it with trajectory::refit)");
  }
  const int dim = trajectory.dimension();
  if (dim != 3 && dim != 4) {
    throw InputError("dimension",
                     "a Crazyflie trajectory has 3 (x y z) or 4 (x y z yaw) axes, "
                     "this one has " +
                         std::to_string(dim));
  }
  const int n = trajectory.piece_count();
  std::string out = crazyflie_csv_header() + "\n";
  for (int i = 0; i < n; ++i) {
    const int line = i + 2;  // after the header
    detail::append_csv_number(out, trajectory.duration(i), column_name(0), line, true);
    for (int d = 0; d < 4; ++d) {
      for (int j = 0; j <= kCrazyflieDegree; ++j) {
        const double c = d < dim ? trajectory.coefficient(i, d, j) : 0.0;
        detail::append_csv_number(out, c, column_name(1 + 8 * d + j), line);
      }
    }
    out += "\n";
  }
  if (warnings && n > kCrazyflieMaxPieces) {
    warnings->push_back("the trajectory has " + std::to_string(n) +
                        " pieces but a Crazyflie holds at most " +
                        std::to_string(kCrazyflieMaxPieces) +
                        " (4096 bytes); the file is written anyway, re-fit it into " +
                        std::to_string(kCrazyflieMaxPieces) + " pieces to fly it");
  }
  return out;
}

trajectory::PiecewisePolynomial parse_crazyflie_csv(std::string_view text,
                                                    const std::string& source,
                                                    std::vector<std::string>* warnings) {
  detail::require_utf8(text, source);
  // numpy's skiprows=1 drops the first physical line, whatever it holds.
  std::size_t first = text.find('\n');
  const std::string_view body =
      first == std::string_view::npos ? std::string_view{} : text.substr(first + 1);
  std::vector<detail::CsvRow> rows = detail::split_csv(body);
  if (rows.empty()) throw InputError("file", "holds a header but no pieces", source, 1);
  std::vector<double> durations;
  std::vector<double> coefficients;
  std::vector<int> lines;
  durations.reserve(rows.size());
  coefficients.reserve(rows.size() * 32);
  for (auto& row : rows) {
    row.line += 1;  // the header line was cut off
    if (static_cast<int>(row.fields.size()) < kCrazyflieColumns) {
      throw InputError("row",
                       "expected " + std::to_string(kCrazyflieColumns) + " columns, got " +
                           std::to_string(row.fields.size()) +
                           (row.fields.size() > 1 ? " (truncated file?)" : ""),
                       source, row.line);
    }
    for (int c = 0; c < kCrazyflieColumns; ++c) {
      const double v =
          detail::parse_finite_or_throw(row.fields[c], column_name(c), source, row.line);
      if (c == 0) {
        if (!(v > 0.0)) throw InputError("Duration", "must be positive", source, row.line);
        durations.push_back(v);
        lines.push_back(row.line);
      } else {
        coefficients.push_back(v);
      }
    }
  }
  trajectory::PiecewisePolynomial traj(4, kCrazyflieDegree, std::move(durations),
                                       std::move(coefficients));
  static const std::vector<std::string> names = {"x", "y", "z", "yaw"};
  const detail::ContinuityCheck check = detail::check_continuity(traj, names);
  if (check.error) {
    // Named by the later piece's row and the column its start value comes from ("x^1" for a
    // velocity); an overflowing piece by its row.
    const detail::Discontinuity& e = *check.error;
    const std::string column = e.overflow ? "row" : column_name(1 + 8 * e.axis + e.derivative);
    throw InputError(column, detail::describe(e, names, check.precision), source,
                     lines[static_cast<std::size_t>(e.piece)]);
  }
  if (warnings) warnings->insert(warnings->end(), check.warnings.begin(), check.warnings.end());
  return traj;
}

trajectory::PiecewisePolynomial read_crazyflie_csv(const std::filesystem::path& path,
                                                   std::vector<std::string>* warnings) {
  return parse_crazyflie_csv(read_file(path), path.string(), warnings);
}

std::vector<std::string> write_crazyflie_csv(const std::filesystem::path& path,
                                             const trajectory::PiecewisePolynomial& trajectory) {
  std::vector<std::string> warnings;
  write_file_atomically(
      path, detail::naming_file(path, [&] { return format_crazyflie_csv(trajectory, &warnings); }));
  return warnings;
}

}  // namespace flatflight::io

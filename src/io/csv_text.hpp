#pragma once
// Text-level helpers shared by the trajectory and waypoint readers: UTF-8 validation, a
// line-numbered comma splitter and strict number parsing. Internal to src/io.
#include <string>
#include <string_view>
#include <vector>

namespace flatflight::io::detail {

// Throws InputError("file", ...) naming the line of the first byte that is not UTF-8, and
// for an empty (or whitespace-only) text.
void require_utf8(std::string_view text, const std::string& source);

struct CsvRow {
  int line = 0;                          // 1-based line in the file
  std::vector<std::string_view> fields;  // trimmed of spaces, tabs and '\r'
};

// Splits into rows on '\n' and fields on ','. Text from '#' to the end of a line is a comment
// (as numpy.loadtxt treats it) and blank lines are skipped. Views point into `text`.
std::vector<CsvRow> split_csv(std::string_view text);

// Strict: the whole field must be one decimal or scientific number (optional sign); "nan" and
// "inf" are not accepted, nor are values that overflow a double.
bool parse_finite(std::string_view field, double& out);

// parse_finite or InputError(field_name, ..., source, line).
double parse_finite_or_throw(std::string_view field, const std::string& field_name,
                             const std::string& source, int line);

std::string_view trim(std::string_view s);

}  // namespace flatflight::io::detail

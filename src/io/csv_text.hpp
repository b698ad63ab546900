#pragma once
// Text-level helpers shared by the readers and writers in src/io: UTF-8 validation, a
// line-numbered comma splitter, strict number parsing, and numbers written only when finite.
// Internal to src/io.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "flatflight/error.hpp"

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

// "is nan: no output holds nan, inf or null in place of a number".
std::string non_finite_message(double value);

// Appends ',' (unless first) and format_double(value), or throws
// InputError(column, non_finite_message(value), {}, line) for NaN and infinity.
void append_csv_number(std::string& out, double value, std::string_view column, int line,
                       bool first = false);

// Runs make() (a formatter) and gives the InputErrors it throws without a file this path, so
// a writer's refusal names the file it was going to write.
template <class F>
auto naming_file(const std::filesystem::path& path, F&& make) -> decltype(make()) {
  try {
    return make();
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(e.field(), e.message(), path.string(), e.line());
  }
}

}  // namespace flatflight::io::detail

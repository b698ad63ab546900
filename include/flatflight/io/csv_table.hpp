#pragma once
// A numeric CSV table (one header line, then rows of numbers), held to the rule of every
// writer in io/: each number written exactly (io::format_double), none of them nan or
// infinite. Built row by row, so a large table is never held twice.
//
//   io::CsvTable table({"t", "x"});
//   table.add_row({0.0, 1.5});            // InputError("x", ..., line 3) for a NaN
//   out.add("samples.csv", table.text());
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace flatflight::io {

class CsvTable {
 public:
  // Throws InputError("columns", ...) for no columns or a name holding ',' or a line break.
  explicit CsvTable(std::vector<std::string> columns);

  // One value per column (InputError("row", ...) otherwise); a value that is not finite is
  // refused with InputError(column, ..., line), the line it would have gone on.
  void add_row(std::span<const double> values);
  void add_row(std::initializer_list<double> values) {
    add_row(std::span<const double>(values.begin(), values.size()));
  }

  const std::string& text() const { return text_; }
  int rows() const { return rows_; }

 private:
  std::vector<std::string> columns_;
  std::string text_;
  int rows_ = 0;
};

}  // namespace flatflight::io

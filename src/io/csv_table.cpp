#include "flatflight/io/csv_table.hpp"

#include "csv_text.hpp"
#include "flatflight/error.hpp"

namespace flatflight::io {

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw InputError("columns", "a table needs at least one column");
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].find_first_of(",\r\n") != std::string::npos) {
      throw InputError("columns", quote_token(columns_[c]) + " cannot be a CSV column name");
    }
    text_ += (c ? "," : "") + columns_[c];
  }
  text_ += '\n';
}

void CsvTable::add_row(std::span<const double> values) {
  const int line = rows_ + 2;  // after the header
  if (values.size() != columns_.size()) {
    throw InputError("row",
                     "expected " + std::to_string(columns_.size()) + " values, got " +
                         std::to_string(values.size()),
                     {}, line);
  }
  const std::size_t size = text_.size();
  try {
    for (std::size_t c = 0; c < values.size(); ++c) {
      detail::append_csv_number(text_, values[c], columns_[c], line, c == 0);
    }
  } catch (...) {
    text_.resize(size);  // the table stays as it was
    throw;
  }
  text_ += '\n';
  ++rows_;
}

}  // namespace flatflight::io

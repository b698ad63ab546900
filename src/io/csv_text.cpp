#include "csv_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "flatflight/error.hpp"
#include "flatflight/io/atomic_file.hpp"

namespace flatflight::io::detail {

void require_utf8(std::string_view text, const std::string& source) {
  int line = 1;
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  while (i < text.size()) {
    const unsigned char c = byte(i);
    if (c == '\n') ++line;
    std::size_t extra = 0;
    unsigned min_code = 0;
    unsigned code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, min_code = 0x80, code = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, min_code = 0x800, code = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, min_code = 0x10000, code = c & 0x07u;
    }
    bool ok = extra > 0;
    for (std::size_t k = 1; ok && k <= extra; ++k) {
      if (i + k >= text.size() || (byte(i + k) & 0xC0) != 0x80) {
        ok = false;
      } else {
        code = (code << 6) | (byte(i + k) & 0x3Fu);
      }
    }
    // Overlong forms, UTF-16 surrogates and code points past U+10FFFF are not UTF-8.
    ok = ok && code >= min_code && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02X", c);
      throw InputError("file", std::string("not UTF-8 text (byte ") + hex + ")", source, line);
    }
    i += extra + 1;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw InputError("file", "is empty", source);
  }
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<CsvRow> split_csv(std::string_view text) {
  std::vector<CsvRow> rows;
  int line = 0;
  std::size_t start = 0;
  // A UTF-8 byte order mark is not part of the first field.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") start = 3;
  while (start <= text.size()) {
    ++line;
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view content = text.substr(start, end - start);
    if (const auto hash = content.find('#'); hash != std::string_view::npos) {
      content = content.substr(0, hash);
    }
    if (!trim(content).empty()) {
      CsvRow row;
      row.line = line;
      std::size_t f = 0;
      while (true) {
        const std::size_t comma = content.find(',', f);
        if (comma == std::string_view::npos) {
          row.fields.push_back(trim(content.substr(f)));
          break;
        }
        row.fields.push_back(trim(content.substr(f, comma - f)));
        f = comma + 1;
      }
      rows.push_back(std::move(row));
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return rows;
}

bool parse_finite(std::string_view field, double& out) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty() || field.front() == '+') return false;
  double value = 0.0;
  const char* first = field.data();
  const char* last = first + field.size();
  const auto result = std::from_chars(first, last, value, std::chars_format::general);
  if (result.ec != std::errc() || result.ptr != last || !std::isfinite(value)) return false;
  out = value;
  return true;
}

double parse_finite_or_throw(std::string_view field, const std::string& field_name,
                             const std::string& source, int line) {
  double value = 0.0;
  if (!parse_finite(field, value)) {
    if (field.empty()) throw InputError(field_name, "missing value", source, line);
    throw InputError(field_name, "expected a finite number, got " + quote_token(field), source,
                     line);
  }
  return value;
}

std::string non_finite_message(double value) {
  return "is " + format_number(value) + ": no output holds nan, inf or null in place of a number";
}

void append_csv_number(std::string& out, double value, std::string_view column, int line,
                       bool first) {
  if (!std::isfinite(value)) {
    throw InputError(std::string(column), non_finite_message(value), {}, line);
  }
  if (!first) out += ',';
  out += format_double(value);
}

}  // namespace flatflight::io::detail

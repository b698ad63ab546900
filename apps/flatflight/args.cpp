#include "args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "flatflight/error.hpp"

namespace flatflight::cli {

double parse_number(const std::string& text, const std::string& what) {
  if (text.empty()) throw UsageError(what + ": expected a number, got an empty value");
  // Decimal text only: strtod would also read hexadecimal ("0x10" is 16) and "infinity".
  const bool decimal = text.find_first_not_of("0123456789+-.eE") == std::string::npos;
  const bool non_finite_word = text.find_first_not_of("+-nafiNAFI") == std::string::npos;
  if (!decimal && !non_finite_word) {
    throw UsageError(what + ": expected a number, got " + quote_token(text));
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE) {
    throw UsageError(what + ": expected a number, got " + quote_token(text));
  }
  if (!std::isfinite(v)) throw UsageError(what + ": must be finite, got " + quote_token(text));
  return v;
}

double in_range(const Args& args, const std::string& name, double lo, double hi, double fallback) {
  const double v = args.number_or(name, fallback);
  if (v < lo || v > hi) {
    throw UsageError("--" + name + ": must be in [" + format_number(lo) + ", " + format_number(hi) +
                     "], got " + format_number(v));
  }
  return v;
}

void with_option_names(const std::map<std::string, std::string>& options,
                       const std::function<void()>& check) {
  try {
    check();
  } catch (const InputError& e) {
    const auto it = options.find(e.field());
    if (it == options.end() || !e.file().empty()) throw;
    throw UsageError(it->second + ": " + e.message());
  }
}

void check_input(const std::string& path, const std::string& what) {
  if (path == "-") return;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return;  // the reader names a missing file
  if (!std::filesystem::is_regular_file(status)) {
    throw UsageError(what + ": " + quote_token(path) +
                     " is not a regular file (give a file, or - for standard input)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && static_cast<double>(size) > kMaxInputBytes) {
    throw UsageError(what + ": " + quote_token(path) + " holds " +
                     format_number(static_cast<double>(size), 3) + " bytes, beyond the cap of " +
                     format_number(kMaxInputBytes, 3));
  }
}

std::string read_stdin(const std::string& what) {
  std::string text;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), stdin)) > 0) {
    text.append(buf, n);
    if (static_cast<double>(text.size()) > kMaxInputBytes) {
      throw UsageError(what + ": standard input holds more than " +
                       format_number(kMaxInputBytes, 3) + " bytes, the cap");
    }
  }
  if (std::ferror(stdin)) throw std::runtime_error(what + ": cannot read standard input");
  return text;
}

io::WaypointFile read_waypoints_or_stdin(const std::string& path) {
  if (path == "-") return io::parse_waypoints_yaml(read_stdin("WAYPOINTS"), "-");
  return io::read_waypoints(path);
}

void write_stdout(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
    throw std::runtime_error("cannot write to standard output");
  }
}

Args::Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      return;
    }
    if (a == "--") {  // ends the options: the rest are positionals, whatever they look like
      positionals_.insert(positionals_.end(), argv.begin() + static_cast<long>(i) + 1, argv.end());
      return;
    }
    if (a.rfind("--", 0) != 0) {
      positionals_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs) {
      if (s.name == name) spec = &s;
    }
    if (!spec) throw UsageError("unknown option --" + name + " (see --help)");
    if (spec->takes_value) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError("--" + name + " needs a value");
        value = argv[++i];
        // "--out --format": the value is itself an option (a forgotten value); a negative
        // number ("-2") is a value. Give "--out=--x" for a value that starts with "--".
        if (value.rfind("--", 0) == 0) {
          throw UsageError("--" + name + " needs a value, got the option " + quote_token(value) +
                           " (write --" + name + "=VALUE for a value " + "that starts with --)");
        }
      }
    } else if (inline_value) {
      throw UsageError("--" + name + " takes no value");
    }
    if (values_.count(name)) throw UsageError("--" + name + " given twice");
    values_[name] = value;
  }
}

std::string Args::string(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing required option --" + name);
  return it->second;
}

std::string Args::string_or(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& name) const {
  return parse_number(string(name), "--" + name);
}

double Args::number_or(const std::string& name, double fallback) const {
  return has(name) ? number(name) : fallback;
}

long Args::integer_or(const std::string& name, long fallback) const {
  if (!has(name)) return fallback;
  const std::string text = string(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw UsageError("--" + name + ": expected an integer, got " + quote_token(text));
  }
  return v;
}

std::vector<double> Args::numbers(const std::string& name, int count) const {
  const std::string text = string(name);
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  int index = 0;
  while (std::getline(ss, item, ',')) {
    out.push_back(parse_number(item, "--" + name + " item " + std::to_string(++index)));
  }
  if (!text.empty() && text.back() == ',') {
    throw UsageError("--" + name + ": trailing comma in '" + text + "'");
  }
  if (out.empty()) throw UsageError("--" + name + ": expected a comma-separated list of numbers");
  if (count >= 0 && static_cast<int>(out.size()) != count) {
    throw UsageError("--" + name + ": expected " + std::to_string(count) + " numbers, got " +
                     std::to_string(out.size()));
  }
  return out;
}

std::string format_help(const std::string& usage, const std::string& summary,
                        const std::vector<OptionSpec>& specs) {
  std::string out = "Usage: " + usage + "\n\n" + summary + "\n\nOptions:\n";
  for (const auto& s : specs) out += "  " + s.help + "\n";
  out += "  --help             show this help\n";
  return out;
}

}  // namespace flatflight::cli

#include "args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>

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

long parse_integer(const std::string& text, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  // Decimal digits only (strtol would skip leading blanks).
  const bool digits = !text.empty() && text.find_first_not_of("0123456789+-") == std::string::npos;
  if (!digits || end != text.c_str() + text.size() || errno == ERANGE) {
    throw UsageError(what + ": expected an integer, got " + quote_token(text));
  }
  return v;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& what, int count) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  int index = 0;
  while (std::getline(ss, item, ',')) {
    out.push_back(parse_number(item, what + " item " + std::to_string(++index)));
  }
  if (!text.empty() && text.back() == ',') {
    throw UsageError(what + ": trailing comma in " + quote_token(text));
  }
  if (out.empty()) throw UsageError(what + ": expected a comma-separated list of numbers");
  if (count >= 0 && static_cast<int>(out.size()) != count) {
    throw UsageError(what + ": expected " + std::to_string(count) + " numbers, got " +
                     std::to_string(out.size()));
  }
  return out;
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

namespace {

// An option's name as CLI11 knows it: "--name".
std::string long_name(const std::string& name) {
  return "--" + name;
}

// A token echoed in a message, cut to 40 bytes (quoted only when cut).
std::string cut(const std::string& token) {
  return token.size() <= 40 ? token : quote_token(token);
}

bool takes_value(const CLI::Option* opt) {
  return opt->get_expected_max() > 0;
}

}  // namespace

bool Range::contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::text() const {
  if (!words.empty()) return words;
  const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
  if (no_lo && no_hi) return "finite";
  if (no_hi) return (lo_open ? "> " : ">= ") + format_number(lo);
  if (no_lo) return (hi_open ? "< " : "<= ") + format_number(hi);
  return (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

void Range::check(double v, const std::string& option) const {
  if (library || contains(v)) return;
  if (lo == 0.0 && lo_open && std::isinf(hi)) throw UsageError(option + ": must be positive");
  if (std::isinf(hi) && !lo_open) {
    throw UsageError(option + ": must be at least " + format_number(lo) + ", got " +
                     format_number(v));
  }
  throw UsageError(option + ": must be " + (std::isinf(hi) ? "" : "in ") + text() + ", got " +
                   format_number(v));
}

Command::Command(std::string name, std::string summary, std::string positionals)
    : name_(std::move(name)),
      summary_(std::move(summary)),
      positionals_usage_(std::move(positionals)),
      app_(std::make_unique<CLI::App>(summary_, "flatflight " + name_)) {
  app_->set_help_flag("-h,--help", "show this help");
  // Unknown options are collected and refused here (refuse_extras), before a missing required
  // option: the first mistake on the line is the one reported.
  app_->allow_extras();
  app_->add_option("positionals", positionals_, "positional arguments");
}

CLI::Option* Command::value_option(const std::string& name, const std::string& meta,
                                   const std::string& help, const std::string& range,
                                   std::function<void(const std::string&)> convert) {
  CLI::Option* opt = app_->add_option(long_name(name), raw_.emplace_back(), help);
  opt->type_name(meta);
  conversions_.push_back({opt, std::move(convert)});
  ranges_[opt] = range;
  return opt;
}

CLI::Option* Command::text(const std::string& name, std::string& value, const std::string& meta,
                           const std::string& help) {
  CLI::Option* opt =
      value_option(name, meta, help, "", [&value](const std::string& text) { value = text; });
  if (!value.empty()) opt->default_str(value);
  return opt;
}

CLI::Option* Command::number(const std::string& name, double& value, const std::string& meta,
                             const std::string& help, Range range) {
  const std::string option = long_name(name);
  CLI::Option* opt =
      value_option(name, meta, help, range.text(), [&value, option, range](const std::string& t) {
        value = parse_number(t, option);
        range.check(value, option);
      });
  opt->default_str(format_number(value));
  return opt;
}

CLI::Option* Command::integer(const std::string& name, long& value, const std::string& meta,
                              const std::string& help, Range range) {
  const std::string option = long_name(name);
  CLI::Option* opt =
      value_option(name, meta, help, range.text(), [&value, option, range](const std::string& t) {
        value = parse_integer(t, option);
        range.check(static_cast<double>(value), option);
      });
  opt->default_str(std::to_string(value));
  return opt;
}

CLI::Option* Command::numbers(const std::string& name, std::vector<double>& value, int count,
                              const std::string& meta, const std::string& help, Range range) {
  const std::string option = long_name(name);
  CLI::Option* opt = value_option(
      name, meta, help, range.text(), [&value, option, range, count](const std::string& t) {
        value = parse_numbers(t, option, count);
        for (std::size_t i = 0; i < value.size(); ++i) {
          range.check(value[i], option + " item " + std::to_string(i + 1));
        }
      });
  std::string shown;
  for (double v : value) shown += (shown.empty() ? "" : ",") + format_number(v);
  if (!shown.empty()) opt->default_str(shown);
  return opt;
}

CLI::Option* Command::flag(const std::string& name, bool& value, const std::string& help) {
  value = false;
  CLI::Option* opt = app_->add_flag(long_name(name), value, help);
  // A flag given twice is refused like a value option given twice.
  opt->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  return opt;
}

bool Command::has(const std::string& name) const {
  return app_->count(long_name(name)) > 0;
}

void Command::refuse_options_as_values(const Arguments& argv) const {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--") return;                   // what follows is positional
    if (a == "--help" || a == "-h") return;  // the help wins over what follows
    if (a.rfind("--", 0) != 0) continue;
    const auto eq = a.find('=');
    const CLI::Option* opt = app_->get_option_no_throw(a.substr(0, eq));
    if (opt == nullptr) continue;  // unknown: refuse_extras names it
    if (eq != std::string::npos) {
      if (!takes_value(opt)) throw UsageError(a.substr(0, eq) + " takes no value");
      // CLI11 would take the next argument for an empty "--name=".
      if (eq + 1 == a.size()) throw UsageError(a.substr(0, eq) + " needs a value");
      continue;
    }
    if (!takes_value(opt)) continue;
    if (i + 1 >= argv.size()) throw UsageError(a + " needs a value");
    // "--out --format": the value is itself an option (a forgotten value); a negative number
    // ("-2") is a value. Give "--out=--x" for a value that starts with "--".
    const std::string& value = argv[++i];
    if (value.rfind("--", 0) == 0) {
      throw UsageError(a + " needs a value, got the option " + quote_token(value) + " (write " + a +
                       "=VALUE for a value that starts with --)");
    }
  }
}

void Command::refuse_extras() const {
  // CLI11 keeps the "--" that ended the options among the extras.
  for (const std::string& token : app_->remaining()) {
    if (token == "--") continue;
    throw UsageError("unknown option " + cut(token.substr(0, token.find('='))) + " (see --help)");
  }
}

void Command::translate(const CLI::ParseError& e) const {
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
    // CLI11 names the option first: "--duration: At most 1 required but received 2".
    const std::string what = e.what();
    const CLI::Option* opt = app_->get_option_no_throw(what.substr(0, what.find(':')));
    if (opt != nullptr) {
      if (opt->count() > 1) throw UsageError(opt->get_name() + " given twice");
      throw UsageError(opt->get_name() + " needs a value");
    }
  }
  throw UsageError("cannot read the arguments (" + e.get_name() + "; see --help)");
}

bool Command::parse(const Arguments& argv) {
  positionals_.clear();
  refuse_options_as_values(argv);
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 reads from the back
  // The first mistake on the line is reported: an unknown option, a stray argument, a bad
  // value (in the order the options are declared), then a missing required option.
  std::optional<UsageError> missing;
  try {
    app_->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    return false;
  } catch (const CLI::RequiredError&) {
    refuse_extras();
    for (const CLI::Option* opt : app_->get_options()) {
      if (opt->get_required() && opt->count() == 0 && !missing) {
        missing.emplace("missing required option " + opt->get_name());
      }
    }
    if (!missing) missing.emplace("a required option is missing (see --help)");
  } catch (const CLI::ParseError& e) {
    refuse_extras();
    translate(e);
  }
  refuse_extras();
  if (positionals_usage_.empty() && !positionals_.empty()) {
    throw UsageError("unexpected argument " + quote_token(positionals_.front()));
  }
  for (const Conversion& c : conversions_) {
    if (c.option->count() > 0) c.convert(c.option->results().back());
  }
  if (missing) throw *missing;
  return true;
}

std::string Command::help() const {
  std::string usage = "flatflight " + name_;
  if (!positionals_usage_.empty()) usage += " " + positionals_usage_;
  std::vector<std::pair<std::string, std::string>> rows;
  std::size_t width = 0;
  for (const CLI::Option* opt : app_->get_options()) {
    if (opt->get_positional() || opt == app_->get_help_ptr()) continue;
    std::string left = opt->get_name();
    if (takes_value(opt)) left += " " + opt->get_type_name();
    std::string notes;
    const auto range = ranges_.find(opt);
    if (range != ranges_.end() && !range->second.empty()) notes = "range " + range->second + "; ";
    if (!takes_value(opt)) {
      notes += "flag, default off";
    } else if (opt->get_required()) {
      notes += "required";
      usage += " " + left;
    } else {
      notes += "default " +
               (opt->get_default_str().empty() ? std::string("none") : opt->get_default_str());
    }
    rows.emplace_back(left, opt->get_description() + " (" + notes + ")");
    width = std::max(width, left.size());
  }
  rows.emplace_back("--help, -h", "show this help");
  usage += " [OPTIONS]";
  std::string out = "Usage: " + usage + "\n\n" + summary_ + "\n\nOptions:\n";
  for (const auto& [left, right] : rows) {
    out += "  " + left + std::string(std::max<std::size_t>(width, 10) + 2 - left.size(), ' ') +
           right + "\n";
  }
  return out;
}

int Command::print_help() const {
  std::fputs(help().c_str(), stdout);
  return kExitDone;
}

}  // namespace flatflight::cli

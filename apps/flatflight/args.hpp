#pragma once
// The subcommands' command lines, on CLI11: a Command holds one CLI::App whose options are
// bound to typed variables ("--name value", "--name=value", flags, positionals, "--" ending
// the options, --help). CLI11 reads the command line; this layer converts numbers (decimal
// text only, finite, within the option's documented range) and turns every failure into one
// UsageError line that names the option, as docs/errors.md states.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "flatflight/io/waypoints.hpp"

namespace flatflight::cli {

// The one exit-code table (docs/errors.md), used by every command.
inline constexpr int kExitDone = 0;             // done, and every stated criterion passed
inline constexpr int kExitBadInput = 1;         // bad input in a file or parameter, failed write
inline constexpr int kExitUsage = 2;            // usage: option, value, range, work cap
inline constexpr int kExitBeyondLimits = 3;     // written, but beyond the vehicle's limits
inline constexpr int kExitCriterionFailed = 4;  // ran and written, but a criterion failed

// The largest output a command builds in memory before writing it atomically (bytes).
inline constexpr double kMaxOutputBytes = 2e9;

using Arguments = std::vector<std::string>;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The values a numeric option accepts; stated in the help and checked after parsing.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  // The library checks this range (sim::validate and the like) with its own message and
  // unit, through with_option_names: the help states it, parsing does not check it twice.
  bool library = false;
  std::string words;  // the help's text instead of the interval ("within the vehicle's ...")

  static Range interval(double lo, double hi, bool lo_open, bool hi_open) {
    Range r;
    r.lo = lo;
    r.hi = hi;
    r.lo_open = lo_open;
    r.hi_open = hi_open;
    return r;
  }
  static Range positive() {
    return interval(0.0, std::numeric_limits<double>::infinity(), true, true);
  }
  static Range at_least(double lo) {
    return interval(lo, std::numeric_limits<double>::infinity(), false, false);
  }
  static Range closed(double lo, double hi) { return interval(lo, hi, false, false); }
  static Range left_open(double lo, double hi) { return interval(lo, hi, true, false); }
  static Range any() { return Range(); }  // every finite number
  // Checked by the library (see `library`).
  Range by_library() const {
    Range r = *this;
    r.library = true;
    return r;
  }
  // Stated in words and checked by the command (a range that depends on other options).
  static Range described(std::string text) {
    Range r;
    r.library = true;
    r.words = std::move(text);
    return r;
  }

  bool contains(double v) const;
  std::string text() const;  // "> 0", "[0, 180]", ">= 1", "(0, 10000]", "finite", or `words`
  // Throws UsageError naming `option`: "--rate: must be positive", "--max-tilt: must be in
  // [0, 180], got 200", "--trials: must be at least 1, got 0".
  void check(double v, const std::string& option) const;
};

class Command {
 public:
  // `name`: the subcommand ("sim"); `summary`: the help's paragraph; `positionals`: the usage
  // line's positional part ("WAYPOINTS", "(WAYPOINTS | --trajectory FILE)"), empty when the
  // command takes none (a positional is then refused: "unexpected argument 'x'").
  Command(std::string name, std::string summary, std::string positionals = "");

  // Options bound to variables. A value option's default is the variable's value at
  // declaration (shown by --help) unless it is ->required() or given ->default_str("words").
  CLI::Option* text(const std::string& name, std::string& value, const std::string& meta,
                    const std::string& help);
  CLI::Option* number(const std::string& name, double& value, const std::string& meta,
                      const std::string& help, Range range);
  CLI::Option* integer(const std::string& name, long& value, const std::string& meta,
                       const std::string& help, Range range);
  // A comma-separated list of finite numbers; `count` < 0 accepts any length >= 1.
  CLI::Option* numbers(const std::string& name, std::vector<double>& value, int count,
                       const std::string& meta, const std::string& help, Range range);
  CLI::Option* flag(const std::string& name, bool& value, const std::string& help);

  // Parses argv (the arguments after the subcommand). Returns false when --help / -h was asked
  // for (print_help() prints it); throws UsageError otherwise on any bad argument.
  bool parse(const Arguments& argv);
  bool has(const std::string& name) const;  // given on the command line
  const std::vector<std::string>& positionals() const { return positionals_; }

  std::string help() const;
  int print_help() const;  // prints help() to standard output; returns kExitDone

  CLI::App& app() { return *app_; }

 private:
  struct Conversion {
    CLI::Option* option;
    std::function<void(const std::string&)> convert;
  };
  CLI::Option* value_option(const std::string& name, const std::string& meta,
                            const std::string& help, const std::string& range,
                            std::function<void(const std::string&)> convert);
  void refuse_options_as_values(const Arguments& argv) const;
  void refuse_extras() const;
  [[noreturn]] void translate(const CLI::ParseError& e) const;

  std::string name_, summary_, positionals_usage_;
  std::unique_ptr<CLI::App> app_;
  std::vector<std::string> positionals_;
  std::deque<std::string> raw_;  // the text given for each value option (stable addresses)
  std::vector<Conversion> conversions_;
  std::map<const CLI::Option*, std::string> ranges_;  // the help's range text per option
};

// Parses a finite double from decimal text; the message names `what` on failure.
double parse_number(const std::string& text, const std::string& what);
// Parses a decimal integer; the message names `what` on failure.
long parse_integer(const std::string& text, const std::string& what);
// A comma-separated list of finite numbers ("--x item 2: ..." names the bad item).
std::vector<double> parse_numbers(const std::string& text, const std::string& what, int count);

// Runs `check` (a library validation); an InputError whose field is a key of `options` becomes
// a UsageError naming that option: "--physics-dt: must be in [1e-07, 1] s, got 1e-09".
void with_option_names(const std::map<std::string, std::string>& options,
                       const std::function<void()>& check);

// The largest input file a command reads (bytes).
inline constexpr double kMaxInputBytes = 256e6;

// Refuses, before any reading, an input that is not a regular file (a device such as
// /dev/zero, a folder) or is larger than kMaxInputBytes; `what` names the option or argument.
// "-" (standard input) passes.
void check_input(const std::string& path, const std::string& what);
// Standard input, at most kMaxInputBytes ("-" as an input file).
std::string read_stdin(const std::string& what);
// A waypoint file (io::read_waypoints), or YAML from standard input for "-".
io::WaypointFile read_waypoints_or_stdin(const std::string& path);
// Writes text to standard output ("-" as an output file); throws on a failed write.
void write_stdout(const std::string& text);

}  // namespace flatflight::cli

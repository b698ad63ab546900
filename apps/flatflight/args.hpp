#pragma once
// A small, strict command-line parser shared by the subcommands: "--name value",
// "--name=value", boolean "--flag", and positionals. Unknown options, missing values and
// malformed numbers are UsageErrors whose message names the option.
#include <functional>
#include <map>
#include <optional>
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

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;  // without the leading "--"
  bool takes_value = true;
  std::string help;  // "--name VALUE  what it does"
};

class Args {
 public:
  // Throws UsageError. "--help" / "-h" set help_requested() and stop parsing.
  Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs);

  bool help_requested() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::vector<std::string>& positionals() const { return positionals_; }

  std::string string(const std::string& name) const;  // required
  std::string string_or(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name) const;  // required, finite
  double number_or(const std::string& name, double fallback) const;
  long integer_or(const std::string& name, long fallback) const;
  // A comma-separated list of finite numbers; `count` < 0 accepts any length >= 1.
  std::vector<double> numbers(const std::string& name, int count = -1) const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

// Parses a finite double; the message names `what` on failure.
double parse_number(const std::string& text, const std::string& what);

// --name's number (or `fallback` when absent), refused outside [lo, hi] naming the option.
double in_range(const Args& args, const std::string& name, double lo, double hi, double fallback);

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

// "Usage: ..." text with one line per option.
std::string format_help(const std::string& usage, const std::string& summary,
                        const std::vector<OptionSpec>& specs);

}  // namespace flatflight::cli

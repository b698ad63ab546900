// The CLI's argument parser (apps/flatflight/args.cpp): one argument per line of the input.
// Bad arguments must be UsageErrors; numbers it returns must be finite and come from decimal
// text; a value never is an option ("--x"), except written --name=--x; after "--" everything
// is positional; in_range never returns a value outside its range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "args.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight;
  std::vector<std::string> argv;
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      argv.push_back(current);
      current.clear();
    } else {
      current += static_cast<char>(data[i]);
    }
  }
  argv.push_back(current);
  static const std::vector<cli::OptionSpec> specs = {
      {"vehicle", true, "--vehicle NAME"}, {"duration", true, "--duration S"},
      {"rate", true, "--rate HZ"},         {"rotor-speeds", true, "--rotor-speeds W,..."},
      {"pieces", true, "--pieces N"},      {"verbose", false, "--verbose"},
  };
  try {
    const cli::Args args(argv, specs);
    (void)cli::format_help("fuzz", "fuzz", specs);
    bool after_dash_dash = false;
    std::size_t trailing = 0;
    for (const auto& a : argv) {
      if (after_dash_dash) ++trailing;
      if (a == "--") after_dash_dash = true;
    }
    fuzz::require(args.positionals().size() >= trailing, "'--' did not end the options");
    for (const auto& s : specs) {
      try {
        const std::string value = args.string_or(s.name, "");
        bool inline_value = false;
        for (const auto& a : argv) {
          if (a == "--") break;
          inline_value = inline_value || a.rfind("--" + s.name + "=", 0) == 0;
        }
        fuzz::require(inline_value || value.rfind("--", 0) != 0, "an option taken as a value");
        const double number = args.number_or(s.name, 0.0);
        fuzz::require(std::isfinite(number), "non-finite number");
        fuzz::require(value.find_first_of("xX") == std::string::npos || !args.has(s.name),
                      "hexadecimal text read as a number");
      } catch (const cli::UsageError&) {
      }
      try {
        const double v = cli::in_range(args, s.name, -1.0, 1.0, 0.0);
        fuzz::require(v >= -1.0 && v <= 1.0, "in_range returned a value outside its range");
      } catch (const cli::UsageError&) {
      }
      try {
        (void)args.integer_or(s.name, 0);
      } catch (const cli::UsageError&) {
      }
      try {
        if (args.has(s.name)) {
          for (double v : args.numbers(s.name)) fuzz::require(std::isfinite(v), "non-finite item");
          (void)args.numbers(s.name, 3);
        }
      } catch (const cli::UsageError&) {
      }
    }
  } catch (const cli::UsageError&) {
  } catch (const std::exception& e) {
    fuzz::finding(std::string("unexpected exception (not UsageError): ") + e.what());
  }
  return 0;
}

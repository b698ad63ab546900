// The CLI's argument parser (apps/flatflight/args.cpp): one argument per line of the input.
// Bad arguments must be UsageErrors; numbers it returns must be finite.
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
    for (const auto& s : specs) {
      try {
        (void)args.string_or(s.name, "");
        fuzz::require(std::isfinite(args.number_or(s.name, 0.0)), "non-finite number");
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

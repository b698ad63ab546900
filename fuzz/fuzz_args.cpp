// The CLI's argument layer (apps/flatflight/args.cpp, on CLI11): one argument per line of the
// input. Bad arguments must be UsageErrors; numbers it returns must be finite, come from
// decimal text and lie in the option's range; a value never is an option ("--x"), except
// written --name=--x; after "--" everything is positional.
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
  std::string vehicle;
  double duration = 1.0, rate = 0.0;
  std::vector<double> speeds;
  long pieces = 0;
  bool verbose = false;
  try {
    cli::Command cmd("fuzz", "fuzz", "ARGS");
    cmd.text("vehicle", vehicle, "NAME", "vehicle");
    cmd.number("duration", duration, "S", "duration", cli::Range::positive());
    cmd.number("rate", rate, "HZ", "rate", cli::Range::closed(-1.0, 1.0));
    cmd.numbers("rotor-speeds", speeds, -1, "W,...", "speeds", cli::Range::at_least(0.0));
    cmd.integer("pieces", pieces, "N", "pieces", cli::Range::closed(1, 31));
    cmd.flag("verbose", verbose, "verbose");
    (void)cmd.help();
    if (!cmd.parse(argv)) return 0;  // --help
    bool after_dash_dash = false;
    std::size_t trailing = 0;
    for (const auto& a : argv) {
      if (after_dash_dash) ++trailing;
      if (a == "--") after_dash_dash = true;
    }
    fuzz::require(cmd.positionals().size() >= trailing, "'--' did not end the options");
    if (cmd.has("vehicle")) {
      bool inline_value = false;
      for (const auto& a : argv) {
        if (a == "--") break;
        inline_value = inline_value || a.rfind("--vehicle=", 0) == 0;
      }
      fuzz::require(inline_value || vehicle.rfind("--", 0) != 0, "an option taken as a value");
    }
    fuzz::require(std::isfinite(duration) && duration > 0.0, "--duration outside its range");
    fuzz::require(std::isfinite(rate) && rate >= -1.0 && rate <= 1.0, "--rate outside its range");
    fuzz::require(!cmd.has("pieces") || (pieces >= 1 && pieces <= 31),
                  "--pieces outside its range");
    for (double v : speeds) fuzz::require(std::isfinite(v) && v >= 0.0, "a bad list item");
    for (const auto& a : argv) {
      if (a == "--") break;
      const bool number_option = a.rfind("--duration", 0) == 0 || a.rfind("--rate", 0) == 0;
      fuzz::require(!number_option || a.find_first_of("xX") == std::string::npos,
                    "hexadecimal text read as a number");
    }
  } catch (const cli::UsageError&) {
  } catch (const std::exception& e) {
    fuzz::finding(std::string("unexpected exception (not UsageError): ") + e.what());
  }
  return 0;
}

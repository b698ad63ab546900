// flatflight: plan, check and fly aggressive quadrotor trajectories.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"

namespace {

struct Subcommand {
  const char* name;
  int (*run)(const flatflight::cli::Arguments&);
  const char* summary;
};

constexpr Subcommand kSubcommands[] = {
    {"fly", flatflight::cli::cmd_fly, "plan, check and fly a trajectory through waypoints"},
    {"sim", flatflight::cli::cmd_sim, "simulate a vehicle (open loop, or a scenario)"},
    {"flat", flatflight::cli::cmd_flat, "sample a trajectory through the flatness map"},
    {"plan", flatflight::cli::cmd_plan, "plan a minimum-snap trajectory through waypoints"},
    {"basin", flatflight::cli::cmd_basin, "estimate a controller's basin of attraction"},
    {"report", flatflight::cli::cmd_report, "rebuild report.html (and --figures) from a run's outputs"},
};

void print_help() {
  std::printf("Usage: flatflight COMMAND [OPTIONS]\n\nCommands:\n");
  for (const auto& c : kSubcommands) std::printf("  %-8s %s\n", c.name, c.summary);
  std::printf("\nRun 'flatflight COMMAND --help' for a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_help();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help();
    return 0;
  }
  const flatflight::cli::Arguments args(argv + 2, argv + argc);
  for (const auto& c : kSubcommands) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const flatflight::cli::UsageError& e) {
      std::fprintf(stderr, "flatflight %s: error: %s\n", c.name, e.what());
      return 2;
    } catch (const flatflight::InputError& e) {
      std::fprintf(stderr, "flatflight %s: error: %s\n", c.name, e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "flatflight %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "flatflight: error: unknown command '%s' (see flatflight --help)\n",
               name.c_str());
  return 2;
}

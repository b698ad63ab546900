#pragma once
// The subcommands of the flatflight tool; each lives in its own cmd_<name>.cpp and returns
// the process exit code (0 ok, 1 bad input or failed run, 2 usage error).
#include "args.hpp"  // Arguments

namespace flatflight::cli {

int cmd_sim(const Arguments& args);     // open-loop and scenario simulation
int cmd_flat(const Arguments& args);    // sample a trajectory through the flatness map
int cmd_plan(const Arguments& args);    // minimum-snap planning through waypoints
int cmd_basin(const Arguments& args);   // Monte Carlo basin of attraction
int cmd_fly(const Arguments& args);     // plan, check and fly a trajectory (the main job)
int cmd_report(const Arguments& args);  // report.html from a run's outputs
int cmd_run(const Arguments& args);     // fly a scenario file and check its criteria

}  // namespace flatflight::cli

// flatflight sim: open-loop simulation with rotor speeds held, for checking the physics
// against other simulators.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"
#include "progress.hpp"

namespace flatflight::cli {
namespace {

Eigen::Vector3d vector3(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

}  // namespace

int cmd_sim(const Arguments& argv) {
  std::string vehicle_name, out;
  std::vector<double> speeds, initial_velocity{0.0, 0.0, 0.0}, initial_omega{0.0, 0.0, 0.0};
  double duration = 0.0, rate = 100.0, physics_dt = 1e-4;
  Command cmd("sim",
              "Open loop: the vehicle starts level at the origin with its rotors already "
              "spinning at the given speeds, held there.");
  cmd.text("vehicle", vehicle_name, "PRESET", "crazyflie, hummingbird, plus or pico")->required();
  cmd.numbers("rotor-speeds", speeds, -1, "W1,...,WN", "rad/s, one per rotor, held for the run",
              Range::described("each within the vehicle's rotor speed range"))
      ->required();
  cmd.numbers("initial-velocity", initial_velocity, 3, "VX,VY,VZ", "m/s, world frame",
              Range::any());
  cmd.numbers("initial-omega", initial_omega, 3, "WX,WY,WZ", "rad/s, body frame", Range::any());
  cmd.number("duration", duration, "S", "seconds to simulate", Range::positive())->required();
  cmd.number("rate", rate, "HZ", "log rate", Range::positive());
  cmd.number("physics-dt", physics_dt, "S", "RK4 step",
             Range::described("(0, duration], dividing the duration"));
  cmd.text("out", out, "LOG.csv", "where to write the log (atomically), - for standard output")
      ->required();
  bool quiet = false;
  cmd.flag("quiet", quiet, "no progress bar (drawn on a terminal for runs over a second)");
  if (!cmd.parse(argv)) return cmd.print_help();
  const model::Vehicle vehicle = model::preset(vehicle_name);
  if (static_cast<int>(speeds.size()) != vehicle.rotor_count()) {
    throw UsageError("--rotor-speeds: the " + vehicle.name() + " has " +
                     std::to_string(vehicle.rotor_count()) + " rotors, got " +
                     std::to_string(speeds.size()) + " speeds");
  }
  model::RotorVector w(vehicle.rotor_count());
  for (int i = 0; i < vehicle.rotor_count(); ++i) {
    const model::Rotor& r = vehicle.rotor(i);
    const double v = speeds[static_cast<std::size_t>(i)];
    if (v < r.min_speed || v > r.max_speed) {
      throw UsageError("--rotor-speeds item " + std::to_string(i + 1) + ": " + format_number(v) +
                       " rad/s is outside the " + vehicle.name() + "'s range [" +
                       format_number(r.min_speed) + ", " + format_number(r.max_speed) + "]");
    }
    w[i] = v;
  }
  if (!(physics_dt > 0.0) || physics_dt > duration) {
    throw UsageError("--physics-dt: must be positive and at most the duration");
  }
  // The simulator takes whole steps: a duration that is not a whole number of them would
  // stop early and say it ran the duration.
  const double steps = duration / physics_dt;
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    throw UsageError("--physics-dt: " + format_number(physics_dt) +
                     " s does not divide --duration " + format_number(duration) +
                     " s (the run would stop at " + format_number(std::floor(steps) * physics_dt) +
                     " s)");
  }
  // Bounded so that a typo cannot ask for more memory than the machine has.
  if (duration / physics_dt > 1e9) {
    throw UsageError("--duration: " + format_number(duration) + " s at a physics step of " +
                     format_number(physics_dt) + " s is more than 1e9 steps");
  }
  if (duration * rate > 1e7) {
    throw UsageError("--duration: " + format_number(duration) + " s at --rate " +
                     format_number(rate) + " Hz is more than 1e7 log samples");
  }

  model::State initial;
  initial.velocity = vector3(initial_velocity);
  initial.omega_B = vector3(initial_omega);
  initial.rotor_speeds = w;
  const std::vector<sim::Agent> agents{sim::open_loop_agent(vehicle, initial, w, 1.0 / physics_dt)};
  sim::Options options;
  options.duration = duration;
  options.physics_dt = physics_dt;
  options.log_rate = rate;
  std::optional<ProgressBar> bar;
  if (!quiet) {
    bar.emplace("flatflight sim: simulating");
    options.progress = bar->callback();
  }
  const sim::Result result = sim::simulate(agents, options);
  bar.reset();
  if (out == "-") {
    write_stdout(io::log_to_csv(result.logs[0]));
  } else {
    io::write_log_csv(out, result.logs[0]);
  }
  // With --out - the log is standard output; the summary goes to standard error.
  FILE* summary = out == "-" ? stderr : stdout;

  const model::State& s = result.final_states[0];
  // Tilt: the angle of b3 from e3 (a yaw alone leaves it level).
  const double tilt = std::acos(std::clamp(s.R_WB(2, 2), -1.0, 1.0));
  std::fprintf(summary, "flatflight sim: %s open loop, %.4g s, physics step %.3g s\n",
               vehicle.name().c_str(), duration, physics_dt);
  std::fprintf(summary, "  final position  [%.6g, %.6g, %.6g] m\n", s.position.x(), s.position.y(),
               s.position.z());
  std::fprintf(summary, "  final velocity  [%.6g, %.6g, %.6g] m/s\n", s.velocity.x(),
               s.velocity.y(), s.velocity.z());
  std::fprintf(summary,
               "  final tilt      %.6g rad from level, body rates [%.6g, %.6g, %.6g] rad/s\n", tilt,
               s.omega_B.x(), s.omega_B.y(), s.omega_B.z());
  std::fprintf(summary, "  log: %s (%zu samples)\n", out.c_str(), result.logs[0].samples.size());
  if (result.diverged) {
    std::fprintf(stderr, "flatflight sim: error: %s (log kept up to then)\n",
                 result.message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace flatflight::cli

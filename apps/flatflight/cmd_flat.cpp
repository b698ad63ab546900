// flatflight flat: sample a trajectory through the flatness map into a CSV of the full state
// and inputs, and report its feasibility against the vehicle's limits.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/model/presets.hpp"
#include "progress.hpp"

namespace flatflight::cli {
namespace {

constexpr const char* kHeader =
    "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz,yaw,yaw_rate,yaw_acc,qw,qx,qy,qz,wx,wy,wz,"
    "dwx,dwy,dwz,thrust,thrust_rate,thrust_acc,mx,my,mz";

void append(std::string& line, double v) {
  line += ',';
  line += io::format_double(v);
}
void append(std::string& line, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) append(line, v[i]);
}

}  // namespace

int cmd_flat(const Arguments& argv) {
  std::string trajectory_file, reference_name, vehicle_name, out;
  double rate = 0.0, duration = 0.0;
  Command cmd("flat",
              "Samples a trajectory through the differential-flatness map: one CSV row per "
              "sample with the flat outputs, attitude quaternion (w,x,y,z), body rates and their "
              "derivative, thrust and its derivatives, moments and rotor forces f1..fN.",
              "(--trajectory FILE | --reference NAME)");
  cmd.text("trajectory", trajectory_file, "FILE",
           "a JSON or Crazyflie CSV trajectory (x, y, z[, yaw])")
      ->default_str("none: give one of --trajectory, --reference");
  cmd.text("reference", reference_name, "NAME", "built-in: figure8, circle or lissajous")
      ->default_str("none: give one of --trajectory, --reference");
  cmd.text("vehicle", vehicle_name, "PRESET", "crazyflie, hummingbird, plus or pico")->required();
  cmd.number("rate", rate, "HZ", "samples per second", Range::positive())->required();
  cmd.number("duration", duration, "S", "seconds to sample",
             Range::described("> 0, at most the trajectory's duration"))
      ->default_str("the whole trajectory");
  cmd.text("out", out, "FILE.csv", "where to write the samples (atomically), - for standard output")
      ->required();
  bool quiet = false;
  cmd.flag("quiet", quiet, "no progress bar (drawn on a terminal for runs over a second)");
  if (!cmd.parse(argv)) return cmd.print_help();
  if (!cmd.positionals().empty()) {
    throw UsageError("unexpected argument " + quote_token(cmd.positionals().front()));
  }
  if (cmd.has("trajectory") == cmd.has("reference")) {
    throw UsageError("give exactly one of --trajectory FILE and --reference NAME");
  }
  const model::Vehicle vehicle = model::preset(vehicle_name);

  std::optional<trajectory::PiecewisePolynomial> polynomial;
  std::optional<flatness::SinusoidalReference> reference;
  double available = 0.0;
  if (cmd.has("trajectory")) {
    check_input(trajectory_file, "--trajectory");
    polynomial = io::read_trajectory(trajectory_file);
    if (polynomial->dimension() != 3 && polynomial->dimension() != 4) {
      throw InputError("trajectory",
                       "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                           std::to_string(polynomial->dimension()),
                       trajectory_file);
    }
    available = polynomial->total_duration();
  } else {
    reference = flatness::builtin_reference(reference_name);
    available = reference->period;
  }
  if (!cmd.has("duration")) {
    duration = available;
  } else {
    if (!(duration > 0.0)) throw UsageError("--duration: must be positive");
    if (polynomial && duration > available * (1.0 + 1e-12)) {
      throw UsageError("--duration: " + io::format_double(duration) +
                       " s is longer than the trajectory (" + io::format_double(available) + " s)");
    }
  }
  const double steps = std::floor(duration * rate * (1.0 + 1e-12));
  if (steps > 1e8) throw UsageError("--rate: more than 1e8 samples requested");
  // The CSV is built in memory before its atomic write: at most 25 bytes a number.
  const double columns = 39.0 + vehicle.rotor_count();
  const double bytes = (steps + 1.0) * columns * 25.0;
  if (bytes > kMaxOutputBytes) {
    throw UsageError("--rate: " + format_number(rate) + " Hz over " + format_number(duration) +
                     " s is " + format_number(steps + 1.0, 3) + " samples, about " +
                     format_number(bytes, 2) + " bytes of CSV, beyond the cap of " +
                     format_number(kMaxOutputBytes, 2) + " bytes (lower --rate or --duration)");
  }
  const long count = static_cast<long>(steps) + 1;

  std::string csv = kHeader;
  for (int i = 0; i < vehicle.rotor_count(); ++i) csv += ",f" + std::to_string(i + 1);
  csv += '\n';
  flatness::FlatState s;
  double max_force = 0.0, min_force = 1e300;
  std::optional<ProgressBar> bar;
  if (!quiet) bar.emplace("flatflight flat: sampling");
  for (long k = 0; k < count; ++k) {
    if (bar && k % 1024 == 0) bar->update(k, count);
    const double t = static_cast<double>(k) / rate;
    const flatness::FlatOutput f =
        polynomial ? flatness::sample_flat_output(*polynomial, t) : reference->at(t);
    // A non-finite flat output is no singularity of the map (flat_state would call it free
    // fall): the trajectory's coefficients overflow there, as fly reports.
    if (!(f.position.allFinite() && f.velocity.allFinite() && f.acceleration.allFinite() &&
          f.jerk.allFinite() && f.snap.allFinite() && std::isfinite(f.yaw))) {
      throw InputError("trajectory",
                       "its coefficients overflow: the position or a derivative up to snap is "
                       "not finite at t = " +
                           format_number(t) + " s");
    }
    const flatness::Singularity kind = flatness::flat_state(f, vehicle, s);
    if (kind != flatness::Singularity::kNone) throw flatness::SingularityError(kind, t);
    std::string line = io::format_double(t);
    append(line, f.position);
    append(line, f.velocity);
    append(line, f.acceleration);
    append(line, f.jerk);
    append(line, f.snap);
    append(line, f.yaw);
    append(line, f.yaw_rate);
    append(line, f.yaw_acceleration);
    for (int i = 0; i < 4; ++i) append(line, s.quaternion_wxyz[i]);
    append(line, s.omega_B);
    append(line, s.omega_dot_B);
    append(line, s.thrust);
    append(line, s.thrust_rate);
    append(line, s.thrust_acceleration);
    append(line, s.moment_B);
    for (int i = 0; i < vehicle.rotor_count(); ++i) append(line, s.rotor_forces[i]);
    csv += line;
    csv += '\n';
    max_force = std::max(max_force, s.rotor_forces.maxCoeff());
    min_force = std::min(min_force, s.rotor_forces.minCoeff());
  }
  bar.reset();
  if (out == "-") {
    write_stdout(csv);
  } else {
    io::write_file_atomically(out, csv);
  }

  const flatness::FeasibilityReport report =
      polynomial ? flatness::check_feasibility(*polynomial, vehicle)
                 : flatness::check_feasibility([&](double t) { return reference->at(t); }, duration,
                                               reference->bounds(), vehicle);
  // With --out - the samples are standard output; the summary goes to standard error.
  FILE* summary = out == "-" ? stderr : stdout;
  std::fprintf(summary, "wrote %ld samples over %s s to %s\n", count,
               io::format_double(duration).c_str(), out.c_str());
  std::fprintf(summary, "rotor forces sampled: %.6g .. %.6g N (limits %.6g .. %.6g N)\n", min_force,
               max_force, vehicle.force_min().minCoeff(), vehicle.force_max().maxCoeff());
  std::fprintf(summary, "feasibility on [0, %s] s for the %s: %s\n",
               io::format_double(polynomial ? available : duration).c_str(), vehicle.name().c_str(),
               report.describe().c_str());
  // The samples are written either way; exit 3 says the vehicle cannot fly them.
  return report.feasible ? kExitDone : kExitBeyondLimits;
}

}  // namespace flatflight::cli

#include "report_hooks.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "flatflight/control/basin.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/trajectory/refit.hpp"

namespace flatflight::cli {

namespace fs = std::filesystem;

int write_run_report(const std::string& command, const fs::path& dir,
                     const io::ReportOptions& options, const std::optional<fs::path>& output) {
  if (!io::report_bundle_available()) {
    std::fprintf(stderr, "flatflight %s: note: no report.html: %s\n", command.c_str(),
                 io::report_bundle_missing_message());
    return 0;
  }
  try {
    const fs::path path = io::write_report(dir, options, output);
    std::printf("report: %s\n", path.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flatflight %s: error: report: %s\n", command.c_str(), e.what());
    return 1;
  }
}

int add_run_report(const std::string& command, io::OutputSet& outputs,
                   const io::ReportOptions& options) {
  if (!io::report_bundle_available()) {
    std::fprintf(stderr, "flatflight %s: note: no report.html: %s\n", command.c_str(),
                 io::report_bundle_missing_message());
    return 0;
  }
  try {
    outputs.add("report.html", io::report_html(io::report_data_json(outputs.staged_folder(), options)));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flatflight %s: error: report: %s\n", command.c_str(), e.what());
    return 1;
  }
}

std::optional<fs::path> world_beside(const fs::path& waypoints) {
  fs::path world = waypoints;
  world.replace_extension(".world.json");
  if (!fs::is_regular_file(world)) return std::nullopt;
  return world;
}

bool copy_world_beside(const fs::path& waypoints, const fs::path& dir) {
  const auto world = world_beside(waypoints);
  if (!world) return false;
  io::write_file_atomically(dir / "world.json", io::read_file(*world));
  return true;
}

io::ReportTable flat_samples(const trajectory::PiecewisePolynomial& trajectory,
                             const model::Vehicle& vehicle, long count) {
  io::ReportTable table;
  table.source = "flatness map";
  table.names = {"t",  "x",  "y",  "z",   "vx", "vy", "vz", "ax", "ay", "az", "jx", "jy",    "jz",
                 "sx", "sy", "sz", "yaw", "qw", "qx", "qy", "qz", "wx", "wy", "wz", "thrust"};
  for (int i = 0; i < vehicle.rotor_count(); ++i)
    table.names.push_back("f" + std::to_string(i + 1));
  table.columns.assign(table.names.size(), {});
  const double T = trajectory.total_duration();
  count = std::max(count, 2L);
  flatness::FlatState s;
  for (long k = 0; k < count; ++k) {
    const double t = T * static_cast<double>(k) / static_cast<double>(count - 1);
    const flatness::FlatOutput f = flatness::sample_flat_output(trajectory, t);
    if (flatness::flat_state(f, vehicle, s) != flatness::Singularity::kNone) continue;
    std::size_t c = 0;
    const auto put = [&](double v) { table.columns[c++].push_back(v); };
    const auto put3 = [&](const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); };
    put(t);
    put3(f.position), put3(f.velocity), put3(f.acceleration), put3(f.jerk), put3(f.snap);
    put(f.yaw);
    for (int i = 0; i < 4; ++i) put(s.quaternion_wxyz[i]);
    put3(s.omega_B);
    put(s.thrust);
    for (int i = 0; i < vehicle.rotor_count(); ++i) put(s.rotor_forces[i]);
  }
  return table;
}

io::ReportOptions plan_report_options(const trajectory::PiecewisePolynomial& trajectory,
                                      const model::Vehicle& vehicle, const std::string& source,
                                      const std::string& trajectory_file) {
  const flatness::FeasibilityReport feasibility = flatness::check_feasibility(trajectory, vehicle);
  const double T = trajectory.total_duration();
  nlohmann::json summary = {
      {"kind", "plan"},
      {"vehicle", vehicle.name()},
      {"trajectory", trajectory_file},
      {"pieces", trajectory.piece_count()},
      {"duration_s", T},
      {"max_speed_mps", trajectory::max_norm(trajectory, 1, 0, 3, 1e-9).value},
      {"max_acceleration_mps2", trajectory::max_norm(trajectory, 2, 0, 3, 1e-9).value},
      {"feasible", feasibility.feasible},
      {"feasibility", feasibility.describe()},
  };
  if (!source.empty()) summary["source"] = source;
  io::ReportOptions options;
  options.kind = io::ReportKind::kPlan;
  options.summary_json = summary.dump();
  // 200 samples per second, within [1000, 20000]: smooth curves, bounded work.
  const long count = std::clamp(static_cast<long>(std::ceil(T * 200.0)), 1000L, 20000L);
  options.flat_samples = flat_samples(trajectory, vehicle, count);
  return options;
}

nlohmann::json basin_guarantee_boundary(const model::Vehicle& vehicle,
                                        const control::GeometricGains& gains) {
  nlohmann::json angle = nlohmann::json::array(), tracking = nlohmann::json::array(),
                 attitude = nlohmann::json::array();
  constexpr int kSteps = 180;
  for (int i = 0; i <= kSteps; ++i) {
    const double a = M_PI * i / kSteps;
    const control::BasinMargins m = control::basin_margins(
        math::exp_so3(Eigen::Vector3d(a, 0.0, 0.0)), Eigen::Matrix3d::Identity(),
        Eigen::Vector3d::Zero(), vehicle.inertia(), gains);
    angle.push_back(a);
    tracking.push_back(m.psi < 1.0 ? std::sqrt(std::max(0.0, m.tracking_rate_bound)) : 0.0);
    attitude.push_back(m.psi < 2.0 ? std::sqrt(std::max(0.0, m.attitude_rate_bound)) : 0.0);
  }
  return {{"angle", angle}, {"tracking_omega", tracking}, {"attitude_omega", attitude}};
}

int write_figures(const std::string& command, const fs::path& report, const fs::path& out_dir) {
  const std::string_view script = io::report_figures_script();
  if (script.empty()) {
    std::fprintf(stderr, "flatflight %s: error: --figures: %s\n", command.c_str(),
                 io::report_bundle_missing_message());
    return 1;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "flatflight %s: error: --figures: cannot create %s: %s\n", command.c_str(),
                 out_dir.string().c_str(), ec.message().c_str());
    return 1;
  }
  const char* env = std::getenv("FLATFLIGHT_PYTHON");
  const std::string python = env && *env                      ? env
                             : fs::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                              : "python3";
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  // The script comes on standard input (python3 reads all of it before running it).
  const std::string cmd =
      quote(python) + " - " + quote(report.string()) + " " + quote(out_dir.string());
  std::fflush(stdout);  // our lines before the script's
  FILE* pipe = popen(cmd.c_str(), "w");
  if (!pipe) {
    std::fprintf(stderr, "flatflight %s: error: --figures: cannot run %s\n", command.c_str(),
                 python.c_str());
    return 1;
  }
  // A python that exits early must not take this process down with SIGPIPE.
  const auto previous = std::signal(SIGPIPE, SIG_IGN);
  const bool written = std::fwrite(script.data(), 1, script.size(), pipe) == script.size();
  const int status = pclose(pipe);
  std::signal(SIGPIPE, previous);
  if (!written || status != 0) {
    std::fprintf(stderr, "flatflight %s: error: --figures: %s failed (exit status %d; see above)\n",
                 command.c_str(), python.c_str(), WIFEXITED(status) ? WEXITSTATUS(status) : status);
    return 1;
  }
  return 0;
}

}  // namespace flatflight::cli

// flatflight basin: Monte Carlo estimate of a controller's basin of attraction about hover.
// The geometric controller flies on the batched simulator; `mpirun -n K flatflight basin ...`
// splits the trials across K ranks and writes the same files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/csv_table.hpp"
#include "flatflight/io/json_output.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/batch_shard.hpp"
#include "flatflight/sim/monte_carlo.hpp"
#include "progress.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {

namespace {
nlohmann::json bins_json(const std::vector<sim::BinnedFraction>& bins) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& b : bins) {
    a.push_back({{"lower", b.lower},
                 {"upper", b.upper},
                 {"trials", b.trials},
                 {"converged", b.converged},
                 {"fraction", b.fraction()}});
  }
  return a;
}

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
}  // namespace

int cmd_basin(const Arguments& argv) {
  sim::MonteCarloOptions o;
  std::string vehicle_name, controller_name, out;
  long trial_count = o.trials, seed = static_cast<long>(o.seed), threads = o.threads;
  double scale = 1.0;
  bool similar_run = false, ideal_rotors = false, quiet = false;
  Command cmd("basin",
              "Monte Carlo basin of attraction about hover. Under mpirun -n K (built with MPI) "
              "the trials are split across K processes; the files are the same.");
  cmd.text("vehicle", vehicle_name, "PRESET", "crazyflie, hummingbird, plus or pico")->required();
  cmd.text("controller", controller_name, "NAME", "geometric or hover")->required();
  cmd.integer("trials", trial_count, "N", "number of trials", Range::closed(1, 1e7).by_library());
  cmd.integer("seed", seed, "S", "random seed", Range::at_least(0).by_library());
  cmd.text("out", out, "DIR", "writes DIR/trials.csv, DIR/summary.json, DIR/report.html")
      ->required();
  // Beyond the simulator's divergence bound every trial would stop at t = 0.
  cmd.number("max-rate", o.max_body_rate, "W", "|omega(0)| ~ U[0, W] rad/s",
             Range::closed(0.0, o.max_body_rate_bound));
  cmd.number("duration", o.duration, "T", "seconds of flight per trial",
             Range::left_open(0.0, 1e4).by_library());
  cmd.integer("threads", threads, "K", "worker threads, 0: all cores", Range::closed(0, 1024));
  cmd.number("scale", scale, "S",
             "Froude-scale the vehicle (model::scale_geometrically) and the gains (K_p, K_R / S; "
             "K_v, K_w / sqrt(S)) by the length factor S",
             Range::closed(1e-3, 1e3));
  cmd.flag("similar-run", similar_run,
           "with --scale: scale the run too (duration, window x sqrt(S); position tolerance x S, "
           "speed x sqrt(S), body rate / sqrt(S))");
  cmd.flag("ideal-rotors", ideal_rotors,
           "no rotor limits (0 to 1e4 rad/s) and no motor lag: the dynamics the basin theorem "
           "assumes");
  cmd.flag("quiet", quiet, "no progress bar (drawn on a terminal for runs over a second)");
  if (!cmd.parse(argv)) return cmd.print_help();
  const std::filesystem::path out_dir = out;
  if (controller_name != "geometric" && controller_name != "hover") {
    throw InputError("controller", "must be 'geometric' or 'hover', got '" + controller_name + "'");
  }
  o.trials = trial_count;
  if (seed < 0) throw InputError("seed", "must be >= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  o.threads = static_cast<int>(threads);
  if (o.trials > 10'000'000) throw UsageError("--trials: at most 10000000");
  model::VehicleParams params =
      model::scale_geometrically(model::preset_params(vehicle_name), scale);
  if (ideal_rotors) {
    for (model::Rotor& r : params.rotors) {
      r.min_speed = 0.0;
      r.max_speed = 1e4;
      r.motor_time_constant = 0.0;
    }
  }
  const model::Vehicle vehicle(params);
  if (similar_run) {
    const double time = std::sqrt(scale);
    if (!cmd.has("duration")) o.duration *= time;
    o.criterion.window *= time;
    o.criterion.position *= scale;
    o.criterion.speed *= time;
    o.criterion.body_rate /= time;
  }
  with_option_names({{"trials", "--trials"},
                     {"max_body_rate", "--max-rate"},
                     {"duration", "--duration"},
                     {"threads", "--threads"}},
                    [&] { sim::validate(o); });
  // Refuses an output folder that cannot be replaced as a whole before the trials run.
  io::OutputSet outputs(out_dir, {"trials.csv", "summary.json", "report.html"},
                        {.inputs = {}, .field = "--out"});

  // Froude scaling keeps the closed loop dynamically similar: rates x S^(-1/2).
  control::GeometricGains gains;
  gains.position /= scale;
  gains.attitude /= scale;
  gains.velocity /= std::sqrt(scale);
  gains.rate /= std::sqrt(scale);
  control::HoverGains hover_gains;
  hover_gains.position /= scale;
  hover_gains.angle /= scale;
  hover_gains.velocity /= std::sqrt(scale);
  hover_gains.rate /= std::sqrt(scale);
  const control::GeometricController geo(vehicle, gains);
  const control::HoverController hov(vehicle, hover_gains);
  // Under mpirun each rank flies its share of the trials; rank 0 gathers and writes. The
  // geometric controller flies on the batched simulator.
  sim::ShardSession shard;
  const auto [first, last] = shard.share(o.trials);
  std::vector<sim::TrialInitial> initial;
  initial.reserve(static_cast<std::size_t>(last - first));
  for (long i = first; i < last; ++i) initial.push_back(sim::sample_initial_condition(o, i));
  // In chunks, for the progress bar: each trial's outcome depends on its initial condition
  // alone (as the MPI shards rely on), so the chunks give the outcomes of one call.
  std::vector<sim::TrialOutcome> flown;
  flown.reserve(initial.size());
  {
    std::optional<ProgressBar> bar;
    if (!quiet && shard.rank() == 0) bar.emplace("flatflight basin: trials");
    const std::size_t chunk = std::max<std::size_t>(256, initial.size() / 100 + 1);
    for (std::size_t begin = 0; begin < initial.size(); begin += chunk) {
      const std::vector<sim::TrialInitial> part(
          initial.begin() + static_cast<long>(begin),
          initial.begin() + static_cast<long>(std::min(initial.size(), begin + chunk)));
      const auto outcomes = controller_name == "geometric"
                                ? sim::run_trials(vehicle, geo, part, gains, o)
                                : sim::run_trials(vehicle, hov, part, gains, o);
      flown.insert(flown.end(), outcomes.begin(), outcomes.end());
      if (bar) bar->update(static_cast<long>(flown.size()), static_cast<long>(initial.size()));
    }
  }
  const auto outcomes = shard.gather(flown, o.trials);
  if (shard.rank() != 0) return 0;
  const sim::BasinCounts n = sim::count(outcomes);

  io::CsvTable trials({"angle", "omega_norm", "guaranteed", "converged", "attitude_guaranteed",
                       "energy_guaranteed", "psi", "tracking_rate_margin", "diverged",
                       "final_attitude_error", "final_position_error"});
  const auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  outputs.add_formatted("trials.csv", [&] {
    for (const auto& t : outcomes) {
      trials.add_row({t.angle, t.omega_norm, flag(t.margins.tracking_guaranteed), flag(t.converged),
                      flag(t.margins.attitude_guaranteed),
                      flag(t.margins.tracking_energy_margin > 0.0), t.margins.psi,
                      t.margins.tracking_rate_margin, flag(t.diverged), t.final_attitude_error,
                      t.final_position_error});
    }
    return trials.text();
  });
  const control::BasinMargins m0 =
      control::basin_margins(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                             Eigen::Vector3d::Zero(), vehicle.inertia(), gains);
  nlohmann::json j;
  j["vehicle"] = vehicle_name;
  j["scale"] = scale;
  j["tip_to_tip"] = vehicle.params().tip_to_tip;
  j["ideal_rotors"] = ideal_rotors;
  j["controller"] = controller_name;
  j["seed"] = o.seed;
  j["trials"] = n.trials;
  j["converged"] = n.converged;
  j["diverged"] = n.diverged;
  j["converged_fraction"] = static_cast<double>(n.converged) / static_cast<double>(n.trials);
  j["guaranteed"] = n.tracking_guaranteed;
  j["counterexamples"] = n.tracking_counterexamples;
  j["attitude_guaranteed"] = n.attitude_guaranteed;
  j["attitude_counterexamples"] = n.attitude_counterexamples;
  j["energy_guaranteed"] = n.energy_tracking_guaranteed;
  j["energy_counterexamples"] = n.energy_tracking_counterexamples;
  j["smallest_failed_angle"] = n.smallest_failed_angle;
  j["lambda_min_J"] = control::smallest_eigenvalue(vehicle.inertia());
  j["inequality_lambda_min"] = m0.lambda_min;
  j["inequality_k_R"] = m0.k_R;
  j["gains"] = {{"position", vec_json(gains.position)},
                {"velocity", vec_json(gains.velocity)},
                {"attitude", vec_json(gains.attitude)},
                {"rate", vec_json(gains.rate)},
                {"attitude_scaling", "inertia_scaled"}};
  if (controller_name == "hover") {
    j["hover_gains"] = {{"position", vec_json(hover_gains.position)},
                        {"velocity", vec_json(hover_gains.velocity)},
                        {"angle", vec_json(hover_gains.angle)},
                        {"rate", vec_json(hover_gains.rate)}};
  }
  j["options"] = {{"max_body_rate", o.max_body_rate},
                  {"duration", o.duration},
                  {"control_rate", o.control_rate},
                  {"physics_dt", o.physics_dt}};
  j["criterion"] = {{"attitude", o.criterion.attitude},
                    {"body_rate", o.criterion.body_rate},
                    {"speed", o.criterion.speed},
                    {"position", o.criterion.position},
                    {"window", o.criterion.window}};
  j["omega_50"] = sim::rate_at_fraction(outcomes, 20, o.max_body_rate, 0.5);
  j["fraction_by_angle"] = bins_json(sim::fraction_by_angle(outcomes, 18));
  j["fraction_by_omega"] = bins_json(sim::fraction_by_rate(outcomes, 10, o.max_body_rate));
  j["guarantee_boundary"] = basin_guarantee_boundary(vehicle, gains);

  outputs.add_formatted("summary.json", [&] { return io::json_text(j); });
  const int report = add_run_report("basin", outputs);
  outputs.commit();
  std::printf("%ld trials, %ld converged (%.1f%%), %ld guaranteed, %ld counter-examples\n",
              n.trials, n.converged,
              100.0 * static_cast<double>(n.converged) / static_cast<double>(n.trials),
              n.tracking_guaranteed, n.tracking_counterexamples);
  if (report == 0 && io::report_bundle_available()) {
    std::printf("report: %s\n", outputs.path("report.html").string().c_str());
  }
  return report;
}

}  // namespace flatflight::cli

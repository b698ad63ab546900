// flatflight basin: Monte Carlo estimate of a controller's basin of attraction about hover.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/csv_table.hpp"
#include "flatflight/io/json_output.hpp"
#include "flatflight/io/output_set.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/monte_carlo.hpp"
#include "report_hooks.hpp"

namespace flatflight::cli {

namespace {
const std::vector<OptionSpec> kSpecs = {
    {"vehicle", true, "--vehicle PRESET        crazyflie, hummingbird, plus or pico"},
    {"controller", true, "--controller NAME      geometric or hover"},
    {"trials", true, "--trials N             number of trials (default 1000)"},
    {"seed", true, "--seed S               random seed (default 1)"},
    {"out", true, "--out DIR              writes DIR/trials.csv and DIR/summary.json"},
    {"max-rate", true, "--max-rate W           |omega(0)| ~ U[0, W] rad/s (default 20)"},
    {"duration", true, "--duration T           seconds of flight per trial (default 5)"},
    {"threads", true, "--threads K            worker threads (default: all cores)"},
    {"scale", true,
     "--scale S              Froude-scale the vehicle (model::scale_geometrically) and the "
     "gains (K_p, K_R / S; K_v, K_w / sqrt(S)) by the length factor S (default 1)"},
    {"similar-run", false,
     "--similar-run          with --scale: scale the run too (duration, window x sqrt(S); "
     "position tolerance x S, speed x sqrt(S), body rate / sqrt(S))"},
    {"ideal-rotors", false,
     "--ideal-rotors         no rotor limits (0 to 1e4 rad/s) and no motor lag: the "
     "dynamics the basin theorem assumes"},
};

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
  const Args args(argv, kSpecs);
  if (args.help_requested()) {
    std::printf("%s", format_help("flatflight basin --vehicle PRESET --controller geometric|hover "
                                  "--trials N --seed S --out DIR",
                                  "Monte Carlo basin of attraction about hover.", kSpecs)
                          .c_str());
    return 0;
  }
  if (!args.positionals().empty())
    throw UsageError("unexpected argument '" + args.positionals()[0] + "'");
  const std::string vehicle_name = args.string("vehicle");
  const std::string controller_name = args.string("controller");
  const std::filesystem::path out_dir = args.string("out");
  if (controller_name != "geometric" && controller_name != "hover") {
    throw InputError("controller", "must be 'geometric' or 'hover', got '" + controller_name + "'");
  }
  sim::MonteCarloOptions o;
  o.trials = args.integer_or("trials", 1000);
  const long seed = args.integer_or("seed", 1);
  if (seed < 0) throw InputError("seed", "must be >= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  o.max_body_rate = args.number_or("max-rate", 20.0);
  o.duration = args.number_or("duration", 5.0);
  const long threads = args.integer_or("threads", 0);
  if (threads < 0 || threads > 1024) throw InputError("threads", "must be in [0, 1024]");
  o.threads = static_cast<int>(threads);
  if (o.trials > 10'000'000) throw InputError("trials", "at most 10000000");
  const double scale = args.number_or("scale", 1.0);
  if (!(scale > 0.0)) throw InputError("scale", "must be positive");
  model::VehicleParams params =
      model::scale_geometrically(model::preset_params(vehicle_name), scale);
  if (args.has("ideal-rotors")) {
    for (model::Rotor& r : params.rotors) {
      r.min_speed = 0.0;
      r.max_speed = 1e4;
      r.motor_time_constant = 0.0;
    }
  }
  const model::Vehicle vehicle(params);
  if (args.has("similar-run")) {
    const double time = std::sqrt(scale);
    if (!args.has("duration")) o.duration *= time;
    o.criterion.window *= time;
    o.criterion.position *= scale;
    o.criterion.speed *= time;
    o.criterion.body_rate /= time;
  }
  sim::validate(o);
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
  const control::AnyController law =
      controller_name == "geometric"
          ? control::AnyController(control::GeometricController(vehicle, gains))
          : control::AnyController(control::HoverController(vehicle, hover_gains));
  const auto initial = sim::sample_initial_conditions(o);
  const auto outcomes = sim::run_trials(vehicle, law, initial, gains, o);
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
  j["ideal_rotors"] = args.has("ideal-rotors");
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

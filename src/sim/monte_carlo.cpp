#include "flatflight/sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::sim {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool finite_state(const model::State& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.R_WB.allFinite() &&
         s.omega_B.allFinite();
}

}  // namespace

void validate(const MonteCarloOptions& o) {
  if (o.trials < 1) throw InputError("trials", "must be at least 1");
  if (o.threads < 0) throw InputError("threads", "must be >= 0 (0: all cores)");
  if (!(o.max_body_rate >= 0.0) || !std::isfinite(o.max_body_rate)) {
    throw InputError("max_body_rate", "must be finite and >= 0");
  }
  // Beyond the divergence bound every trial would stop at t = 0.
  if (o.max_body_rate > o.max_body_rate_bound) {
    throw InputError("max_body_rate", "must be in [0, " + format_number(o.max_body_rate_bound) +
                                          "] rad/s, got " + format_number(o.max_body_rate));
  }
  if (!(o.duration > 0.0) || !std::isfinite(o.duration)) {
    throw InputError("duration", "must be positive and finite");
  }
  if (o.duration > kMaxTrialDuration) {
    throw InputError("duration", "must be in (0, " + format_number(kMaxTrialDuration) +
                                     "] s, got " + format_number(o.duration));
  }
  if (!(o.control_rate > 0.0) || !std::isfinite(o.control_rate)) {
    throw InputError("control_rate", "must be positive and finite");
  }
  if (!(o.physics_dt > 0.0) || !std::isfinite(o.physics_dt)) {
    throw InputError("physics_dt", "must be positive and finite");
  }
  const double ratio = 1.0 / (o.control_rate * o.physics_dt);
  if (std::round(ratio) < 1.0 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw InputError("physics_dt", "the control period must be a whole number of physics steps");
  }
  // Step counts in long double: duration * rate may not fit a long (1e20 s wrapped negative).
  const long double steps = static_cast<long double>(o.trials) * o.duration / o.physics_dt;
  if (steps > kMaxMonteCarloSteps) {
    throw InputError("duration", format_number(static_cast<double>(o.trials)) + " trials of " +
                                     format_number(o.duration) + " s at a physics step of " +
                                     format_number(o.physics_dt) + " s are " +
                                     format_number(static_cast<double>(steps), 3) +
                                     " physics steps, beyond the cap of " +
                                     format_number(kMaxMonteCarloSteps));
  }
  const ConvergenceCriterion& c = o.criterion;
  if (!(c.attitude > 0.0 && c.body_rate > 0.0 && c.speed > 0.0 && c.position > 0.0 &&
        c.window >= 0.0 && c.window <= o.duration)) {
    throw InputError("criterion", "tolerances must be positive and the window within the run");
  }
}

std::vector<TrialInitial> sample_initial_conditions(const MonteCarloOptions& o) {
  validate(o);
  std::vector<TrialInitial> out(static_cast<std::size_t>(o.trials));
  for (long i = 0; i < o.trials; ++i) {
    std::mt19937_64 gen(splitmix64(o.seed ^ splitmix64(static_cast<std::uint64_t>(i))));
    TrialInitial& t = out[static_cast<std::size_t>(i)];
    t.R_WB = math::random_rotation(gen);
    // Uniform axis: the third column of another Haar rotation is uniform on the sphere.
    const Eigen::Vector3d axis = math::random_rotation(gen).col(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    t.omega_B = o.max_body_rate * u(gen) * axis;
  }
  return out;
}

TrialOutcome run_trial(const model::Vehicle& vehicle, const control::AnyController& controller,
                       const TrialInitial& initial, const control::Reference& reference,
                       const control::GeometricGains& basin_gains, const MonteCarloOptions& o) {
  const Eigen::Matrix3d R_hover = math::rotation_from_euler_zxy({0.0, 0.0, reference.flat.yaw});
  TrialOutcome out;
  out.angle = math::rotation_angle(R_hover.transpose() * initial.R_WB);
  out.omega_norm = initial.omega_B.norm();
  out.margins = control::basin_margins(initial.R_WB, R_hover, initial.omega_B, vehicle.inertia(),
                                       basin_gains);

  model::State s = model::hover_state(vehicle, reference.flat.position);
  s.R_WB = initial.R_WB;
  s.omega_B = initial.omega_B;
  const model::Integrator integrator(vehicle, o.physics_dt);
  const long substeps = std::lround(1.0 / (o.control_rate * o.physics_dt));
  const long steps = std::lround(o.duration * o.control_rate);
  const long window_start = steps - std::lround(o.criterion.window * o.control_rate);
  const ConvergenceCriterion& c = o.criterion;
  bool inside = true;
  model::RotorSpeedCommand command;
  for (long k = 0; k <= steps; ++k) {
    if (!finite_state(s) || (s.position - reference.flat.position).norm() > o.max_position_error ||
        s.omega_B.norm() > o.max_body_rate_bound) {
      out.diverged = true;
      inside = false;
      break;
    }
    if (k >= window_start) {
      const double att = math::rotation_angle(R_hover.transpose() * s.R_WB);
      const double pos = (s.position - reference.flat.position).norm();
      out.final_attitude_error = att;
      out.final_position_error = pos;
      if (att > c.attitude || s.omega_B.norm() > c.body_rate || s.velocity.norm() > c.speed ||
          pos > c.position) {
        inside = false;
      }
    }
    if (k == steps) break;
    command.speeds = model::rotor_speed_setpoints(vehicle, controller.compute(s, reference));
    for (long j = 0; j < substeps; ++j) s = integrator.step(s, command);
  }
  out.converged = inside && !out.diverged;
  return out;
}

std::vector<TrialOutcome> run_trials(const model::Vehicle& vehicle,
                                     const control::AnyController& controller,
                                     const std::vector<TrialInitial>& initial,
                                     const control::GeometricGains& basin_gains,
                                     const MonteCarloOptions& o) {
  validate(o);
  if (!controller) throw InputError("controller", "is empty");
  const control::Reference reference = control::Reference::hover();
  std::vector<TrialOutcome> out(initial.size());
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, static_cast<int>(initial.size())));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next.fetch_add(1); i < initial.size(); i = next.fetch_add(1)) {
      out[i] = run_trial(vehicle, controller, initial[i], reference, basin_gains, o);
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  return out;
}

namespace {
std::vector<BinnedFraction> bin(const std::vector<TrialOutcome>& outcomes, int bins, double upper,
                                double TrialOutcome::*field) {
  if (bins < 1) throw InputError("bins", "must be at least 1");
  std::vector<BinnedFraction> b(static_cast<std::size_t>(bins));
  for (int i = 0; i < bins; ++i) {
    b[static_cast<std::size_t>(i)].lower = upper * i / bins;
    b[static_cast<std::size_t>(i)].upper = upper * (i + 1) / bins;
  }
  for (const TrialOutcome& t : outcomes) {
    const double x = t.*field;
    int i = upper > 0.0 ? static_cast<int>(std::floor(x / upper * bins)) : 0;
    i = std::clamp(i, 0, bins - 1);
    ++b[static_cast<std::size_t>(i)].trials;
    if (t.converged) ++b[static_cast<std::size_t>(i)].converged;
  }
  return b;
}
}  // namespace

std::vector<BinnedFraction> fraction_by_angle(const std::vector<TrialOutcome>& outcomes, int bins) {
  return bin(outcomes, bins, std::numbers::pi, &TrialOutcome::angle);
}

std::vector<BinnedFraction> fraction_by_rate(const std::vector<TrialOutcome>& outcomes, int bins,
                                             double max_rate) {
  return bin(outcomes, bins, max_rate, &TrialOutcome::omega_norm);
}

double rate_at_fraction(const std::vector<TrialOutcome>& outcomes, int bins, double max_rate,
                        double fraction) {
  const auto b = fraction_by_rate(outcomes, bins, max_rate);
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b[i].fraction() >= fraction) continue;
    if (i == 0) return 0.5 * b[0].upper;
    const double f0 = b[i - 1].fraction(), f1 = b[i].fraction();
    const double x0 = 0.5 * (b[i - 1].lower + b[i - 1].upper);
    const double x1 = 0.5 * (b[i].lower + b[i].upper);
    return x0 + (f0 - fraction) / (f0 - f1) * (x1 - x0);
  }
  return max_rate;
}

BasinCounts count(const std::vector<TrialOutcome>& outcomes) {
  BasinCounts c;
  c.smallest_failed_angle = std::numbers::pi;
  for (const TrialOutcome& t : outcomes) {
    ++c.trials;
    if (t.converged) ++c.converged;
    if (t.diverged) ++c.diverged;
    if (!t.converged) c.smallest_failed_angle = std::min(c.smallest_failed_angle, t.angle);
    if (t.margins.tracking_guaranteed) {
      ++c.tracking_guaranteed;
      if (!t.converged) ++c.tracking_counterexamples;
    }
    if (t.margins.attitude_guaranteed) {
      ++c.attitude_guaranteed;
      if (!t.converged) ++c.attitude_counterexamples;
    }
    if (t.margins.tracking_energy_margin > 0.0) {
      ++c.energy_tracking_guaranteed;
      if (!t.converged) ++c.energy_tracking_counterexamples;
    }
  }
  return c;
}

std::vector<std::string> basin_diagnostic_names() {
  return {"psi",
          "e_omega_squared",
          "tracking_rate_margin",
          "tracking_guaranteed",
          "attitude_rate_margin",
          "attitude_guaranteed",
          "tracking_energy_margin"};
}

DiagnosticsFn basin_diagnostics(const control::GeometricController& controller,
                                ReferenceSource reference) {
  if (!reference) throw InputError("reference", "is empty");
  return [&controller, reference = std::move(reference)](double t, const model::State& s,
                                                         const model::Command&, double* out) {
    const control::GeometricOutput g = controller.evaluate(s, reference(t));
    const control::BasinMargins m = control::basin_margins(
        s.R_WB, g.R_des, g.e_omega, controller.inertia(), controller.gains());
    out[0] = m.psi;
    out[1] = m.e_omega_squared;
    out[2] = m.tracking_rate_margin;
    out[3] = m.tracking_guaranteed ? 1.0 : 0.0;
    out[4] = m.attitude_rate_margin;
    out[5] = m.attitude_guaranteed ? 1.0 : 0.0;
    out[6] = m.tracking_energy_margin;
  };
}

}  // namespace flatflight::sim

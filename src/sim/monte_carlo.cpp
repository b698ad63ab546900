#include "flatflight/sim/monte_carlo.hpp"

#include <algorithm>
#include <array>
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

TrialInitial sample_initial_condition(const MonteCarloOptions& o, long i) {
  std::mt19937_64 gen(splitmix64(o.seed ^ splitmix64(static_cast<std::uint64_t>(i))));
  TrialInitial t;
  t.R_WB = math::random_rotation(gen);
  // Uniform axis: the third column of another Haar rotation is uniform on the sphere.
  const Eigen::Vector3d axis = math::random_rotation(gen).col(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  t.omega_B = o.max_body_rate * u(gen) * axis;
  return t;
}

std::vector<TrialInitial> sample_initial_conditions(const MonteCarloOptions& o) {
  validate(o);
  std::vector<TrialInitial> out(static_cast<std::size_t>(o.trials));
  for (long i = 0; i < o.trials; ++i)
    out[static_cast<std::size_t>(i)] = sample_initial_condition(o, i);
  return out;
}

namespace {

// What a trial records before it flies: the initial attitude error, rate and margins.
TrialOutcome initial_outcome(const model::Vehicle& vehicle, const TrialInitial& initial,
                             const Eigen::Matrix3d& R_hover,
                             const control::GeometricGains& basin_gains) {
  TrialOutcome out;
  out.angle = math::rotation_angle(R_hover.transpose() * initial.R_WB);
  out.omega_norm = initial.omega_B.norm();
  out.margins = control::basin_margins(initial.R_WB, R_hover, initial.omega_B, vehicle.inertia(),
                                       basin_gains);
  return out;
}

model::State initial_state(const model::Vehicle& vehicle, const TrialInitial& initial,
                           const control::Reference& reference) {
  model::State s = model::hover_state(vehicle, reference.flat.position);
  s.R_WB = initial.R_WB;
  s.omega_B = initial.omega_B;
  return s;
}

// Control steps of a trial, physics steps per control step, and the first control step of
// the convergence window.
struct Schedule {
  long substeps, steps, window_start;
};
Schedule schedule(const MonteCarloOptions& o) {
  const long steps = std::lround(o.duration * o.control_rate);
  return {std::lround(1.0 / (o.control_rate * o.physics_dt)), steps,
          steps - std::lround(o.criterion.window * o.control_rate)};
}

}  // namespace

TrialOutcome run_trial(const model::Vehicle& vehicle, const control::AnyController& controller,
                       const TrialInitial& initial, const control::Reference& reference,
                       const control::GeometricGains& basin_gains, const MonteCarloOptions& o) {
  const Eigen::Matrix3d R_hover = math::rotation_from_euler_zxy({0.0, 0.0, reference.flat.yaw});
  TrialOutcome out = initial_outcome(vehicle, initial, R_hover, basin_gains);
  model::State s = initial_state(vehicle, initial, reference);
  const model::Integrator integrator(vehicle, o.physics_dt);
  const auto [substeps, steps, window_start] = schedule(o);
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

// ---- The study on the batched simulator ---------------------------------------------------
//
// Each worker thread owns a BatchSimulator of kTrialBlock members and flies blocks of
// consecutive trials on it, start to end: the block's arrays stay in the core's caches for
// the whole flight. At every control step the batch's own norms (|p - p_T|, |w|, |v|, the
// finite flag) give run_trial's divergence and convergence tests; the attitude test
// computes run_trial's rotation angle only where the trace leaves any doubt. A member that
// diverged is parked at hover so that no NaN reaches the kernels again.

namespace {

constexpr std::size_t kTrialBlock = 64;

struct BatchedStudy {
  const std::vector<BatchVehicle>& vehicles;
  const std::vector<int>& trial_vehicle;
  const std::vector<TrialInitial>& initial;
  const std::vector<control::GeometricGains>& margin_gains;  // per vehicle
  const MonteCarloOptions& o;
  std::vector<TrialOutcome>& out;
};

void fly_block(const BatchedStudy& st, BatchSimulator& sim, std::size_t first) {
  const control::Reference reference = control::Reference::hover();
  const Eigen::Matrix3d R_hover = math::rotation_from_euler_zxy({0.0, 0.0, reference.flat.yaw});
  const auto [substeps, steps, window_start] = schedule(st.o);
  const ConvergenceCriterion& c = st.o.criterion;
  // Above this cosine the attitude is certainly within c.attitude (the margin covers the
  // rounding of the trace and of the angle); below it the angle is computed.
  const double surely_inside = std::cos(c.attitude) + 1e-9;
  const std::size_t n = std::min(kTrialBlock, st.initial.size() - first);
  const std::size_t end =
      (n + BatchSimulator::kBlock - 1) / BatchSimulator::kBlock * BatchSimulator::kBlock;
  std::array<bool, kTrialBlock> active{}, inside{}, windowed{};
  std::array<Eigen::Matrix3d, kTrialBlock> last_R;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t id = first + j;
    const int k = st.trial_vehicle[id];
    const model::Vehicle& v = st.vehicles[static_cast<std::size_t>(k)].vehicle;
    st.out[id] =
        initial_outcome(v, st.initial[id], R_hover, st.margin_gains[static_cast<std::size_t>(k)]);
    sim.set_vehicle(j, k);
    sim.set_state(j, initial_state(v, st.initial[id], reference));
    active[j] = inside[j] = true;
  }
  for (std::size_t j = n; j < sim.size(); ++j) {
    sim.set_state(j, model::hover_state(sim.vehicle(sim.vehicle_of(j)).vehicle));
  }
  const double* finite = sim.finite();
  const double* position_error = sim.position_error();
  const double* body_rate = sim.body_rate();
  const double* speed = sim.speed();
  long running = static_cast<long>(n);
  for (long k = 0; k <= steps && running > 0; ++k) {
    sim.control(0, end);
    for (std::size_t j = 0; j < n; ++j) {
      if (!active[j]) continue;
      TrialOutcome& out = st.out[first + j];
      if (finite[j] == 0.0 || position_error[j] > st.o.max_position_error ||
          body_rate[j] > st.o.max_body_rate_bound) {
        out.diverged = true;
        inside[j] = active[j] = false;
        --running;
        sim.set_state(j, model::hover_state(sim.vehicle(sim.vehicle_of(j)).vehicle));
        continue;
      }
      if (k >= window_start) {
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r)
          for (int col = 0; col < 3; ++col) R(r, col) = sim.attitude(r, col)[j];
        last_R[j] = R;
        windowed[j] = true;
        out.final_position_error = position_error[j];
        if (inside[j]) {
          const double cosine = 0.5 * ((R_hover.transpose() * R).trace() - 1.0);
          const bool attitude_out =
              cosine < surely_inside && math::rotation_angle(R_hover.transpose() * R) > c.attitude;
          if (attitude_out || body_rate[j] > c.body_rate || speed[j] > c.speed ||
              position_error[j] > c.position) {
            inside[j] = false;
          }
        }
      }
    }
    if (k == steps) break;
    for (long s = 0; s < substeps; ++s) sim.physics(0, end);
  }
  for (std::size_t j = 0; j < n; ++j) {
    TrialOutcome& out = st.out[first + j];
    if (windowed[j])
      out.final_attitude_error = math::rotation_angle(R_hover.transpose() * last_R[j]);
    out.converged = inside[j] && !out.diverged;
  }
}

std::vector<TrialOutcome> run_batched(const std::vector<BatchVehicle>& vehicles,
                                      const std::vector<int>& trial_vehicle,
                                      const std::vector<TrialInitial>& initial,
                                      const std::vector<control::GeometricGains>& margin_gains,
                                      const MonteCarloOptions& o) {
  validate(o);
  if (trial_vehicle.size() != initial.size()) {
    throw InputError("trial_vehicle", "needs one entry per trial (" +
                                          std::to_string(initial.size()) + "), got " +
                                          std::to_string(trial_vehicle.size()));
  }
  std::vector<TrialOutcome> out(initial.size());
  if (initial.empty()) return out;
  BatchOptions bo;
  bo.physics_dt = o.physics_dt;
  bo.substeps = static_cast<int>(schedule(o).substeps);
  bo.threads = 1;
  // Validates the vehicles and the indices before any thread starts.
  BatchSimulator first_sim(vehicles, std::vector<int>(kTrialBlock, 0), bo);
  for (std::size_t j = 0; j < trial_vehicle.size(); ++j) {
    if (trial_vehicle[j] < 0 || static_cast<std::size_t>(trial_vehicle[j]) >= vehicles.size()) {
      throw InputError("trial_vehicle[" + std::to_string(j) + "]",
                       "vehicle index " + std::to_string(trial_vehicle[j]) + " is not in [0, " +
                           std::to_string(vehicles.size()) + ")");
    }
  }
  const BatchedStudy study{vehicles, trial_vehicle, initial, margin_gains, o, out};
  const std::size_t blocks = (initial.size() + kTrialBlock - 1) / kTrialBlock;
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, static_cast<int>(std::min<std::size_t>(blocks, 1024)));
  std::atomic<std::size_t> next{0};
  auto worker = [&](BatchSimulator& sim) {
    for (std::size_t b = next.fetch_add(1); b < blocks; b = next.fetch_add(1)) {
      fly_block(study, sim, b * kTrialBlock);
    }
  };
  std::vector<BatchSimulator> sims;
  sims.reserve(static_cast<std::size_t>(threads));
  sims.push_back(std::move(first_sim));
  for (int t = 1; t < threads; ++t)
    sims.emplace_back(vehicles, std::vector<int>(kTrialBlock, 0), bo);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(worker, std::ref(sims[static_cast<std::size_t>(t)]));
  worker(sims[0]);
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace

std::vector<TrialOutcome> run_trials(const model::Vehicle& vehicle,
                                     const control::GeometricController& controller,
                                     const std::vector<TrialInitial>& initial,
                                     const control::GeometricGains& basin_gains,
                                     const MonteCarloOptions& o) {
  if (controller.inertia() != vehicle.inertia()) {
    throw InputError("controller", "was built for another vehicle (its inertia differs)");
  }
  const std::vector<BatchVehicle> vehicles{{vehicle, controller.gains(), controller.options()}};
  return run_batched(vehicles, std::vector<int>(initial.size(), 0), initial, {basin_gains}, o);
}

std::vector<TrialOutcome> run_trials(const std::vector<BatchVehicle>& vehicles,
                                     const std::vector<int>& trial_vehicle,
                                     const std::vector<TrialInitial>& initial,
                                     const MonteCarloOptions& o) {
  std::vector<control::GeometricGains> gains;
  for (const BatchVehicle& b : vehicles) gains.push_back(b.gains);
  return run_batched(vehicles, trial_vehicle, initial, gains, o);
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

// Benchmarks of control/: one geometric controller evaluation, and Monte Carlo basin trials
// (5 s of flight each, control at 500 Hz, physics at 2 kHz, hummingbird with saturation and
// motor lag).
#include <benchmark/benchmark.h>

#include "flatflight/control/geometric.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/monte_carlo.hpp"

namespace {

using namespace flatflight;

// range(0) = 0: the controller derives w_des, w'_des from jerk, snap and yaw rate itself;
// 1: the reference carries them (as from the flatness map).
void BM_GeometricController(benchmark::State& state) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController ctl(v);
  model::State s = model::hover_state(v);
  s.R_WB = math::rotation_from_euler_zxy({0.3, -0.2, 0.5});
  s.omega_B = Eigen::Vector3d(1.0, -2.0, 0.5);
  s.position = Eigen::Vector3d(0.1, 0.2, -0.1);
  control::Reference r;
  r.flat.position = Eigen::Vector3d(1.0, 0.0, 0.5);
  r.flat.velocity = Eigen::Vector3d(0.5, 1.0, 0.0);
  r.flat.acceleration = Eigen::Vector3d(2.0, -1.0, 0.3);
  r.flat.jerk = Eigen::Vector3d(1.0, 2.0, -0.5);
  r.flat.snap = Eigen::Vector3d(-3.0, 1.0, 0.2);
  r.flat.yaw = 0.4;
  r.flat.yaw_rate = 0.2;
  if (state.range(0) == 1) {
    const control::FeedForwardRates ra = control::feed_forward_rates(r, v.gravity());
    r.has_body_rates = true;
    r.omega_des = ra.omega;
    r.omega_dot_des = ra.omega_dot;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    const model::Command c = ctl.compute(s, r);
    benchmark::DoNotOptimize(c);
    s.omega_B.x() += 1e-12;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["ns_per_call"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GeometricController)->Arg(0)->Arg(1);

void BM_MonteCarloTrials(benchmark::State& state) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController ctl(v);
  const control::AnyController law = ctl;
  sim::MonteCarloOptions o;
  o.trials = 64;
  o.threads = 0;  // all cores
  const auto init = sim::sample_initial_conditions(o);
  for (auto _ : state) {
    auto out = sim::run_trials(v, law, init, control::GeometricGains{}, o);
    benchmark::DoNotOptimize(out);
  }
  state.counters["trials_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(o.trials),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarloTrials)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// Physics steps per second for one vehicle: RK4 with exact motor lag at the rotorpy
// Crazyflie parameters (the crazyflie preset), tumbling so nothing is trivially zero.
#include <benchmark/benchmark.h>

#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"

using namespace flatflight;

namespace {
// Steps `s` under `cmd` for as long as the benchmark runs; reports steps per second.
void step_forever(benchmark::State& st, const model::Vehicle& v, model::State s,
                  const model::RotorSpeedCommand& cmd) {
  const model::Integrator integrator(v, 5e-4);
  for (auto _ : st) {
    s = integrator.step(s, cmd);
    benchmark::DoNotOptimize(s);
  }
  st.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
}  // namespace

static void BM_PhysicsStepRk4(benchmark::State& st) {
  const model::Vehicle v = model::preset("crazyflie");
  model::State s = model::hover_state(v);
  s.omega_B = Eigen::Vector3d(1.0, -2.0, 0.5);
  // Balanced rotors: the body tumbles at a bounded rate for ever (an unbalanced command
  // would spin it up without bound over millions of iterations).
  step_forever(st, v, s, {v.hover_rotor_speeds()});
}
BENCHMARK(BM_PhysicsStepRk4);

static void BM_PhysicsStepRk4WithDrag(benchmark::State& st) {
  model::VehicleParams p = model::preset_params("crazyflie");
  p.linear_drag = Eigen::Vector3d(0.01, 0.01, 0.02);
  const model::Vehicle v(p);
  model::State s = model::hover_state(v);
  s.velocity = Eigen::Vector3d(1.0, 0.5, 0.0);
  step_forever(st, v, s, {v.hover_rotor_speeds()});
}
BENCHMARK(BM_PhysicsStepRk4WithDrag);

static void BM_Mixer(benchmark::State& st) {
  const model::Vehicle v = model::preset("crazyflie");
  double u1 = v.hover_thrust();
  for (auto _ : st) {
    const model::MixResult m = v.mix(u1, Eigen::Vector3d(1e-4, -2e-4, 5e-2));
    benchmark::DoNotOptimize(m);
    u1 += 1e-12;
  }
}
BENCHMARK(BM_Mixer);

// The flatness map: ns per sample of the forward map with rotor forces (the issue's
// headline), the same with everything the FlatState holds, and the feasibility check.
#include <benchmark/benchmark.h>

#include <vector>

#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/model/presets.hpp"

namespace {

using namespace flatflight;

std::vector<flatness::FlatOutput> samples(int n) {
  const flatness::SinusoidalReference ref = flatness::builtin_reference("lissajous");
  std::vector<flatness::FlatOutput> out;
  for (int i = 0; i < n; ++i) out.push_back(ref.at(ref.period * i / n));
  return out;
}

// The lean forward map with rotor forces (R, omega, omega', u1, u1', u1'', u2, F): the
// issue's headline.
void BM_FlatnessForward(benchmark::State& state) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const auto in = samples(1024);
  flatness::FlatInputs out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(flatness::flat_inputs(in[i], vehicle, out));
    benchmark::DoNotOptimize(out.rotor_forces.data());
    i = (i + 1) & 1023;
  }
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FlatnessForward);

// The full forward map (R, Euler angles, quaternion, omega, omega', omega'', u1 and three
// derivatives, u2, u2', rotor forces, their rates, rotor speeds and their rates).
void BM_FlatnessForwardFull(benchmark::State& state) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const auto in = samples(1024);
  flatness::FlatState out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(flatness::flat_state(in[i], vehicle, out));
    benchmark::DoNotOptimize(out.rotor_forces.data());
    i = (i + 1) & 1023;
  }
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FlatnessForwardFull);

// The certified feasibility check of the published Crazyswarm-like figure: the built-in
// lissajous (10 s, given as a callable with derivative bounds) on the crazyflie.
void BM_FeasibilityLissajous(benchmark::State& state) {
  const model::Vehicle vehicle = model::preset("crazyflie");
  const flatness::SinusoidalReference ref = flatness::builtin_reference("lissajous");
  const flatness::FlatTrajectory f = [&](double t) { return ref.at(t); };
  long enclosures = 0;
  for (auto _ : state) {
    const auto r = flatness::check_feasibility(f, ref.period, ref.bounds(), vehicle);
    enclosures = r.enclosures;
    benchmark::DoNotOptimize(r.feasible);
  }
  state.counters["enclosures"] = static_cast<double>(enclosures);
  state.counters["us_per_check"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FeasibilityLissajous);

}  // namespace

// The batched simulator: vehicle-steps per second (one vehicle-step: one physics step of one
// vehicle, RK4 with exact motor lag and re-orthonormalisation, plus the geometric controller
// and the saturating mixer at the control rate), against the single-vehicle path measured in
// the same run. Members are hummingbirds recovering from random attitudes and body rates.
#include <benchmark/benchmark.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <new>
#include <random>

#include "flatflight/control/geometric.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/batch.hpp"
#include "flatflight/sim/monte_carlo.hpp"

namespace {

using namespace flatflight;

model::State tumbling(const model::Vehicle& v, std::mt19937_64& gen) {
  model::State s = model::hover_state(v);
  s.R_WB = math::random_rotation(gen);
  s.omega_B = 10.0 * math::random_rotation(gen).col(0);
  return s;
}

sim::BatchSimulator tumbling_batch(std::size_t members, const sim::BatchOptions& o) {
  const model::Vehicle v = model::preset("hummingbird");
  sim::BatchSimulator b(sim::BatchVehicle{v, {}, {}}, members, o);
  std::mt19937_64 gen(1);
  for (std::size_t i = 0; i < members; ++i) b.set_state(i, tumbling(v, gen));
  return b;
}

void report(benchmark::State& st, std::size_t members, int substeps) {
  const double vehicle_steps = static_cast<double>(st.iterations()) * static_cast<double>(members) *
                               static_cast<double>(substeps);
  st.counters["vehicle_steps_per_second"] =
      benchmark::Counter(vehicle_steps, benchmark::Counter::kIsRate);
  st.counters["ns_per_vehicle_step"] = benchmark::Counter(
      vehicle_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// range(0): members; range(1): physics steps per control step (1: the controller at every
// physics step; 4: 500 Hz control over 2 kHz physics, the Monte Carlo study's setting);
// range(2): threads (0: every core). One thread: per CPU second of that thread; every core
// (BM_BatchStepAllCores): per second of wall-clock time.
void BM_BatchStep(benchmark::State& st) {
  const auto members = static_cast<std::size_t>(st.range(0));
  sim::BatchOptions o;
  o.substeps = static_cast<int>(st.range(1));
  o.threads = static_cast<int>(st.range(2));
  sim::BatchSimulator b = tumbling_batch(members, o);
  for (auto _ : st) {
    b.step();
    benchmark::DoNotOptimize(b.position(0));
  }
  report(st, members, o.substeps);
  st.SetLabel(sim::simd_level_name(b.simd_level()));
}
BENCHMARK(BM_BatchStep)
    ->ArgNames({"members", "substeps", "threads"})
    ->Args({64, 4, 1})
    ->Args({64, 1, 1})
    ->Args({256, 4, 1})
    ->Args({256, 1, 1})
    ->Args({4096, 4, 1})
    ->Args({65536, 4, 1});
BENCHMARK(BM_BatchStep)
    ->Name("BM_BatchStepAllCores")
    ->ArgNames({"members", "substeps", "threads"})
    ->Args({4096, 4, 0})
    ->Args({4096, 1, 0})
    ->Args({65536, 4, 0})
    ->UseRealTime();

// 65536 members flown 16 control steps per call: each 256-member block flies all 16 while
// its arrays are in the core's caches (BM_BatchStep/65536 streams them from memory).
void BM_BatchStepCacheBlocked(benchmark::State& st) {
  constexpr std::size_t kMembers = 65536;
  constexpr long kSteps = 16;
  sim::BatchOptions o;
  o.substeps = 4;
  sim::BatchSimulator b = tumbling_batch(kMembers, o);
  for (auto _ : st) {
    b.step(kSteps);
    benchmark::DoNotOptimize(b.position(0));
  }
  report(st, kMembers * kSteps, o.substeps);
}
BENCHMARK(BM_BatchStepCacheBlocked)->Unit(benchmark::kMillisecond);

// The same at 512 members (every array exactly 4 KiB long) with the arrays staggered (1) or
// whole 4 KiB pages apart (0).
void BM_BatchArrayStagger(benchmark::State& st) {
  sim::BatchOptions o;
  o.substeps = 1;
  o.stagger_arrays = st.range(0) == 1;
  sim::BatchSimulator b = tumbling_batch(512, o);
  for (auto _ : st) {
    b.step();
    benchmark::DoNotOptimize(b.position(0));
  }
  report(st, 512, 1);
}
BENCHMARK(BM_BatchArrayStagger)->ArgName("staggered")->Arg(1)->Arg(0);

// Each compiled kernel: 0 portable (baseline x86-64, SSE2), 1 AVX2 + FMA, 2 AVX-512.
void BM_BatchKernel(benchmark::State& st) {
  const sim::SimdLevel levels[] = {sim::SimdLevel::kPortable, sim::SimdLevel::kAvx2,
                                   sim::SimdLevel::kAvx512};
  const sim::SimdLevel level = levels[st.range(0)];
  if (static_cast<int>(level) > static_cast<int>(sim::detected_simd_level())) {
    st.SkipWithError("not supported by this processor");
    return;
  }
  sim::BatchOptions o;
  o.substeps = 1;
  o.simd = level;
  sim::BatchSimulator b = tumbling_batch(256, o);
  for (auto _ : st) {
    b.step();
    benchmark::DoNotOptimize(b.position(0));
  }
  report(st, 256, 1);
  st.SetLabel(sim::simd_level_name(level));
}
BENCHMARK(BM_BatchKernel)->ArgName("simd")->Arg(0)->Arg(1)->Arg(2);

// The single-vehicle path for the same work: controller, mixer and RK4 step for one vehicle,
// range(0) physics steps per control step.
void BM_SingleVehicleStep(benchmark::State& st) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController ctl(v);
  const model::Integrator integrator(v, 5e-4);
  std::mt19937_64 gen(1);
  constexpr int kVehicles = 256;
  std::vector<model::State> s(kVehicles);
  for (auto& x : s) x = tumbling(v, gen);
  const auto substeps = static_cast<int>(st.range(0));
  const control::Reference ref = control::Reference::hover();
  for (auto _ : st) {
    for (auto& x : s) {
      const model::RotorSpeedCommand cmd{model::rotor_speed_setpoints(v, ctl.compute(x, ref))};
      for (int j = 0; j < substeps; ++j) x = integrator.step(x, cmd);
    }
    benchmark::DoNotOptimize(s.data());
  }
  report(st, kVehicles, substeps);
}
BENCHMARK(BM_SingleVehicleStep)->ArgName("substeps")->Arg(1)->Arg(4);

// The Monte Carlo basin study on the batch (today's settings: 5 s at 500 Hz control and
// 2 kHz physics, 10,000 vehicle-steps a trial; hummingbird with saturation and motor lag),
// as BM_MonteCarloTrials flies it one vehicle at a time. range(0) = 1: one thread, per CPU
// second; 0: every core, per wall-clock second.
void BM_MonteCarloBatched(benchmark::State& st) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController ctl(v);
  sim::MonteCarloOptions o;
  o.trials = 1024;
  o.threads = static_cast<int>(st.range(0));
  const auto init = sim::sample_initial_conditions(o);
  for (auto _ : st) {
    auto out = sim::run_trials(v, ctl, init, control::GeometricGains{}, o);
    benchmark::DoNotOptimize(out);
  }
  const double trials = static_cast<double>(st.iterations()) * static_cast<double>(o.trials);
  st.counters["trials_per_second"] = benchmark::Counter(trials, benchmark::Counter::kIsRate);
  st.counters["vehicle_steps_per_second"] =
      benchmark::Counter(trials * 10000.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarloBatched)->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond);

// The same study one vehicle at a time (run_trials with a control::AnyController), one thread,
// per CPU second: the side-by-side baseline for BM_MonteCarloBatched/threads:1.
void BM_MonteCarloSingleVehicle(benchmark::State& st) {
  const model::Vehicle v = model::preset("hummingbird");
  const control::GeometricController ctl(v);
  const control::AnyController law = ctl;
  sim::MonteCarloOptions o;
  o.trials = 128;
  o.threads = 1;
  const auto init = sim::sample_initial_conditions(o);
  for (auto _ : st) {
    auto out = sim::run_trials(v, law, init, control::GeometricGains{}, o);
    benchmark::DoNotOptimize(out);
  }
  st.counters["trials_per_second"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * static_cast<double>(o.trials),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarloSingleVehicle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonteCarloBatched)
    ->Name("BM_MonteCarloBatchedAllCores")
    ->ArgName("threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What bounds the kernels: this processor's throughput for independent 8-wide multiplies,
// adds, divides and square roots, the latency of a dependent multiply, and 64-byte loads
// and stores in the first-level cache, on the AVX-512 clone's instructions
// (docs/performance.md). range(0): 0 mul, 1 add, 2 div, 3 sqrt, 4 a dependent chain of
// multiplies, 5 loads, 6 stores, 7 a chain of divides, 8 a chain of square roots.
// Reports ns per vector instruction.
#if defined(__x86_64__)
template <int kOp>
[[gnu::target("avx512f"), gnu::noinline]] double vector_ops(long n) {
  // Loads and stores only: GCC 12 warns about the undefined vector inside _mm512_set1_pd.
  alignas(64) static thread_local double init[8][8];
  double divisor[8];
  for (int i = 0; i < 8; ++i) {
    divisor[i] = 1.0 + 1e-9 * i;
    for (int l = 0; l < 8; ++l) init[i][l] = 1.0 + 0.01 * (i + l);
  }
  __m512d a[8];
  for (int i = 0; i < 8; ++i) a[i] = _mm512_loadu_pd(init[i]);
  const __m512d d = _mm512_loadu_pd(divisor);
  for (long k = 0; k < n; ++k) {
    if constexpr (kOp == 0) {
      for (auto& x : a) x = _mm512_mul_pd(x, d);
    } else if constexpr (kOp == 1) {
      for (auto& x : a) x = _mm512_add_pd(x, d);
    } else if constexpr (kOp == 2) {
      for (auto& x : a) x = _mm512_div_pd(x, d);
    } else if constexpr (kOp == 3) {
      for (auto& x : a) x = _mm512_mask_sqrt_pd(x, 0xff, x);  // (_mm512_sqrt_pd: GCC 12 warns)
    } else if constexpr (kOp == 4) {
      for (int j = 0; j < 8; ++j) a[0] = _mm512_mul_pd(a[0], d);
    } else if constexpr (kOp == 7) {
      for (int j = 0; j < 8; ++j) a[0] = _mm512_div_pd(a[0], d);
    } else if constexpr (kOp == 8) {
      for (int j = 0; j < 8; ++j) a[0] = _mm512_mask_sqrt_pd(a[0], 0xff, a[0]);
    } else if constexpr (kOp == 5) {  // 64-byte loads from the first-level cache
      asm volatile(
          "vmovapd (%0), %%zmm16\n vmovapd 64(%0), %%zmm17\n vmovapd 128(%0), %%zmm18\n"
          "vmovapd 192(%0), %%zmm19\n vmovapd 256(%0), %%zmm20\n vmovapd 320(%0), %%zmm21\n"
          "vmovapd 384(%0), %%zmm22\n vmovapd 448(%0), %%zmm23\n"
          :
          : "r"(init)
          : "xmm16", "xmm17", "xmm18", "xmm19", "xmm20", "xmm21", "xmm22", "xmm23", "memory");
    } else {  // 64-byte stores to the first-level cache
      asm volatile(
          "vmovapd %%zmm16, (%0)\n vmovapd %%zmm17, 64(%0)\n vmovapd %%zmm18, 128(%0)\n"
          "vmovapd %%zmm19, 192(%0)\n vmovapd %%zmm20, 256(%0)\n vmovapd %%zmm21, 320(%0)\n"
          "vmovapd %%zmm22, 384(%0)\n vmovapd %%zmm23, 448(%0)\n"
          :
          : "r"(init)
          : "memory");
    }
  }
  asm volatile("" ::: "memory");  // not a pure function: every call runs
  double sum = 0.0;
  for (int i = 0; i < 8; ++i) {
    _mm512_storeu_pd(init[i], a[i]);
    sum += init[i][0];
  }
  return sum;
}
#endif

void BM_MachineVectorThroughput(benchmark::State& st) {
#if defined(__x86_64__)
  if (sim::detected_simd_level() != sim::SimdLevel::kAvx512) {
    st.SkipWithError("no AVX-512");
    return;
  }
  const int op = static_cast<int>(st.range(0));
  constexpr long kRounds = 1 << 16;
  double (*const run[])(long) = {vector_ops<0>, vector_ops<1>, vector_ops<2>,
                                 vector_ops<3>, vector_ops<4>, vector_ops<5>,
                                 vector_ops<6>, vector_ops<7>, vector_ops<8>};
  for (auto _ : st) benchmark::DoNotOptimize(run[op](kRounds));
  st.counters["ns_per_instruction"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kRounds * 8 * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  const char* names[] = {"vmulpd", "vaddpd", "vdivpd",         "vsqrtpd",        "vmulpd latency",
                         "load",   "store",  "vdivpd latency", "vsqrtpd latency"};
  st.SetLabel(names[op]);
#else
  st.SkipWithError("x86-64 only");
#endif
}
BENCHMARK(BM_MachineVectorThroughput)->ArgName("op")->DenseRange(0, 8);

// Streaming read bandwidth for an array of range(0) KiB (in the caches, or from memory).
void BM_MachineReadBandwidth(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0)) * 1024 / sizeof(double);
  std::vector<double> a(n, 1.0);
  for (auto _ : st) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    for (std::size_t i = 0; i + 8 <= n; i += 8) {
      s0 += a[i];
      s1 += a[i + 1];
      s2 += a[i + 2];
      s3 += a[i + 3];
      s4 += a[i + 4];
      s5 += a[i + 5];
      s6 += a[i + 6];
      s7 += a[i + 7];
    }
    benchmark::DoNotOptimize(s0 + s1 + s2 + s3 + s4 + s5 + s6 + s7);
  }
  st.counters["bytes_per_second"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * static_cast<double>(n * sizeof(double)),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MachineReadBandwidth)->ArgName("KiB")->Arg(32)->Arg(512)->Arg(262144);

#if defined(__x86_64__)
// Memory's read-plus-write rate with the minimum-snap fast path's mix: one array read, another
// written with non-temporal stores (no read of the lines first), 128 MiB each (beyond the
// caches); counts the bytes read plus written.
void BM_MachineStreamCopy(benchmark::State& st) {
  const std::size_t n = std::size_t{128} << 17;  // doubles in 128 MiB
  std::vector<double> a(n, 1.0);
  auto* b = static_cast<double*>(::operator new (n * sizeof(double), std::align_val_t{64}));
  std::fill(b, b + n, 0.0);
  for (auto _ : st) {
    for (std::size_t i = 0; i < n; i += 2)
      _mm_stream_pd(b + i, _mm_mul_pd(_mm_loadu_pd(a.data() + i), _mm_set1_pd(1.5)));
    _mm_sfence();
    benchmark::DoNotOptimize(b[n / 2]);
  }
  st.counters["bytes_per_second"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * static_cast<double>(2 * n * sizeof(double)),
      benchmark::Counter::kIsRate);
  ::operator delete (b, std::align_val_t{64});
}
BENCHMARK(BM_MachineStreamCopy);
#endif

}  // namespace

// Benchmarks of the trajectory module. Headline: BM_MinSnapReference/N, the reference problem
// of trajectory::reference_problem (N pieces of 1 s, rest to rest, minimum snap), solve time
// per piece including the allocation of the result and the extraction of every coefficient;
// BM_MinSnapReferenceBaseline/N runs the previous kernel on the same problems (the ratio of
// the two, same run, is the speed-up).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "../src/trajectory/min_derivative_kernels.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"
#include "flatflight/trajectory/time_allocation.hpp"
#include "min_snap_baseline.hpp"

namespace ft = flatflight::trajectory;

namespace {

void set_per_piece(benchmark::State& state, double pieces) {
  // elapsed / (iterations * pieces * 1e-6): microseconds per piece.
  state.counters["us_per_piece"] = benchmark::Counter(
      pieces * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// N = 10, 100, ..., 10^6, in microseconds.
void sizes_10_to_1e6(benchmark::internal::Benchmark* b) {
  b->RangeMultiplier(10)->Range(10, 1000000)->Unit(benchmark::kMicrosecond);
}

// Solves the reference problem of N pieces with `solve` once per iteration, allocating the
// result each time.
template <class Solve>
void time_reference_solves(benchmark::State& state, int N,
                           const ft::MinimumDerivativeProblem& problem, Solve solve) {
  for (auto _ : state) {
    ft::MinimumDerivativeSolution s = solve(problem);
    benchmark::DoNotOptimize(s.cost);
    benchmark::DoNotOptimize(s.trajectory.coefficients().data());
  }
  set_per_piece(state, N);
}

void BM_MinSnapReference(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  ft::solve_minimum_derivative(problem);  // warm-up: the solver's per-thread workspace
  time_reference_solves(state, N, problem, [](const ft::MinimumDerivativeProblem& p) {
    return ft::solve_minimum_derivative(p);
  });
}
BENCHMARK(BM_MinSnapReference)->Apply(sizes_10_to_1e6);

// The previous kernel (bench/min_snap_baseline.cpp: one elimination chain), same problems,
// same allocation; it must give the same cost.
void BM_MinSnapReferenceBaseline(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  const double J = ft::solve_minimum_derivative(problem).cost;
  if (std::abs(flatflight::bench::solve_min_snap_baseline(problem).cost - J) > 1e-12 * J) {
    state.SkipWithError("the baseline disagrees with the solver");
    return;
  }
  time_reference_solves(state, N, problem, flatflight::bench::solve_min_snap_baseline);
}
BENCHMARK(BM_MinSnapReferenceBaseline)->Apply(sizes_10_to_1e6);

// Where the time goes: the fast path into reused storage (no allocation), stopped after the
// elimination (stage 0), after the back substitution without output (1), or complete (2).
void BM_MinSnapStages(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const auto stages = static_cast<ft::detail::SnapStages>(state.range(1));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  ft::MinimumDerivativeSolution s;
  ft::detail::profile_min_snap(problem, s, stages);
  for (auto _ : state) {
    ft::detail::profile_min_snap(problem, s, stages);
    benchmark::DoNotOptimize(s.cost);
  }
  set_per_piece(state, N);
}
BENCHMARK(BM_MinSnapStages)
    ->ArgsProduct({{1000, 1000000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// The fast path compiled for each instruction set the processor has (0 portable, 1 AVX2,
// 2 AVX-512), reused storage, N = 1000.
void BM_MinSnapIsa(benchmark::State& state) {
  const auto isa = static_cast<ft::detail::SnapIsa>(state.range(0) + 1);
  if (!ft::detail::snap_isa_supported(isa)) {
    state.SkipWithError("not supported by this processor");
    return;
  }
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(1000);
  ft::MinimumDerivativeSolution s;
  ft::detail::set_snap_isa(isa);
  for (auto _ : state) {
    ft::solve_minimum_derivative(problem, {}, s);
    benchmark::DoNotOptimize(s.cost);
  }
  ft::detail::set_snap_isa(ft::detail::SnapIsa::automatic);
  set_per_piece(state, 1000);
}
BENCHMARK(BM_MinSnapIsa)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// Same problem, durations log-uniform in [0.2, 5] s.
void BM_MinSnapNonUniform(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(std::log(0.2), std::log(5.0));
  std::vector<double> T(N);
  for (double& t : T) t = std::exp(u(gen));
  problem.set_durations(T);
  ft::solve_minimum_derivative(problem);  // warm-up
  for (auto _ : state) {
    ft::MinimumDerivativeSolution s = ft::solve_minimum_derivative(problem);
    benchmark::DoNotOptimize(s.cost);
  }
  set_per_piece(state, N);
}
BENCHMARK(BM_MinSnapNonUniform)->Apply(sizes_10_to_1e6);

// Re-solving into the same solution object (no allocation at all: time allocation's loop).
void BM_MinSnapReferenceReuse(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  ft::MinimumDerivativeSolution s;
  for (auto _ : state) {
    ft::solve_minimum_derivative(problem, {}, s);
    benchmark::DoNotOptimize(s.cost);
  }
  set_per_piece(state, N);
}
BENCHMARK(BM_MinSnapReferenceReuse)
    ->Arg(1000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond);

// With the duration gradient (what time allocation pays per solve).
void BM_MinSnapWithGradient(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  ft::MinimumDerivativeSolution s;
  for (auto _ : state) {
    ft::solve_minimum_derivative(problem, {.duration_gradient = true}, s);
    benchmark::DoNotOptimize(s.cost);
  }
  set_per_piece(state, N);
}
BENCHMARK(BM_MinSnapWithGradient)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The general kernel (a fixed acceleration at one interior waypoint: the window manoeuvre).
void BM_MinSnapGeneralPattern(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  problem.fix(N / 2, 2, Eigen::Vector3d(0.0, 0.0, 5.0));
  for (auto _ : state) {
    ft::MinimumDerivativeSolution s = ft::solve_minimum_derivative(problem);
    benchmark::DoNotOptimize(s.cost);
  }
  set_per_piece(state, N);
}
BENCHMARK(BM_MinSnapGeneralPattern)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_TimeAllocationTimeWeighted(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(N);
  int iterations = 0;
  for (auto _ : state) {
    const ft::TimeAllocationResult r = ft::optimize_durations(problem, 1e4);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["bfgs_iterations"] = iterations;
}
BENCHMARK(BM_TimeAllocationTimeWeighted)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_PiecewiseEvaluate(benchmark::State& state) {
  const ft::MinimumDerivativeProblem problem = ft::reference_problem(1000);
  const ft::PiecewisePolynomial p = ft::solve_minimum_derivative(problem).trajectory;
  double out[3];
  double t = 0.0;
  for (auto _ : state) {
    p.evaluate(t, 1, out);
    benchmark::DoNotOptimize(out);
    t += 0.37;
    if (t > 1000.0) t = 0.0;
  }
}
BENCHMARK(BM_PiecewiseEvaluate);

}  // namespace

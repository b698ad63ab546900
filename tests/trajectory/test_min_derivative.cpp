#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../src/trajectory/min_derivative_kernels.hpp"
#include "dense_reference.hpp"
#include "flatflight/error.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace ft = flatflight::trajectory;
namespace fd = flatflight::trajectory::detail;

namespace {

// The instruction sets of the minimum-snap fast path that this processor runs.
std::vector<fd::SnapIsa> supported_isas() {
  std::vector<fd::SnapIsa> isas;
  for (const auto isa : {fd::SnapIsa::portable, fd::SnapIsa::avx2, fd::SnapIsa::avx512})
    if (fd::snap_isa_supported(isa)) isas.push_back(isa);
  return isas;
}

// Forces one instruction set for a scope.
struct ForcedIsa {
  explicit ForcedIsa(fd::SnapIsa isa) { fd::set_snap_isa(isa); }
  ~ForcedIsa() { fd::set_snap_isa(fd::SnapIsa::automatic); }
};

Eigen::MatrixXd random_waypoints(std::mt19937& gen, int dimension, int count) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  Eigen::MatrixXd w(dimension, count);
  for (int j = 0; j < count; ++j)
    for (int d = 0; d < dimension; ++d) w(d, j) = u(gen);
  return w;
}

std::vector<double> random_durations(std::mt19937& gen, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  std::vector<double> T(n);
  for (double& t : T) t = std::exp(u(gen));
  return T;
}

// Random fixed/free pattern; per-axis patterns when `per_axis`, else one shared by the axes.
void randomise_pattern(std::mt19937& gen, ft::MinimumDerivativeProblem& p, bool per_axis) {
  std::bernoulli_distribution fix_position(0.8), fix_derivative(0.4);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int j = 0; j < p.waypoint_count(); ++j)
    for (int r = 0; r < p.order(); ++r) {
      bool fixed = r == 0 ? fix_position(gen) : fix_derivative(gen);
      for (int d = 0; d < p.dimension(); ++d) {
        if (per_axis && d > 0) fixed = r == 0 ? fix_position(gen) : fix_derivative(gen);
        if (fixed) {
          if (r > 0)
            p.fix(j, r, d, u(gen));
          else
            p.fix(j, 0, d, p.value(j, 0, d) == 0.0 ? u(gen) : p.value(j, 0, d));
        } else {
          p.set_free(j, r, d);
        }
      }
    }
}

// Compares the solver with the dense KKT reference, axis by axis.
void expect_matches_dense(const ft::MinimumDerivativeProblem& p, double cost_tolerance,
                          int* unique_cases, int* singular_cases) {
  std::vector<std::optional<dense_reference::AxisSolution>> ref;
  bool unique = true;
  for (int d = 0; d < p.dimension(); ++d) {
    ref.push_back(dense_reference::solve_axis(p, d));
    unique = unique && ref.back().has_value();
  }
  if (!unique) {
    ++*singular_cases;
    EXPECT_THROW(ft::solve_minimum_derivative(p), flatflight::InputError);
    return;
  }
  ++*unique_cases;
  // Round-off floor for optima of (nearly) zero cost: the cost of unit motions.
  double floor = 0.0;
  for (double T : p.durations()) floor += 1e-12 * 25.0 * std::pow(T, 1 - 2 * p.order());
  const ft::MinimumDerivativeSolution s = ft::solve_minimum_derivative(p);
  ASSERT_EQ(s.trajectory.degree(), 2 * p.order() - 1);
  double total = 0.0;
  for (int d = 0; d < p.dimension(); ++d) {
    const double J = static_cast<double>(ref[d]->cost);
    total += J;
    EXPECT_LE(std::abs(s.cost_per_axis[d] - J), cost_tolerance * J + floor)
        << "axis " << d << " order " << p.order() << " pieces " << p.piece_count();
    // Same curve: compare positions at a few times, relative to the waypoint scale.
    for (int i = 0; i < p.piece_count(); ++i)
      for (double f : {0.25, 0.5, 1.0}) {
        const double T = p.durations()[i], tau = f * T;
        double ref_value = 0.0;
        for (int m = 2 * p.order() - 1; m >= 0; --m)
          ref_value = ref_value * tau + ref[d]->coefficients[i * 2 * p.order() + m];
        const double value = s.trajectory.evaluate(s.trajectory.start_time(i) + tau, 0)[d];
        EXPECT_NEAR(value, ref_value, 1e-7 * (1.0 + std::abs(ref_value)));
      }
  }
  EXPECT_LE(std::abs(s.cost - total), cost_tolerance * total + floor);
  // The cost the solver reports is the cost of the polynomials it returns.
  EXPECT_LE(std::abs(ft::trajectory_cost(s.trajectory, p.order()) - s.cost), 1e-9 * s.cost + floor);
}

TEST(MinimumDerivative, MatchesDenseKktOnRandomPatternsAndDurations) {
  std::mt19937 gen(7);
  int unique = 0, singular = 0;
  for (int trial = 0; trial < 90; ++trial) {
    const int K = 2 + trial % 3;
    const int N = 1 + (trial / 3) % 6;
    const bool per_axis = trial % 2 == 1;
    ft::MinimumDerivativeProblem p(K, random_waypoints(gen, 3, N + 1),
                                   random_durations(gen, N, 0.3, 3.0));
    if (trial >= 6) randomise_pattern(gen, p, per_axis);
    expect_matches_dense(p, 1e-10, &unique, &singular);
  }
  // The generator produced both kinds of case, so both branches were exercised.
  EXPECT_GT(unique, 60);
  EXPECT_GT(singular, 0);
}

TEST(MinimumDerivative, MatchesDenseKktAcrossDurationScales) {
  std::mt19937 gen(11);
  int unique = 0, singular = 0;
  for (double scale : {1e-3, 1e-1, 1e1, 1e3}) {
    for (int K = 2; K <= 4; ++K) {
      ft::MinimumDerivativeProblem p(K, random_waypoints(gen, 3, 6),
                                     random_durations(gen, 5, 0.5 * scale, 2.0 * scale));
      expect_matches_dense(p, 1e-10, &unique, &singular);
      randomise_pattern(gen, p, false);
      p.fix(0, 1, Eigen::VectorXd::Constant(3, 0.1 / scale));  // keep it determined
      p.fix(0, 0, Eigen::VectorXd::Constant(3, 1.0));
      expect_matches_dense(p, 1e-10, &unique, &singular);
    }
  }
  EXPECT_EQ(singular, 0);
}

TEST(MinimumDerivative, ReferenceProblemCosts) {
  // 13 significant digits (half a unit in the 13th), on every instruction set; J(10) is also
  // the dense KKT reference's 3.7616921935425432e+06.
  for (const auto isa : supported_isas()) {
    const ForcedIsa forced(isa);
    const long fallbacks = fd::min_snap_fallbacks();
    EXPECT_NEAR(ft::solve_minimum_derivative(ft::reference_problem(10)).cost, 3.7616921935425e+06,
                0.5e-6);
    EXPECT_NEAR(ft::solve_minimum_derivative(ft::reference_problem(1000)).cost, 8.1870268977504e+07,
                0.5e-5);
    EXPECT_EQ(fd::min_snap_fallbacks(), fallbacks);
  }
  const auto s10 = ft::solve_minimum_derivative(ft::reference_problem(10));
  EXPECT_NEAR(s10.cost, 3.761692193543e+06, 1e-11 * 3.761692193543e+06);
  const auto s1000 = ft::solve_minimum_derivative(ft::reference_problem(1000));
  EXPECT_NEAR(s1000.cost, 8.187026897750e+07, 1e-11 * 8.187026897750e+07);
  // The general kernel (the standard fast path switched off by a no-op re-fix) agrees.
  ft::MinimumDerivativeProblem p = ft::reference_problem(1000);
  p.set_free(500, 1);
  p.fix(500, 1, s1000.trajectory.evaluate(500.0, 1));
  ASSERT_FALSE(p.standard_pattern());
  EXPECT_NEAR(ft::solve_minimum_derivative(p).cost, s1000.cost, 1e-10 * s1000.cost);
}

TEST(MinimumDerivative, ScalingDurationsScalesTheCostExactly) {
  // J(alpha T) = alpha^(1 - 2k) J(T): the same curve traversed alpha times slower.
  const auto base = ft::solve_minimum_derivative(ft::reference_problem(10)).cost;
  for (double alpha : {1e-3, 1e3}) {
    ft::MinimumDerivativeProblem p = ft::reference_problem(10);
    p.set_durations(std::vector<double>(10, alpha));
    const double J = ft::solve_minimum_derivative(p).cost;
    EXPECT_NEAR(J * std::pow(alpha, 7), base, 1e-12 * base);
  }
}

TEST(MinimumDerivative, FreeWaypointsAreSmoothThrough2kMinus2) {
  std::mt19937 gen(5);
  for (int K = 2; K <= 4; ++K) {
    const int N = 7;
    ft::MinimumDerivativeProblem p(K, random_waypoints(gen, 3, N + 1),
                                   random_durations(gen, N, 0.2, 5.0));
    p.fix(3, 2 % K, Eigen::VectorXd::Constant(3, 0.5));  // a window-like fixed derivative
    const auto s = ft::solve_minimum_derivative(p);
    for (int j = 1; j < N; ++j) {
      const double t = s.trajectory.start_time(j);
      for (int r = 0; r <= 2 * K - 2; ++r) {
        double left[3], right[3];
        const int i = j - 1;
        // Left limit: piece j-1 at its end; right: piece j at its start.
        const ft::PiecewisePolynomial dl = s.trajectory.derivative(r);
        for (int d = 0; d < 3; ++d) {
          double v = 0.0;
          for (int m = dl.degree(); m >= 0; --m) v = v * p.durations()[i] + dl.coefficient(i, d, m);
          left[d] = v;
          right[d] = dl.coefficient(j, d, 0);
        }
        double scale = 1.0;
        for (int d = 0; d < 3; ++d) scale = std::max(scale, std::abs(left[d]));
        const bool free_here = j != 3 || r < 2 % K;
        if (r < K || free_here) {
          for (int d = 0; d < 3; ++d) {
            EXPECT_NEAR(left[d], right[d], 1e-9 * scale) << "K=" << K << " j=" << j << " r=" << r;
          }
        }
        (void)t;
      }
    }
  }
}

// 10^6 pieces (the fast path's streamed stores), on every instruction set: waypoints to 1e-12
// of the problem's scale (|coordinates| <= 10 m).
TEST(MinimumDerivative, MillionPiecesKeepWaypointsExact) {
  const int N = 1000000;
  const ft::MinimumDerivativeProblem p = ft::reference_problem(N);
  for (const auto isa : supported_isas()) {
    const ForcedIsa forced(isa);
    const long fallbacks = fd::min_snap_fallbacks();
    const auto s = ft::solve_minimum_derivative(p);
    EXPECT_EQ(fd::min_snap_fallbacks(), fallbacks);
    double worst = 0.0, worst_velocity_jump = 0.0;
    const auto& c = s.trajectory.coefficients();
    for (int i = 0; i < N; ++i)
      for (int d = 0; d < 3; ++d) {
        const double* ci = c.data() + (static_cast<std::size_t>(i) * 3 + d) * 8;
        double end = 0.0, velocity = 0.0;
        for (int m = 7; m >= 0; --m) end = end + ci[m];  // tau = T = 1
        for (int m = 7; m >= 1; --m) velocity += m * ci[m];
        worst = std::max(worst, std::abs(end - p.value(i + 1, 0, d)));
        worst = std::max(worst, std::abs(ci[0] - p.value(i, 0, d)));
        const double next_velocity =
            i + 1 < N ? c[(static_cast<std::size_t>(i + 1) * 3 + d) * 8 + 1] : 0.0;
        worst_velocity_jump = std::max(worst_velocity_jump, std::abs(velocity - next_velocity));
      }
    EXPECT_LT(worst, 1e-12 * 10.0) << static_cast<int>(isa);
    EXPECT_LT(worst_velocity_jump, 1e-9);
    EXPECT_TRUE(std::isfinite(s.cost));
  }
}

// Beyond the caches the fast path carries each waypoint's position in its elimination record
// for groups of up to 3 axes (4 read them again): 1, 2 and 5 axes (groups of 4 + 1), every
// instruction set, against the waypoints themselves and the portable path (never streamed).
TEST(MinimumDerivative, StreamedPathsKeepWaypointsForEveryGroupSize) {
  std::mt19937 gen(23);
  for (const int D : {1, 2, 5}) {
    const int N = 70000;  // N (D + 3) 64 bytes > 16 MiB: streamed
    const ft::MinimumDerivativeProblem p(4, random_waypoints(gen, D, N + 1),
                                         std::vector<double>(N, 1.0));
    ft::MinimumDerivativeSolution portable;
    {
      const ForcedIsa forced(fd::SnapIsa::portable);
      portable = ft::solve_minimum_derivative(p);
    }
    for (const auto isa : supported_isas()) {
      const ForcedIsa forced(isa);
      const long fallbacks = fd::min_snap_fallbacks();
      const auto s = ft::solve_minimum_derivative(p);
      EXPECT_EQ(fd::min_snap_fallbacks(), fallbacks);
      EXPECT_LE(std::abs(s.cost - portable.cost), 1e-13 * portable.cost) << D;
      double worst = 0.0;
      const auto& c = s.trajectory.coefficients();
      for (int i = 0; i < N; ++i)
        for (int d = 0; d < D; ++d) {
          const double* ci = c.data() + (static_cast<std::size_t>(i) * D + d) * 8;
          double end = 0.0;
          for (int m = 7; m >= 0; --m) end = end + ci[m];  // tau = T = 1
          worst = std::max(worst, std::abs(end - p.value(i + 1, 0, d)));
          worst = std::max(worst, std::abs(ci[0] - p.value(i, 0, d)));
        }
      EXPECT_LT(worst, 1e-12 * 10.0) << "D " << D << " isa " << static_cast<int>(isa);
    }
  }
}

TEST(MinimumDerivative, RejectsBadInputAndUnderdeterminedProblems) {
  using flatflight::InputError;
  Eigen::MatrixXd w(3, 3);
  w.setRandom();
  EXPECT_THROW(ft::MinimumDerivativeProblem(5, w, {1.0, 1.0}), InputError);
  EXPECT_THROW(ft::MinimumDerivativeProblem(4, w, {1.0}), InputError);
  EXPECT_THROW(ft::MinimumDerivativeProblem(4, w, {1.0, 0.0}), InputError);
  EXPECT_THROW(ft::MinimumDerivativeProblem(4, w, {1.0, NAN}), InputError);
  Eigen::MatrixXd bad = w;
  bad(1, 1) = NAN;
  EXPECT_THROW(ft::MinimumDerivativeProblem(4, bad, {1.0, 1.0}), InputError);
  ft::MinimumDerivativeProblem p(4, w, {1.0, 1.0});
  EXPECT_THROW(p.fix(0, 4, 0, 1.0), InputError);
  EXPECT_THROW(p.fix(0, 1, 0, INFINITY), InputError);
  // Everything but positions free: a single cubic fits three points only if ... it does not
  // in general, but any polynomial of degree < 4 through 3 points is a one-parameter family.
  for (int j = 0; j < 3; ++j)
    for (int r = 1; r < 4; ++r) p.set_free(j, r);
  EXPECT_THROW(ft::solve_minimum_derivative(p), InputError);
}

}  // namespace

namespace {

// Optimality certificate for mixed durations (adjacent ratios up to 100 here): at free
// waypoints the Euler-Lagrange conditions make derivatives 0..2k-2 continuous; a solver that
// lost the long pieces to round-off would show jumps in derivatives 4..6.
TEST(MinimumDerivative, MixedDurationsStayOptimal) {
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> w(-5.0, 5.0);
  for (double scale : {1e-3, 1.0, 1e3}) {
    const int N = 30;
    Eigen::MatrixXd W(3, N + 1);
    for (int j = 0; j <= N; ++j)
      for (int d = 0; d < 3; ++d) W(d, j) = w(gen);
    const ft::MinimumDerivativeProblem p(4, W, random_durations(gen, N, 0.1 * scale, 10.0 * scale));
    const auto s = ft::solve_minimum_derivative(p);
    const auto& T = p.durations();
    for (int r = 1; r <= 6; ++r) {
      const ft::PiecewisePolynomial dr = s.trajectory.derivative(r);
      for (int j = 1; j < N; ++j)
        for (int d = 0; d < 3; ++d) {
          double left = 0.0;
          for (int m = dr.degree(); m >= 0; --m)
            left = left * T[j - 1] + dr.coefficient(j - 1, d, m);
          const double right = dr.coefficient(j, d, 0);
          // Natural size of an r-th derivative next to the shorter piece.
          const double size = 10.0 / std::pow(std::min(T[j - 1], T[j]), r);
          EXPECT_LT(std::abs(left - right), 1e-7 * size) << "scale " << scale << " r " << r;
        }
    }
  }
}

// The hot path (minimum snap, 3 axes, standard pattern) and the generic-dimension kernel
// (taken when the duration gradient is asked for) are separate code: they must agree.
TEST(MinimumDerivative, FastPathAgreesWithGenericKernel) {
  ft::MinimumDerivativeProblem p = ft::reference_problem(200);
  std::mt19937 gen(4);
  p.set_durations(random_durations(gen, 200, 0.2, 5.0));
  p.fix(0, 1, Eigen::Vector3d(1.0, -2.0, 0.5));  // non-zero end derivatives too
  p.fix(200, 3, Eigen::Vector3d(0.3, 0.0, -0.1));
  ASSERT_TRUE(p.standard_pattern());
  const auto fast = ft::solve_minimum_derivative(p);
  const auto generic = ft::solve_minimum_derivative(p, {.duration_gradient = true});
  EXPECT_NEAR(fast.cost, generic.cost, 1e-12 * generic.cost);
  const auto a = fast.trajectory.coefficients(), b = generic.trajectory.coefficients();
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0, size = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    worst = std::max(worst, std::abs(a[k] - b[k]));
    size = std::max(size, std::abs(b[k]));
  }
  EXPECT_LT(worst, 1e-10 * size);
}

}  // namespace

namespace {

// Durations 1e-3 .. 1e3 s in one problem (a geometric progression over 13 pieces). The
// certificate is independent of the global sweep: holding the solution's derivatives at
// waypoints j-1 and j+1, the two-piece problem around waypoint j (solved by the generic
// kernel) must give back the solution's derivatives at j. The problem is convex, so
// stationarity in every block is global optimality.
TEST(MinimumDerivative, SixDecadesInOneProblemIsOptimalBlockByBlock) {
  const int n = 13;
  std::vector<double> T;
  for (int i = 0; i < n; ++i) T.push_back(std::pow(10.0, -3.0 + 6.0 * i / (n - 1)));
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  Eigen::MatrixXd P(3, n + 1);
  for (int j = 0; j <= n; ++j)
    for (int d = 0; d < 3; ++d) P(d, j) = u(gen);
  const ft::MinimumDerivativeProblem p(4, P, T);
  const auto s = ft::solve_minimum_derivative(p);
  const auto derivative_at = [&](int j, int r, int d) {
    const ft::PiecewisePolynomial dr = s.trajectory.derivative(r);
    if (j < n) return dr.coefficient(j, d, 0);
    double v = 0.0;
    for (int m = dr.degree(); m >= 0; --m) v = v * T[n - 1] + dr.coefficient(n - 1, d, m);
    return v;
  };
  for (int j = 1; j < n; ++j) {
    Eigen::MatrixXd Q(3, 3);
    Q << P.col(j - 1), P.col(j), P.col(j + 1);
    ft::MinimumDerivativeProblem local(4, Q, {T[j - 1], T[j]});
    for (int r = 1; r < 4; ++r)
      for (int d = 0; d < 3; ++d) {
        local.fix(0, r, d, derivative_at(j - 1, r, d));
        local.fix(2, r, d, derivative_at(j + 1, r, d));
      }
    const auto ls = ft::solve_minimum_derivative(local, {.duration_gradient = true});
    for (int r = 1; r < 4; ++r)
      for (int d = 0; d < 3; ++d) {
        const double mine = derivative_at(j, r, d);
        const double optimal = ls.trajectory.derivative(r).coefficient(1, d, 0);
        EXPECT_NEAR(mine, optimal, 1e-9 * std::abs(optimal)) << "waypoint " << j << " r " << r;
      }
  }
}

}  // namespace

namespace {

// Waypoints in [-5, 5]^D, durations log-uniform over two decades (0.1 .. 10 s, both ends
// taken), the end derivatives fixed to non-zero values: the standard pattern.
ft::MinimumDerivativeProblem two_decade_problem(std::mt19937& gen, int dimension, int pieces) {
  std::vector<double> T = random_durations(gen, pieces, 0.1, 10.0);
  if (pieces >= 2) {
    T[0] = 0.1;
    T[pieces - 1] = 10.0;
  }
  ft::MinimumDerivativeProblem p(4, random_waypoints(gen, dimension, pieces + 1), T);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const int j : {0, pieces})
    for (int r = 1; r < 4; ++r)
      for (int d = 0; d < dimension; ++d)
        p.fix(j, r, d, u(gen) / std::pow(T[j == 0 ? 0 : pieces - 1], r));
  return p;
}

// The fast path's edge cases against the dense KKT reference, on every instruction set: the
// two chains meet at N / 2, so N = 1, 2, 3 leave one or both chains without a step and odd N
// give the right chain one step more; 2 and 3 axes fill part of a 4-lane half, 4 all of it,
// 5 two groups.
TEST(MinimumDerivative, FastPathMatchesDenseKktForEverySizeAndInstructionSet) {
  for (const auto isa : supported_isas()) {
    const ForcedIsa forced(isa);
    std::mt19937 gen(13);
    int unique = 0, singular = 0;
    const long fallbacks = fd::min_snap_fallbacks();
    for (int D = 2; D <= 5; ++D)
      for (int N = 1; N <= 9; ++N) {
        const ft::MinimumDerivativeProblem p = two_decade_problem(gen, D, N);
        ASSERT_TRUE(p.standard_pattern());
        SCOPED_TRACE("isa " + std::to_string(static_cast<int>(isa)) + " D " + std::to_string(D) +
                     " N " + std::to_string(N));
        expect_matches_dense(p, 1e-10, &unique, &singular);
      }
    EXPECT_EQ(singular, 0);
    EXPECT_EQ(fd::min_snap_fallbacks(), fallbacks);  // the fast path answered every one
  }
}

// The AVX-512 and AVX2 paths against the portable one (no FMA): the same numbers within
// rounding, amplified at most as the problem's conditioning amplifies it (the Cholesky kernel,
// an independent computation, is the yardstick: it differs from them as much).
TEST(MinimumDerivative, InstructionSetsAgreeToRounding) {
  std::mt19937 gen(17);
  struct Case {
    ft::MinimumDerivativeProblem problem;
    // Tolerances, relative to the cost and to the positions' size, max(10 m, |p(t)|) (next to
    // a short piece a long one swings out to thousands of metres).
    double cost, position;
  };
  std::vector<Case> cases;
  cases.push_back({ft::reference_problem(1000), 1e-14, 1e-13});
  {
    ft::MinimumDerivativeProblem p(4, random_waypoints(gen, 5, 2002),
                                   random_durations(gen, 2001, 0.5, 2.0));
    cases.push_back({p, 1e-13, 1e-11});
  }
  // Adjacent durations up to 100 apart: double precision holds the positions to ~1e-7 here,
  // whichever kernel computes them.
  cases.push_back({two_decade_problem(gen, 3, 2000), 1e-12, 1e-6});
  for (const Case& c : cases) {
    const ft::MinimumDerivativeProblem& p = c.problem;
    ft::MinimumDerivativeSolution portable;
    {
      const ForcedIsa forced(fd::SnapIsa::portable);
      portable = ft::solve_minimum_derivative(p);
    }
    const auto cholesky = ft::solve_minimum_derivative(p, {.duration_gradient = true});
    for (const auto isa : supported_isas()) {
      const ForcedIsa forced(isa);
      const auto s = ft::solve_minimum_derivative(p);
      EXPECT_LE(std::abs(s.cost - portable.cost), c.cost * portable.cost) << static_cast<int>(isa);
      double worst = 0.0, yardstick = 0.0;
      for (int i = 0; i < p.piece_count(); ++i)
        for (const double f : {0.0, 0.3, 0.7}) {
          const double t = s.trajectory.start_time(i) + f * p.durations()[i];
          const Eigen::VectorXd a = s.trajectory.evaluate(t), b = portable.trajectory.evaluate(t);
          const double size = std::max(10.0, b.cwiseAbs().maxCoeff());
          worst = std::max(worst, (a - b).cwiseAbs().maxCoeff() / size);
          yardstick = std::max(yardstick,
                               (cholesky.trajectory.evaluate(t) - b).cwiseAbs().maxCoeff() / size);
        }
      EXPECT_LE(worst, c.position) << static_cast<int>(isa);
      EXPECT_LE(worst, 4.0 * yardstick + 1e-15) << static_cast<int>(isa);
      std::printf("isa %d, %d pieces, %d axes: cost %.1e, positions %.1e (Cholesky %.1e)\n",
                  static_cast<int>(isa), p.piece_count(), p.dimension(),
                  std::abs(s.cost - portable.cost) / portable.cost, worst, yardstick);
    }
  }
}

}  // namespace

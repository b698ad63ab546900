// The minimum-snap kernel the library used before the two-chain elimination, kept unchanged
// so that bench_trajectory.cpp measures the new one against it in the same run: one forward
// chain over the waypoints (the three axes side by side in a 4-lane vector), the backward
// sweep fused with the output. Not part of the library.
#include "min_snap_baseline.hpp"

#include <algorithm>
#include <vector>

#include "../src/trajectory/hermite_tables.hpp"
#include "../src/trajectory/piecewise_polynomial_access.hpp"
#include "flatflight/error.hpp"

namespace flatflight::bench {
namespace {

using namespace flatflight::trajectory;
using trajectory::detail::DefaultInitAllocator;
using trajectory::detail::Tables;

[[noreturn]] void throw_singular() {
  throw InputError("durations", "the baseline kernel lost positivity");
}

// Minimum snap (K = 4), three axes, standard pattern: the hot path. Same algebra as
// solve_standard_generic with every block written out in powers of 1/T, the 3 x 3 Schur
// complements inverted in closed form (adjugate / determinant), the axes of each unknown
// kept side by side, and the backward sweep fused with the coefficient and cost output.
// Always inlined into a plain and an AVX2+FMA instantiation below.
// The vector helpers below are always inlined and never cross a call boundary, so the
// AVX-argument ABI note of -Wpsabi does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"  // whole file: GCC reports it at the end of the unit

// The three axes of one unknown side by side in a 4-lane vector (lane 3 unused, kept 0).
typedef double v4 __attribute__((vector_size(32), aligned(32)));
typedef long long m4 __attribute__((vector_size(32)));
// Two-vector shuffle: GCC's __builtin_shuffle, clang's __builtin_shufflevector.
#if defined(__clang__)
#define FF_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shufflevector(a, b, i0, i1, i2, i3)
#else
#define FF_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shuffle(a, b, m4{i0, i1, i2, i3})
#endif

struct alignas(32) SnapRecord {
  v4 z[3];         // S_j^-1 y_j, then u_j: [derivative 1..3] x axes
  double G[3][3];  // S_j^-1 Q_j (unknowns of waypoint j against those of j+1)
  double pad;
};

[[gnu::always_inline]] inline void snap3_kernel(int N, const double* __restrict durations,
                                                const double* __restrict values,
                                                double* __restrict coefficients,
                                                SnapRecord* __restrict records,
                                                double* __restrict cost_per_axis) {
  using Tab = Tables<4>;
  constexpr auto& H = Tab::H;
  // values: (j * 4 + r) * 3 + d.
  // Always inlined too: a lambda is a function of its own, compiled for the default target,
  // and returning a 32-byte vector from it into the AVX2 instantiation mixes two ABIs (clang
  // then loses lane 2, the z axis, when it does not inline the lambda, e.g. at -O1).
  const auto x = [&](int j, int r) __attribute__((always_inline)) {
    const double* v = values + (j * 4 + r) * 3;
    return v4{v[0], v[1], v[2], 0.0};
  };
  v4 cost = {0.0, 0.0, 0.0, 0.0};

  // Forward sweep over interior waypoints j = 1..N-1 (record j-1).
  double wl[8];  // powers of 1/T of the left piece: wl[e] = T^-e
  {
    const double iT = 1.0 / durations[0];
    wl[0] = 1.0;
    for (int e = 1; e < 8; ++e) wl[e] = wl[e - 1] * iT;
  }
  v4 p_prev = x(0, 0), p_here = N > 0 ? x(1, 0) : p_prev;
  // Carried from the previous interior waypoint: cross block, adj(S) Q, 1/det(S), z.
  double Qp[3][3] = {}, Wp[3][3] = {}, idp = 0.0;
  v4 zp[3] = {};
  for (int j = 1; j < N; ++j) {
    double wr[8];
    const double iT = 1.0 / durations[j];
    wr[0] = 1.0;
    for (int e = 1; e < 8; ++e) wr[e] = wr[e - 1] * iT;
    const v4 p_next = x(j + 1, 0);
    // S = R_left + P_right on the unknowns (derivatives 1..3): Hermite blocks, entry (r, s)
    // = H T^(r + s - 7).
    double S[3][3];
    for (int r = 1; r < 4; ++r)
      for (int c = r; c < 4; ++c)
        S[r - 1][c - 1] = H[4 + r][4 + c] * wl[7 - r - c] + H[r][c] * wr[7 - r - c];
    // Right-hand side: fixed positions of waypoints j-1, j, j+1 (and the ends' derivatives).
    v4 b[3];
    for (int r = 1; r < 4; ++r) {
      const double own = H[4 + r][4] * wl[7 - r] + H[r][0] * wr[7 - r];
      const double left = H[0][4 + r] * wl[7 - r];
      const double right = H[r][4] * wr[7 - r];
      b[r - 1] = -(own * p_here + left * p_prev + right * p_next);
    }
    if (j == 1)
      for (int r = 1; r < 4; ++r)
        for (int c = 1; c < 4; ++c) b[r - 1] -= (H[c][4 + r] * wl[7 - r - c]) * x(0, c);
    if (j == N - 1)
      for (int r = 1; r < 4; ++r)
        for (int c = 1; c < 4; ++c) b[r - 1] -= (H[r][4 + c] * wr[7 - r - c]) * x(N, c);
    if (j > 1) {
      // Schur complement of the previous waypoint through piece j-1 (whose cross block Qp
      // this is): S -= Qp^T S_prev^-1 Qp = idp * Qp^T Wp, b -= Qp^T z_prev. The 1/det of the
      // previous step is applied last, so the division is off the recursion's critical path.
      for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c)
          S[r][c] -= idp * (Qp[0][r] * Wp[0][c] + Qp[1][r] * Wp[1][c] + Qp[2][r] * Wp[2][c]);
      for (int r = 0; r < 3; ++r) b[r] -= Qp[0][r] * zp[0] + Qp[1][r] * zp[1] + Qp[2][r] * zp[2];
    }
    // Closed-form inverse of the symmetric S (upper triangle filled): adjugate / determinant.
    const double a = S[0][0], bb = S[0][1], c = S[0][2], e = S[1][1], f = S[1][2], g = S[2][2];
    const double A00 = e * g - f * f, A01 = c * f - bb * g, A02 = bb * f - c * e;
    const double A11 = a * g - c * c, A12 = bb * c - a * f, A22 = a * e - bb * bb;
    const double det = a * A00 + bb * A01 + c * A02;
    if (!(det > 0.0) || !(A00 > 0.0) || !std::isfinite(det)) throw_singular();
    const double id = 1.0 / det;
    const double adj[3][3] = {{A00, A01, A02}, {A01, A11, A12}, {A02, A12, A22}};
    SnapRecord& rec = records[j - 1];
    for (int r = 0; r < 3; ++r)
      zp[r] = rec.z[r] = (adj[r][0] * b[0] + adj[r][1] * b[1] + adj[r][2] * b[2]) * id;
    if (j < N - 1) {
      // Q of the right piece (r at j, cc at j+1); W = adj(S) Q; G = S^-1 Q = W / det.
      for (int r = 1; r < 4; ++r)
        for (int cc = 1; cc < 4; ++cc) Qp[r - 1][cc - 1] = H[r][4 + cc] * wr[7 - r - cc];
      for (int r = 0; r < 3; ++r)
        for (int cc = 0; cc < 3; ++cc) {
          Wp[r][cc] = adj[r][0] * Qp[0][cc] + adj[r][1] * Qp[1][cc] + adj[r][2] * Qp[2][cc];
          rec.G[r][cc] = Wp[r][cc] * id;
        }
      idp = id;
    }
    for (int k = 0; k < 8; ++k) wl[k] = wr[k];
    p_prev = p_here;
    p_here = p_next;
  }

  // Backward sweep fused with the output: u_j = z_j - G_j u_{j+1}, then piece j.
  v4 ub[3], pb = x(N, 0);  // state at the end of piece i (waypoint i+1)
  for (int r = 1; r < 4; ++r) ub[r - 1] = x(N, r);
  for (int i = N - 1; i >= 0; --i) {
    v4 ua[3];
    const v4 pa = x(i, 0);
    if (i == 0) {
      for (int r = 1; r < 4; ++r) ua[r - 1] = x(0, r);
    } else {
      SnapRecord& rec = records[i - 1];
      if (i + 1 <= N - 1)
        for (int r = 0; r < 3; ++r)
          rec.z[r] -= rec.G[r][0] * ub[0] + rec.G[r][1] * ub[1] + rec.G[r][2] * ub[2];
      for (int r = 0; r < 3; ++r) ua[r] = rec.z[r];
    }
    const double T = durations[i], iT = 1.0 / T;
    const double T2 = T * T, T3 = T2 * T;
    double ipw[8];
    ipw[0] = 1.0;
    for (int e = 1; e < 8; ++e) ipw[e] = ipw[e - 1] * iT;
    // Normalised Hermite data y_e = T^r x_e.
    const v4 y[8] = {pa, ua[0] * T, ua[1] * T2, ua[2] * T3, pb, ub[0] * T, ub[1] * T2, ub[2] * T3};
    v4 out[8];
    out[0] = pa;
    out[1] = ua[0];
    out[2] = ua[1] * 0.5;
    out[3] = ua[2] * (1.0 / 6.0);
    v4 top[4];
    for (int m = 4; m < 8; ++m) {
      v4 v = Tab::N[m][0] * y[0];
      for (int q = 1; q < 8; ++q) v += Tab::N[m][q] * y[q];
      top[m - 4] = v;
      out[m] = v * ipw[m];
    }
    // Transpose (power x axis) into the layout (axis, power): two 4 x 4 transposes, six
    // 32-byte stores per piece.
    double* dst = coefficients + static_cast<std::size_t>(i) * 24;
    for (int h = 0; h < 2; ++h) {
      const v4* o = out + 4 * h;
      const v4 t0 = FF_SHUFFLE(o[0], o[1], 0, 4, 2, 6);
      const v4 t1 = FF_SHUFFLE(o[0], o[1], 1, 5, 3, 7);
      const v4 t2 = FF_SHUFFLE(o[2], o[3], 0, 4, 2, 6);
      const v4 t3 = FF_SHUFFLE(o[2], o[3], 1, 5, 3, 7);
      const v4 rows[3] = {FF_SHUFFLE(t0, t2, 0, 1, 4, 5), FF_SHUFFLE(t1, t3, 0, 1, 4, 5),
                          FF_SHUFFLE(t0, t2, 2, 3, 6, 7)};
      for (int d = 0; d < 3; ++d) __builtin_memcpy(dst + d * 8 + 4 * h, &rows[d], sizeof(v4));
    }
    // Cost: q^(4)(s) = sum_p dd_p s^p, dd_p = c_{p+4} (p+4)!/p!, in shifted Legendre
    // coefficients (Tab::B, upper triangular) so the integral is a sum of squares.
    const v4 d0 = 24.0 * top[0], d1 = 120.0 * top[1], d2 = 360.0 * top[2], d3 = 840.0 * top[3];
    const v4 l0 = d0 + d1 * Tab::B[0][1] + d2 * Tab::B[0][2] + d3 * Tab::B[0][3];
    const v4 l1 = d1 * Tab::B[1][1] + d2 * Tab::B[1][2] + d3 * Tab::B[1][3];
    const v4 l2 = d2 * Tab::B[2][2] + d3 * Tab::B[2][3];
    const v4 l3 = d3 * Tab::B[3][3];
    cost += (l0 * l0 + l1 * l1 * (1.0 / 3.0) + l2 * l2 * 0.2 + l3 * l3 * (1.0 / 7.0)) * ipw[7];
    for (int r = 0; r < 3; ++r) ub[r] = ua[r];
    pb = pa;
  }
  for (int d = 0; d < 3; ++d) cost_per_axis[d] += cost[d];
}

void snap3_plain(int N, const double* durations, const double* values, double* coefficients,
                 SnapRecord* records, double* cost_per_axis) {
  snap3_kernel(N, durations, values, coefficients, records, cost_per_axis);
}

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2,fma")]] void snap3_avx2(int N, const double* durations, const double* values,
                                            double* coefficients, SnapRecord* records,
                                            double* cost_per_axis) {
  snap3_kernel(N, durations, values, coefficients, records, cost_per_axis);
}
#endif

}  // namespace

trajectory::MinimumDerivativeSolution solve_min_snap_baseline(
    const trajectory::MinimumDerivativeProblem& problem) {
  if (problem.order() != 4 || problem.dimension() != 3 || !problem.standard_pattern())
    throw InputError("problem", "the baseline takes a 3-axis standard minimum-snap problem");
  const int N = problem.piece_count();
  MinimumDerivativeSolution out;
  out.trajectory = PiecewisePolynomialAccess::make(3, 7, problem.durations());
  out.cost_per_axis.assign(3, 0.0);
  thread_local std::vector<SnapRecord, DefaultInitAllocator<SnapRecord>> records;
  if (records.size() < static_cast<std::size_t>(std::max(N - 1, 1)))
    records.resize(static_cast<std::size_t>(std::max(N - 1, 1)));
  double* coefficients = PiecewisePolynomialAccess::coefficients(out.trajectory);
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2)
    snap3_avx2(N, problem.durations().data(), problem.values().data(), coefficients, records.data(),
               out.cost_per_axis.data());
  else
#endif
    snap3_plain(N, problem.durations().data(), problem.values().data(), coefficients,
                records.data(), out.cost_per_axis.data());
  out.cost = out.cost_per_axis[0] + out.cost_per_axis[1] + out.cost_per_axis[2];
  return out;
}

}  // namespace flatflight::bench

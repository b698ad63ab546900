// The standard-pattern fast path of the minimum-derivative solver (see
// min_derivative_kernels.hpp and docs/trajectory.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "flatflight/error.hpp"
#include "hermite_tables.hpp"
#include "min_derivative_kernels.hpp"

namespace flatflight::trajectory::detail {
namespace {

[[noreturn]] void throw_singular() {
  throw InputError("durations",
                   "the minimum-derivative system is numerically singular (durations too "
                   "disparate for double precision)");
}

// Blocks of piece cost in unscaled derivatives 0..K-1: P (start, start), Q (start, end),
// R (end, end), entries H_ef T^(r + s + 1 - 2K).
template <int K>
struct PieceBlocks {
  double P[K][K], Q[K][K], R[K][K];
  explicit PieceBlocks(double T) {
    using Tab = Tables<K>;
    const double iT = 1.0 / T;
    double pw[2 * K - 1];
    double base = iT;
    for (int e = 1; e < 2 * K - 1; ++e) base *= iT;  // T^(1-2K)
    pw[0] = base;
    for (int e = 1; e < 2 * K - 1; ++e) pw[e] = pw[e - 1] * T;
    for (int r = 0; r < K; ++r)
      for (int s = 0; s < K; ++s) {
        P[r][s] = Tab::H[r][s] * pw[r + s];
        Q[r][s] = Tab::H[r][K + s] * pw[r + s];
        R[r][s] = Tab::H[K + r][K + s] * pw[r + s];
      }
  }
};

// Generic-dimension version: F = K-1 unknowns per interior waypoint and axis.
template <int K>
void solve_standard_generic(const MinimumDerivativeProblem& problem,
                            const MinimumDerivativeOptions& options,
                            MinimumDerivativeSolution& out) {
  constexpr int F = K - 1;
  using MatF = Eigen::Matrix<double, F, F>;
  const int N = problem.piece_count(), D = problem.dimension();
  const std::vector<double>& durations = problem.durations();
  const std::vector<double>& values = problem.values();
  // x(j, r, d): the fixed value (positions everywhere, ends' derivatives).
  const auto fixed_value = [&](int j, int r, int d) { return values[(j * K + r) * D + d]; };

  const int M = N - 1;  // interior waypoints 1..N-1 -> slots 0..M-1
  std::vector<double> g_store(static_cast<std::size_t>(std::max(M, 0)) * F * F);
  std::vector<double> z_store(static_cast<std::size_t>(std::max(M, 0)) * F * D);

  for (int j = 1; j <= M; ++j) {
    const PieceBlocks<K> left(durations[j - 1]), right(durations[j]);
    MatF S;
    for (int r = 0; r < F; ++r)
      for (int s = 0; s < F; ++s) S(r, s) = left.R[r + 1][s + 1] + right.P[r + 1][s + 1];
    double* b = z_store.data() + static_cast<std::size_t>(j - 1) * F * D;
    for (int d = 0; d < D; ++d) {
      for (int r = 1; r < K; ++r) {
        double v = -(left.R[r][0] + right.P[r][0]) * fixed_value(j, 0, d);
        v -= left.Q[0][r] * fixed_value(j - 1, 0, d);
        v -= right.Q[r][0] * fixed_value(j + 1, 0, d);
        if (j - 1 == 0)
          for (int s = 1; s < K; ++s) v -= left.Q[s][r] * fixed_value(0, s, d);
        if (j + 1 == N)
          for (int s = 1; s < K; ++s) v -= right.Q[r][s] * fixed_value(N, s, d);
        b[d * F + (r - 1)] = v;
      }
    }
    if (j > 1) {
      const Eigen::Map<const MatF> G(g_store.data() + static_cast<std::size_t>(j - 2) * F * F);
      MatF Ql;
      for (int r = 0; r < F; ++r)
        for (int s = 0; s < F; ++s) Ql(r, s) = left.Q[r + 1][s + 1];
      S.noalias() -= Ql.transpose() * G;
      const double* z_prev = b - F * D;
      for (int d = 0; d < D; ++d)
        for (int r = 0; r < F; ++r) {
          double v = 0.0;
          for (int s = 0; s < F; ++s) v += Ql(s, r) * z_prev[d * F + s];
          b[d * F + r] -= v;
        }
    }
    // Cholesky S = L L^T in place.
    for (int c = 0; c < F; ++c) {
      double dg = S(c, c);
      for (int p = 0; p < c; ++p) dg -= S(c, p) * S(c, p);
      if (!(dg > 0.0) || !std::isfinite(dg)) throw_singular();
      const double l = std::sqrt(dg);
      S(c, c) = l;
      for (int r = c + 1; r < F; ++r) {
        double v = S(r, c);
        for (int p = 0; p < c; ++p) v -= S(r, p) * S(c, p);
        S(r, c) = v / l;
      }
    }
    const auto solve = [&](double* x) {
      for (int r = 0; r < F; ++r) {
        double v = x[r];
        for (int p = 0; p < r; ++p) v -= S(r, p) * x[p];
        x[r] = v / S(r, r);
      }
      for (int r = F - 1; r >= 0; --r) {
        double v = x[r];
        for (int p = r + 1; p < F; ++p) v -= S(p, r) * x[p];
        x[r] = v / S(r, r);
      }
    };
    for (int d = 0; d < D; ++d) solve(b + d * F);
    if (j < M) {
      Eigen::Map<MatF> G(g_store.data() + static_cast<std::size_t>(j - 1) * F * F);
      for (int r = 0; r < F; ++r)
        for (int s = 0; s < F; ++s) G(r, s) = right.Q[r + 1][s + 1];
      for (int c = 0; c < F; ++c) solve(G.data() + c * F);
    }
  }

  double* coefficients = PiecewisePolynomialAccess::coefficients(out.trajectory);
  double xa[K], xb[K];
  for (int i = N - 1; i >= 0; --i) {
    // u_i = z_i - G_i u_{i+1}, in place; slot i-1 holds waypoint i.
    if (i >= 1 && i + 1 <= M) {
      const Eigen::Map<const MatF> G(g_store.data() + static_cast<std::size_t>(i - 1) * F * F);
      double* u = z_store.data() + static_cast<std::size_t>(i - 1) * F * D;
      const double* u_next = u + F * D;
      for (int d = 0; d < D; ++d)
        for (int r = 0; r < F; ++r) {
          double v = 0.0;
          for (int s = 0; s < F; ++s) v += G(r, s) * u_next[d * F + s];
          u[d * F + r] -= v;
        }
    }
    for (int d = 0; d < D; ++d) {
      xa[0] = fixed_value(i, 0, d);
      xb[0] = fixed_value(i + 1, 0, d);
      for (int r = 1; r < K; ++r) {
        xa[r] = i == 0 ? fixed_value(0, r, d)
                       : z_store[static_cast<std::size_t>(i - 1) * F * D + d * F + (r - 1)];
        xb[r] = i + 1 == N ? fixed_value(N, r, d)
                           : z_store[static_cast<std::size_t>(i) * F * D + d * F + (r - 1)];
      }
      double cost = 0.0, gradient = 0.0;
      emit_piece<K>(durations[i], xa, xb,
                    coefficients + (static_cast<std::size_t>(i) * D + d) * 2 * K, &cost,
                    options.duration_gradient ? &gradient : nullptr);
      out.cost_per_axis[d] += cost;
      if (options.duration_gradient) out.duration_gradient[i] += gradient;
    }
  }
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
      const v4 rows[3] = {FF_SHUFFLE(t0, t2, 0, 1, 4, 5),
                          FF_SHUFFLE(t1, t3, 0, 1, 4, 5),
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

void solve_snap3(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out) {
  const int N = problem.piece_count();
  thread_local std::vector<SnapRecord, DefaultInitAllocator<SnapRecord>>
      records;  // reused: no allocation on repeated solves
  if (records.size() < static_cast<std::size_t>(std::max(N - 1, 1)))
    records.resize(static_cast<std::size_t>(std::max(N - 1, 1)));
  double* coefficients = PiecewisePolynomialAccess::coefficients(out.trajectory);
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2) {
    snap3_avx2(N, problem.durations().data(), problem.values().data(), coefficients, records.data(),
               out.cost_per_axis.data());
    return;
  }
#endif
  snap3_plain(N, problem.durations().data(), problem.values().data(), coefficients, records.data(),
              out.cost_per_axis.data());
}

}  // namespace

template <int K>
void solve_standard(const MinimumDerivativeProblem& problem,
                    const MinimumDerivativeOptions& options, MinimumDerivativeSolution& out) {
  if constexpr (K == 4) {
    if (problem.dimension() == 3 && !options.duration_gradient) {
      try {
        solve_snap3(problem, out);
        return;
      } catch (const InputError&) {
        // The closed-form 3 x 3 inverse lost positivity to round-off (durations spanning
        // many decades): redo the whole solve with the Cholesky kernel below.
      }
    }
  }
  solve_standard_generic<K>(problem, options, out);
}

template void solve_standard<2>(const MinimumDerivativeProblem&, const MinimumDerivativeOptions&,
                                MinimumDerivativeSolution&);
template void solve_standard<3>(const MinimumDerivativeProblem&, const MinimumDerivativeOptions&,
                                MinimumDerivativeSolution&);
template void solve_standard<4>(const MinimumDerivativeProblem&, const MinimumDerivativeOptions&,
                                MinimumDerivativeSolution&);

}  // namespace flatflight::trajectory::detail

// The minimum-snap fast path of the minimum-derivative solver (standard pattern, k = 4): the
// block-tridiagonal system of the free derivatives 1..3 is eliminated from both ends at once,
// the two chains meeting in the middle (docs/trajectory.md).
//
// The right chain is the left chain of the time-reversed problem: reversing a piece maps its
// Hermite data (start, end) to (end, start) with derivative r multiplied by (-1)^r and leaves
// the cost matrix H unchanged, so both chains run the same code on mirrored data. Each step
// of the elimination is a latency chain (3 x 3 Schur complement, adjugate, determinant,
// division); two independent chains side by side halve the steps in sequence.
//
// Layout: a matrix entry of both chains in a 2-lane vector (left, right); an unknown of both
// chains in an 8-lane vector, lanes 0..3 the left chain's axes and 4..7 the right chain's.
// Compiled for AVX-512, AVX2 + FMA and the portable baseline, picked at run time.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "flatflight/error.hpp"
#include "hermite_tables.hpp"
#include "min_derivative_kernels.hpp"

// The vector helpers are always inlined and never cross a call boundary, so the
// AVX-argument ABI note of -Wpsabi does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"  // whole file: GCC reports it at the end of the unit

namespace flatflight::trajectory::detail {
namespace {

typedef double v4 __attribute__((vector_size(32)));
typedef long long m4 __attribute__((vector_size(32)));
typedef double v8 __attribute__((vector_size(64)));

// Every helper is always inlined: a helper compiled for the default target that returned a
// vector into an AVX instantiation would mix two ABIs (clang then loses lanes at -O1).
#define FF_INLINE [[gnu::always_inline]] inline

// Eight lanes as two 4-lane halves, for the targets without 512-bit registers (GCC lowers a
// 64-byte vector there through the stack).
struct P8 {
  v4 lo, hi;
};
struct PM8 {
  m4 lo, hi;
};
FF_INLINE P8 operator+(P8 a, P8 b) {
  return {a.lo + b.lo, a.hi + b.hi};
}
FF_INLINE P8 operator-(P8 a, P8 b) {
  return {a.lo - b.lo, a.hi - b.hi};
}
FF_INLINE P8 operator*(P8 a, P8 b) {
  return {a.lo * b.lo, a.hi * b.hi};
}
FF_INLINE P8 operator*(double a, P8 b) {
  return {a * b.lo, a * b.hi};
}
FF_INLINE P8 operator*(P8 a, double b) {
  return {a.lo * b, a.hi * b};
}
FF_INLINE P8 operator/(double a, P8 b) {
  return {a / b.lo, a / b.hi};
}
FF_INLINE P8 operator-(P8 a) {
  return {-a.lo, -a.hi};
}
FF_INLINE P8& operator+=(P8& a, P8 b) {
  return a = a + b;
}
FF_INLINE P8& operator-=(P8& a, P8 b) {
  return a = a - b;
}
FF_INLINE PM8 operator>(P8 a, double b) {
  return {a.lo > b, a.hi > b};
}
FF_INLINE PM8 operator<(P8 a, double b) {
  return {a.lo < b, a.hi < b};
}
FF_INLINE PM8 operator&(PM8 a, PM8 b) {
  return {a.lo & b.lo, a.hi & b.hi};
}
FF_INLINE PM8 operator|(PM8 a, PM8 b) {
  return {a.lo | b.lo, a.hi | b.hi};
}
FF_INLINE PM8& operator&=(PM8& a, PM8 b) {
  return a = a & b;
}

// The shuffles the kernel needs, each one instruction per 256 or 512 bits: two halves joined,
// the halves of two vectors combined or swapped, and two-vector shuffles within each half.
template <class V>
FF_INLINE V join(v4 lo, v4 hi) {
  if constexpr (std::is_same_v<V, v8>)
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  else
    return P8{lo, hi};
}
FF_INLINE v8 halves(v8 a, v8 b) {  // lanes 0..3 of a, 4..7 of b
  return __builtin_shufflevector(a, b, 0, 1, 2, 3, 12, 13, 14, 15);
}
FF_INLINE P8 halves(P8 a, P8 b) {
  return {a.lo, b.hi};
}
FF_INLINE v8 swap_halves(v8 x) {
  return __builtin_shufflevector(x, x, 4, 5, 6, 7, 0, 1, 2, 3);
}
FF_INLINE P8 swap_halves(P8 x) {
  return {x.hi, x.lo};
}
// In each half, lane j of the result is lane i_j of a's half (i_j < 4) or lane i_j - 4 of b's.
template <int i0, int i1, int i2, int i3>
FF_INLINE v8 in_halves(v8 a, v8 b) {
  constexpr auto lo = [](int i) { return i < 4 ? i : i + 4; };
  constexpr auto hi = [](int i) { return i < 4 ? i + 4 : i + 8; };
  return __builtin_shufflevector(a, b, lo(i0), lo(i1), lo(i2), lo(i3), hi(i0), hi(i1), hi(i2),
                                 hi(i3));
}
template <int i0, int i1, int i2, int i3>
FF_INLINE P8 in_halves(P8 a, P8 b) {
  return {__builtin_shufflevector(a.lo, b.lo, i0, i1, i2, i3),
          __builtin_shufflevector(a.hi, b.hi, i0, i1, i2, i3)};
}
template <int k, class V>  // lane k of each half, in the whole half
FF_INLINE V broadcast(V x) {
  return in_halves<k, k, k, k>(x, x);
}
FF_INLINE double lane(v8 x, int i) {
  return x[i];
}
FF_INLINE double lane(P8 x, int i) {
  return i < 4 ? x.lo[i] : x.hi[i - 4];
}
FF_INLINE long long lane(PM8 x, int i) {
  return i < 4 ? x.lo[i] : x.hi[i - 4];
}
template <class M>  // a comparison's result (its element type is long with GCC, long long with
                    // clang)
FF_INLINE long long lane(M x, int i) {
  return x[i];
}
FF_INLINE void store_half(double* dst, const v8& x, int h) {
  std::memcpy(dst, reinterpret_cast<const char*>(&x) + 32 * h, 32);
}
FF_INLINE void store_half(double* dst, const P8& x, int h) {
  std::memcpy(dst, h == 0 ? &x.lo : &x.hi, 32);
}
template <class V>
FF_INLINE V splat(double l, double r) {  // l in lanes 0..3, r in lanes 4..7
  return join<V>(v4{l, l, l, l}, v4{r, r, r, r});
}
template <class V>
FF_INLINE V splat(double x) {
  return splat<V>(x, x);
}

using H4 = Tables<4>;

// What the back substitution needs of an eliminated waypoint, both chains: z = S^-1 y and
// G = S^-1 Q (derivatives 1..3), u_j = z_j - G_j u_{j+1}; G by rows (lanes 0..2 of each half).
// (Storing y and S^-1 instead, 2 vectors fewer, loses two digits when adjacent durations
// differ a hundredfold: S^-1 (y - Q u) cancels where z - G u does not.)
template <class V>
struct alignas(64) Slot {
  V z[3];
  V G[3];
};
struct alignas(64) SlotStorage {  // the same bytes for either vector type
  unsigned char bytes[6 * 64];
};

// A matrix entry or scalar of both chains is held as an 8-lane vector too (the left chain's
// value in lanes 0..3, the right one's in 4..7), so it multiplies an unknown without a shuffle.
template <class V>
struct Chains {
  V w[8];     // w[e] = T_a^-e, T_a the duration of the piece behind (towards the chain's start)
  V Q[3][3];  // cross block of that piece, Q[k][c] = H[k][4+c] T_a^(k+c-7) (derivatives k, c)
  V W[3][3];  // adj(S_prev) Q: what waypoint j-1 passes on to j
  V id;       // 1 / det(S_prev), applied late (the division stays off the chain's path)
  V z[3];     // S_prev^-1 y_prev, or the fixed derivatives at the chain's start
  V p, dp;    // positions at the current waypoint and their change over the piece behind
};

struct Args {
  int N, D, axis0;
  const double* T;
  const double* values;  // (j * 4 + r) * D + d
  double* coefficients;  // (i * D + d) * 8 + power
  SlotStorage* slots;
  double* cost;  // per axis of the group, added to
};

FF_INLINE const double* entry(const Args& a, int j, int r) {
  return a.values + (static_cast<std::size_t>(j) * 4 + r) * a.D + a.axis0;
}

// The group's positions at original waypoints jl (lanes 0..3) and jr (4..7). Reads 4 numbers
// from the group's first axis on, all within waypoint j's block of 4 * D >= D + 3 numbers;
// the lanes past the group's are zeroed.
template <class V, int L>
FF_INLINE V load_positions(const Args& a, int jl, int jr) {
  v4 l, r;
  std::memcpy(&l, entry(a, jl, 0), 32);
  std::memcpy(&r, entry(a, jr, 0), 32);
  return in_halves<0, (L > 1 ? 1 : 5), (L > 2 ? 2 : 6), (L > 3 ? 3 : 7)>(join<V>(l, r),
                                                                         splat<V>(0.0));
}

// Derivative r of the group's axes at waypoints jl and jr, reading exactly L numbers each.
template <class V, int L>
FF_INLINE V load_derivative(const Args& a, int jl, int jr, int r) {
  v4 lo = {0.0, 0.0, 0.0, 0.0}, hi = lo;
  for (int d = 0; d < L; ++d) {
    lo[d] = entry(a, jl, r)[d];
    hi[d] = entry(a, jr, r)[d];
  }
  return join<V>(lo, hi);
}

template <class V>
FF_INLINE V durations_at(const Args& a, int c) {  // chain piece c of both chains
  return splat<V>(a.T[c], a.T[a.N - 1 - c]);
}

template <class V>
FF_INLINE void powers(V T, V* w) {  // w[e] = T^-e
  w[0] = splat<V>(1.0);
  w[1] = 1.0 / T;
  for (int e = 2; e < 8; ++e) w[e] = w[e - 1] * w[1];
}

template <class V>
FF_INLINE void cross_block(const V* w, V (*Q)[3]) {
  for (int k = 1; k < 4; ++k)
    for (int c = 1; c < 4; ++c) Q[k - 1][c - 1] = H4::H[k][4 + c] * w[7 - k - c];
}

// Closed-form inverse of a symmetric 3 x 3 matrix (upper triangle of S): adjugate and
// determinant.
template <class V>
FF_INLINE void adjugate(const V (*S)[3], V (*A)[3], V& det) {
  const V a = S[0][0], b = S[0][1], c = S[0][2], e = S[1][1], f = S[1][2], g = S[2][2];
  A[0][0] = e * g - f * f;
  A[0][1] = A[1][0] = c * f - b * g;
  A[0][2] = A[2][0] = b * f - c * e;
  A[1][1] = a * g - c * c;
  A[1][2] = A[2][1] = b * c - a * f;
  A[2][2] = a * e - b * b;
  det = a * A[0][0] + b * A[0][1] + c * A[0][2];
}

// One elimination step of both chains at their current waypoints: piece a behind (in
// st.w, st.Q), piece b ahead of duration Tb, positions p_next beyond it. Writes the slot and
// moves the chains on by one waypoint. Returns the mask of lanes that kept positivity (the
// round-off can lose it; the caller then falls back).
template <class V>
FF_INLINE auto eliminate(Chains<V>& st, V Tb, V p_next, Slot<V>& slot) {
  V wb[8];
  powers(Tb, wb);
  const V dpb = p_next - st.p;
  // S = R_a + P_b - Q_a^T S_prev^-1 Q_a on derivatives 1..3, entries H T^(r + c - 7).
  V S[3][3];
  for (int r = 1; r < 4; ++r)
    for (int c = r; c < 4; ++c) {
      const V X = st.Q[0][r - 1] * st.W[0][c - 1] + st.Q[1][r - 1] * st.W[1][c - 1] +
                  st.Q[2][r - 1] * st.W[2][c - 1];
      S[r - 1][c - 1] =
          H4::H[4 + r][4 + c] * st.w[7 - r - c] + H4::H[r][c] * wb[7 - r - c] - st.id * X;
    }
  // y: the fixed positions of the three waypoints (translation-invariant: only the changes
  // matter), less what the previous waypoint passes on.
  V y[3];
  for (int r = 1; r < 4; ++r)
    y[r - 1] = (H4::H[0][4 + r] * st.w[7 - r]) * st.dp - (H4::H[r][4] * wb[7 - r]) * dpb -
               (st.Q[0][r - 1] * st.z[0] + st.Q[1][r - 1] * st.z[1] + st.Q[2][r - 1] * st.z[2]);
  V A[3][3], det;
  adjugate(S, A, det);
  const V id = 1.0 / det;
  const auto ok = (det > 0.0) & (A[0][0] > 0.0) & (det < std::numeric_limits<double>::infinity());
  for (int r = 0; r < 3; ++r)
    slot.z[r] = st.z[r] = (A[r][0] * y[0] + A[r][1] * y[1] + A[r][2] * y[2]) * id;
  cross_block(wb, st.Q);
  for (int r = 0; r < 3; ++r) {
    V G[3];
    for (int c = 0; c < 3; ++c) {
      st.W[r][c] = A[r][0] * st.Q[0][c] + A[r][1] * st.Q[1][c] + A[r][2] * st.Q[2][c];
      G[c] = st.W[r][c] * id;
    }
    slot.G[r] = in_halves<0, 1, 6, 3>(in_halves<0, 5, 2, 3>(G[0], G[1]), G[2]);
  }
  st.id = id;
  for (int e = 0; e < 8; ++e) st.w[e] = wb[e];
  st.p = p_next;
  st.dp = dpb;
  return ok;
}

// One piece of each chain from its Hermite data in chain coordinates (ua at the piece's start
// waypoint, ub at its end; lanes 4..7 are time-reversed): the coefficients of the left piece
// to `left`, of the right one (in original time) to `right`, the cost added to `cost`.
// Powers of a piece's duration, both chains: t[e] = T^e (e <= 3), w[e] = T^-e.
template <class V>
struct Powers {
  V t[4], w[8];
  explicit Powers(V T) {
    t[0] = splat<V>(1.0);
    t[1] = T;
    t[2] = T * T;
    t[3] = t[2] * T;
    powers(T, w);
  }
};

template <class V, int L, bool kLeft>
FF_INLINE void emit(const Powers<V>& pw, V pa, V pb, const V* ua, const V* ub, double* left,
                    double* right, V& cost) {
  constexpr auto& Nt = H4::N;
  const V* const t = pw.t;
  const V y[8] = {pa, ua[0] * t[1], ua[1] * t[2], ua[2] * t[3],
                  pb, ub[0] * t[1], ub[1] * t[2], ub[2] * t[3]};
  const V dp = pb - pa;
  // The right lanes' original piece starts at the chain's end: its data are y[4 + r] (-1)^r
  // at the start and y[r] (-1)^r at the end, so its rows of N are mirrored.
  V top[4];
  for (int m = 4; m < 8; ++m) {
    V v = splat<V>(Nt[m][4], -Nt[m][4]) * dp;  // N[m][0] = -N[m][4]: positions enter as dp
    for (int r = 1; r < 4; ++r) {
      const double sign = r % 2 == 1 ? -1.0 : 1.0;
      v += splat<V>(Nt[m][r], sign * Nt[m][4 + r]) * y[r];
      v += splat<V>(Nt[m][4 + r], sign * Nt[m][r]) * y[4 + r];
    }
    top[m - 4] = v;
  }
  V out[8];
  out[0] = halves(pa, pb);
  out[1] = halves(ua[0], ub[0]) * splat<V>(1.0, -1.0);
  out[2] = halves(ua[1], ub[1]) * 0.5;
  out[3] = halves(ua[2], ub[2]) * splat<V>(1.0 / 6.0, -1.0 / 6.0);
  for (int m = 4; m < 8; ++m) out[m] = top[m - 4] * pw.w[m];
  // Transpose (power x axis) into the layout (axis, power): per group of 4 powers, a 4 x 4
  // transpose in each half, then a 32-byte store per axis and chain.
  for (int h = 0; h < 2; ++h) {
    const V* o = out + 4 * h;
    const V t0 = in_halves<0, 4, 2, 6>(o[0], o[1]), t1 = in_halves<1, 5, 3, 7>(o[0], o[1]);
    const V t2 = in_halves<0, 4, 2, 6>(o[2], o[3]), t3 = in_halves<1, 5, 3, 7>(o[2], o[3]);
    V rows[4];
    rows[0] = in_halves<0, 1, 4, 5>(t0, t2);
    if constexpr (L > 1) rows[1] = in_halves<0, 1, 4, 5>(t1, t3);
    if constexpr (L > 2) rows[2] = in_halves<2, 3, 6, 7>(t0, t2);
    if constexpr (L > 3) rows[3] = in_halves<2, 3, 6, 7>(t1, t3);
    for (int d = 0; d < L; ++d) {
      if constexpr (kLeft) store_half(left + d * 8 + 4 * h, rows[d], 0);
      store_half(right + d * 8 + 4 * h, rows[d], 1);
    }
  }
  // Cost: q^(4)(s) = sum_p dd_p s^p with dd_p = top_p (p+4)!/p!, in shifted-Legendre
  // coefficients (Tab::B, upper triangular), so the integral is a sum of squares.
  const V d0 = 24.0 * top[0], d1 = 120.0 * top[1], d2 = 360.0 * top[2], d3 = 840.0 * top[3];
  const V l0 = d0 + d1 * H4::B[0][1] + d2 * H4::B[0][2] + d3 * H4::B[0][3];
  const V l1 = d1 * H4::B[1][1] + d2 * H4::B[1][2] + d3 * H4::B[1][3];
  const V l2 = d2 * H4::B[2][2] + d3 * H4::B[2][3];
  const V l3 = d3 * H4::B[3][3];
  const V c = (l0 * l0 + l1 * l1 * (1.0 / 3.0) + l2 * l2 * 0.2 + l3 * l3 * (1.0 / 7.0)) * pw.w[7];
  if constexpr (kLeft)
    cost += c;
  else
    cost += halves(splat<V>(0.0), c);
}

// The kernel for a group of L axes. N >= 2. False when positivity was lost.
template <class V, int L, SnapStages kStages>
FF_INLINE bool snap_kernel(const Args& a) {
  static_assert(sizeof(Slot<V>) == sizeof(SlotStorage));
  Slot<V>* const slots = reinterpret_cast<Slot<V>*>(a.slots);
  const int N = a.N, m = N / 2;
  // The left chain eliminates waypoints 1..m-1, the right one N-1..m+1 (chain waypoint c is
  // original N - c); for odd N the right one takes one step more, alone. Slot s holds step s
  // of both.
  const int pairs = m - 1;
  const bool solo = (N - 1 - m) > pairs;
  const V parity = splat<V>(1.0, -1.0);  // derivatives 1 and 3 change sign under reversal
  const V sign[3] = {parity, splat<V>(1.0), parity};

  Chains<V> st;
  powers(durations_at<V>(a, 0), st.w);
  cross_block(st.w, st.Q);
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) st.W[k][c] = splat<V>(0.0);
  st.id = splat<V>(0.0);
  V ends[3];  // the fixed derivatives at the chains' starts
  for (int r = 0; r < 3; ++r) ends[r] = st.z[r] = load_derivative<V, L>(a, 0, N, r + 1) * sign[r];
  const V p0 = load_positions<V, L>(a, 0, N);
  st.p = load_positions<V, L>(a, 1, N - 1);
  st.dp = st.p - p0;

  auto ok = splat<V>(1.0) > 0.0;
  for (int s = 0; s < pairs; ++s)
    ok &= eliminate(st, durations_at<V>(a, s + 1), load_positions<V, L>(a, s + 2, N - 2 - s),
                    slots[s]);
  if (solo) {
    // The right chain alone: the left lanes run a step that is not needed and are restored.
    const Chains<V> left = st;
    ok &= eliminate(st, durations_at<V>(a, pairs + 1),
                    load_positions<V, L>(a, pairs + 2, N - 2 - pairs), slots[pairs]) |
          (splat<V>(1.0, -1.0) > 0.0);
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) st.W[k][c] = halves(left.W[k][c], st.W[k][c]);
      for (int c = 0; c < 3; ++c) st.Q[k][c] = halves(left.Q[k][c], st.Q[k][c]);
      st.z[k] = halves(left.z[k], st.z[k]);
    }
    st.id = halves(left.id, st.id);
    for (int e = 0; e < 8; ++e) st.w[e] = halves(left.w[e], st.w[e]);
    st.p = halves(left.p, st.p);
    st.dp = halves(left.dp, st.dp);
  }

  // The meeting waypoint m, in the left chain's (original) coordinates: its own blocks from
  // pieces m-1 (left lanes of st.w) and m (right lanes), less what both neighbours pass on;
  // the right chain's contribution is reversed, entry (r, c) by (-1)^(r+c), y_r by (-1)^r.
  double S[3][3];
  for (int r = 1; r < 4; ++r)
    for (int c = r; c < 4; ++c) {
      double X[2];
      for (int h = 0; h < 2; ++h) {
        const int l = 4 * h;
        X[h] = lane(st.id, l) * (lane(st.Q[0][r - 1], l) * lane(st.W[0][c - 1], l) +
                                 lane(st.Q[1][r - 1], l) * lane(st.W[1][c - 1], l) +
                                 lane(st.Q[2][r - 1], l) * lane(st.W[2][c - 1], l));
      }
      S[r - 1][c - 1] = H4::H[4 + r][4 + c] * lane(st.w[7 - r - c], 0) +
                        H4::H[r][c] * lane(st.w[7 - r - c], 4) - X[0] -
                        ((r + c) % 2 ? -X[1] : X[1]);
    }
  V y[3];
  const V dp_left = st.dp, dp_right = swap_halves(st.dp);  // p_m - p_{m-1}, p_m - p_{m+1}
  for (int r = 1; r < 4; ++r) {
    const double left = H4::H[0][4 + r] * lane(st.w[7 - r], 0),
                 right = H4::H[r][4] * lane(st.w[7 - r], 4);
    const V passed = st.Q[0][r - 1] * st.z[0] + st.Q[1][r - 1] * st.z[1] + st.Q[2][r - 1] * st.z[2];
    y[r - 1] =
        left * dp_left + right * dp_right - passed - swap_halves(passed) * (r % 2 ? -1.0 : 1.0);
  }
  double A[3][3], det;
  adjugate(S, A, det);
  if (!(det > 0.0) || !(A[0][0] > 0.0) || !std::isfinite(det) || lane(ok, 0) == 0 ||
      lane(ok, 4) == 0)
    return false;
  const double id = 1.0 / det;
  V ub[3];
  for (int r = 0; r < 3; ++r) {
    const V u = (A[r][0] * y[0] + A[r][1] * y[1] + A[r][2] * y[2]) * id;
    ub[r] = halves(u, swap_halves(u)) * sign[r];
  }
  if constexpr (kStages == SnapStages::eliminate) {
    for (int d = 0; d < L; ++d) a.cost[d] += lane(ub[0], d);
    return true;
  }

  // Back substitution outwards from m, fused with the output: in chain coordinates, u_j =
  // z_j - G_j u_{j+1}, then the piece j between them. Slot s is waypoint s + 1.
  V pb = st.p;  // both halves: p_m
  V cost = splat<V>(0.0);
  const auto piece = [&](int i) {
    return a.coefficients + (static_cast<std::size_t>(i) * a.D + a.axis0) * 8;
  };
  // One piece of both chains (kLeft: the left one too), from waypoint s + 1 (s >= 0: its slot;
  // s = -1: the chains' fixed starts) to the one in ub, pb; then ub, pb move on to s + 1.
  const auto back = [&](int s, auto left) __attribute__((always_inline)) {
    constexpr bool kLeft = decltype(left)::value;
    const Powers<V> pw(durations_at<V>(a, s + 1));
    V ua[3];
    if (s >= 0) {
      const Slot<V>& slot = slots[s];
      for (int r = 0; r < 3; ++r)
        ua[r] = slot.z[r] - (broadcast<0>(slot.G[r]) * ub[0] + broadcast<1>(slot.G[r]) * ub[1] +
                             broadcast<2>(slot.G[r]) * ub[2]);
    } else {
      for (int r = 0; r < 3; ++r) ua[r] = ends[r];
    }
    const V pa = load_positions<V, L>(a, s + 1, N - 1 - s);
    if constexpr (kStages == SnapStages::everything)
      emit<V, L, kLeft>(pw, pa, pb, ua, ub, kLeft ? piece(s + 1) : nullptr, piece(N - 2 - s), cost);
    else
      cost += ua[0];
    for (int r = 0; r < 3; ++r) ub[r] = kLeft ? ua[r] : halves(ub[r], ua[r]);
    pb = kLeft ? pa : halves(pb, pa);
  };
  if (solo) back(pairs, std::false_type());  // the right chain's last step
  for (int s = pairs - 1; s >= 0; --s) back(s, std::true_type());
  back(-1, std::true_type());
  for (int d = 0; d < L; ++d) a.cost[d] += lane(cost, d) + lane(cost, 4 + d);
  return true;
}

using Kernel = bool (*)(const Args&);

template <int L, SnapStages kStages>
bool snap_portable(const Args& a) {
  return snap_kernel<P8, L, kStages>(a);
}
#if defined(__x86_64__) && defined(__GNUC__)
template <int L, SnapStages kStages>
[[gnu::target("avx2,fma")]] bool snap_avx2(const Args& a) {
  return snap_kernel<P8, L, kStages>(a);
}
template <int L, SnapStages kStages>
[[gnu::target("avx512f,avx512vl,avx512dq,avx2,fma")]] bool snap_avx512(const Args& a) {
  return snap_kernel<v8, L, kStages>(a);
}
#endif

template <SnapStages kStages>
Kernel kernel_for(SnapIsa isa, int lanes) {
  const auto pick = [&](auto tag) -> Kernel {
    constexpr int L = decltype(tag)::value;
#if defined(__x86_64__) && defined(__GNUC__)
    if (isa == SnapIsa::avx512) return snap_avx512<L, kStages>;
    if (isa == SnapIsa::avx2) return snap_avx2<L, kStages>;
#endif
    return snap_portable<L, kStages>;
  };
  if constexpr (kStages != SnapStages::everything) {
    return pick(std::integral_constant<int, 3>());
  } else {
    switch (lanes) {
      case 1:
        return pick(std::integral_constant<int, 1>());
      case 2:
        return pick(std::integral_constant<int, 2>());
      case 3:
        return pick(std::integral_constant<int, 3>());
      default:
        return pick(std::integral_constant<int, 4>());
    }
  }
}

SnapIsa best_isa() {
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512dq"))
    return SnapIsa::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return SnapIsa::avx2;
#endif
  return SnapIsa::portable;
}

std::atomic<SnapIsa> forced_isa{SnapIsa::automatic};

template <SnapStages kStages>
bool run(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out) {
  const int N = problem.piece_count(), D = problem.dimension();
  double* coefficients = PiecewisePolynomialAccess::coefficients(out.trajectory);
  if (N == 1) {  // no unknowns: the one piece from its fixed ends
    for (int d = 0; d < D; ++d) {
      double xa[4], xb[4];
      for (int r = 0; r < 4; ++r) {
        xa[r] = problem.values()[static_cast<std::size_t>(r) * D + d];
        xb[r] = problem.values()[static_cast<std::size_t>(4 + r) * D + d];
      }
      emit_piece<4>(problem.durations()[0], xa, xb, coefficients + d * 8, &out.cost_per_axis[d],
                    nullptr);
    }
    return true;
  }
  thread_local std::vector<SlotStorage, DefaultInitAllocator<SlotStorage>> slots;  // reused
  const std::size_t needed = static_cast<std::size_t>(N / 2);
  if (slots.size() < needed) slots.resize(needed);
  const SnapIsa isa = active_snap_isa();
  for (int axis0 = 0; axis0 < D; axis0 += 4) {
    const int lanes = std::min(4, D - axis0);
    const Args args{N,
                    D,
                    axis0,
                    problem.durations().data(),
                    problem.values().data(),
                    coefficients,
                    slots.data(),
                    out.cost_per_axis.data() + axis0};
    if (!kernel_for<kStages>(isa, lanes)(args)) return false;
  }
  return true;
}

}  // namespace

bool solve_min_snap(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out) {
  return run<SnapStages::everything>(problem, out);
}

bool snap_isa_supported(SnapIsa isa) {
  const SnapIsa best = best_isa();
  switch (isa) {
    case SnapIsa::avx512:
      return best == SnapIsa::avx512;
    case SnapIsa::avx2:
      return best == SnapIsa::avx512 || best == SnapIsa::avx2;
    default:
      return true;
  }
}

void set_snap_isa(SnapIsa isa) {
  if (!snap_isa_supported(isa))
    throw InputError("isa", "this processor does not support the instruction set asked for");
  forced_isa.store(isa);
}

SnapIsa active_snap_isa() {
  static const SnapIsa best = best_isa();
  const SnapIsa forced = forced_isa.load();
  return forced == SnapIsa::automatic ? best : forced;
}

void profile_min_snap(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out,
                      SnapStages stages) {
  if (problem.order() != 4 || problem.dimension() != 3 || problem.piece_count() < 2 ||
      !problem.standard_pattern())
    throw InputError("problem", "profiling takes a 3-axis standard minimum-snap problem");
  if (out.trajectory.piece_count() != problem.piece_count() || out.trajectory.dimension() != 3 ||
      out.trajectory.degree() != 7)
    out.trajectory = PiecewisePolynomialAccess::make(3, 7, problem.durations());
  out.cost_per_axis.assign(3, 0.0);
  switch (stages) {
    case SnapStages::eliminate:
      run<SnapStages::eliminate>(problem, out);
      break;
    case SnapStages::substitute:
      run<SnapStages::substitute>(problem, out);
      break;
    default:
      run<SnapStages::everything>(problem, out);
      break;
  }
  out.cost = out.cost_per_axis[0] + out.cost_per_axis[1] + out.cost_per_axis[2];
}

}  // namespace flatflight::trajectory::detail

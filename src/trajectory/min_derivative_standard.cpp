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
typedef double v8 __attribute__((vector_size(64)));

// Every helper is always inlined: a helper compiled for the default target that returned a
// vector into an AVX instantiation would mix two ABIs (clang then loses lanes at -O1).
#define FF_INLINE [[gnu::always_inline]] inline

// Eight lanes as two 4-lane halves, for the targets without 512-bit registers (GCC lowers a
// 64-byte vector there through the stack).
struct P8 {
  v4 lo, hi;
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
FF_INLINE P8& operator+=(P8& a, P8 b) {
  return a = a + b;
}
// Lane-wise minimum and maximum (one instruction; NaN in a gives b).
FF_INLINE v8 min(v8 a, v8 b) {
  return a < b ? a : b;
}
FF_INLINE v8 max(v8 a, v8 b) {
  return a > b ? a : b;
}
FF_INLINE P8 min(P8 a, P8 b) {
  return {a.lo < b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi};
}
FF_INLINE P8 max(P8 a, P8 b) {
  return {a.lo > b.lo ? a.lo : b.lo, a.hi > b.hi ? a.hi : b.hi};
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
FF_INLINE v4 half(v8 x, int h) {
  return h == 0 ? __builtin_shufflevector(x, x, 0, 1, 2, 3)
                : __builtin_shufflevector(x, x, 4, 5, 6, 7);
}
FF_INLINE v4 half(P8 x, int h) {
  return h == 0 ? x.lo : x.hi;
}

// Stores. Arrays larger than the caches are written with non-temporal stores (kStream, AVX
// targets only; dst aligned to the vector's size): they bypass the caches and skip reading the
// lines first. Inline assembly, because the intrinsics refuse to inline into a helper that is
// not itself compiled for AVX (clang's builtin is generic).
template <bool kStream, class X>
FF_INLINE void store(void* dst, X x, bool stream) {
#if defined(__x86_64__) && defined(__clang__)
  if constexpr (kStream) {
    if (stream) {
      __builtin_nontemporal_store(x, static_cast<X*>(dst));
      return;
    }
  }
#elif defined(__x86_64__) && defined(__GNUC__)
  if constexpr (kStream) {
    if (stream) {
      if constexpr (sizeof(X) == 64)
        asm("vmovntpd %1, %0" : "=m"(*static_cast<X*>(dst)) : "v"(x));
      else
        asm("vmovntpd %1, %0" : "=m"(*static_cast<X*>(dst)) : "x"(x));
      return;
    }
  }
#endif
  std::memcpy(dst, &x, sizeof(x));
}
template <bool kStream>
FF_INLINE void store(void* dst, P8 x, bool stream) {
  store<kStream>(dst, x.lo, stream);
  store<kStream>(static_cast<char*>(dst) + 32, x.hi, stream);
}
template <bool kStream>
FF_INLINE void store_fence(bool stream) {
#if defined(__x86_64__) && defined(__GNUC__)
  if constexpr (kStream)
    if (stream) asm volatile("sfence" ::: "memory");
#endif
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
// Beyond the caches (kTuck, groups of up to 3 axes) lane 3 of row d holds the waypoint's
// position on axis d, so that the back substitution reads the slots and not the problem's
// values a second time: 96 bytes less memory traffic a piece for three shuffles a step (which
// cost more than the loads they save while the values are in cache).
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
// What a chain carries from one waypoint to the next: the terms of the piece behind it (the
// piece a between the previous waypoint and the current one) and what the previous waypoint
// passes on.
template <class V>
struct Chains {
  V P[3][3];  // P[r][c] = H[r][c] T_a^(r+c-7) (derivatives r <= c, 1..3): piece a's block at
              // its start; at its end the block is (-1)^(r+c) P (H is symmetric under reversal)
  V Q[3][3];  // its cross block, Q[k][c] = H[k][4+c] T_a^(k+c-7)
  V g[3];     // T_a^(r-7) times its change of positions, r = 1..3
  V W[3];     // rows of adj(S_prev) Q (lanes 0..2 of each half)
  V id;       // 1 / det(S_prev), applied late (the division stays off the chain's path)
  V z[3];     // S_prev^-1 y_prev, or the fixed derivatives at the chain's start
  V p;        // positions at the current waypoint
};

struct Args {
  int N, D, axis0;
  const double* T;
  const double* values;  // (j * 4 + r) * D + d
  double* coefficients;  // (i * D + d) * 8 + power
  SlotStorage* slots;
  double* cost;  // per axis of the group, added to
  bool stream;   // non-temporal stores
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

// The extremes of the pivots seen (determinants, leading cofactors) so that positivity is
// checked once at the end: the round-off can lose it, and the caller then falls back. (A NaN
// pivot passes the selects but makes the cost NaN, which the caller checks too.)
template <class V>
struct Pivots {
  V det_lo = splat<V>(std::numeric_limits<double>::infinity());
  V det_hi = splat<V>(0.0), a_lo = det_lo;
  FF_INLINE void add(V det, V a) {
    det_lo = min(det, det_lo);
    det_hi = max(det, det_hi);
    a_lo = min(a, a_lo);
  }
  bool positive() const {
    for (int l : {0, 4})
      if (!(lane(det_lo, l) > 0.0) || !(lane(a_lo, l) > 0.0) || !std::isfinite(lane(det_hi, l)))
        return false;
    return true;
  }
};

template <class V>
FF_INLINE V broadcast_lane(V x, int k) {  // k a constant once the loops are unrolled
  return k == 0 ? broadcast<0>(x) : k == 1 ? broadcast<1>(x) : broadcast<2>(x);
}
template <class V>  // [x[0], x[1], x[2], x[0]] per half, from three vectors constant in each half
FF_INLINE V row(V x0, V x1, V x2) {
  return in_halves<0, 1, 6, 3>(in_halves<0, 5, 2, 3>(x0, x1), x2);
}
constexpr double parity(int e) {  // (-1)^e
  return e % 2 == 0 ? 1.0 : -1.0;
}

// The terms of one piece (duration T, change of positions dp) that its two waypoints use.
template <class V>
FF_INLINE void piece_terms(V T, V dp, V (*P)[3], V (*Q)[3], V* g) {
  V w[8];
  powers(T, w);
  for (int r = 1; r < 4; ++r)
    for (int c = r; c < 4; ++c) P[r - 1][c - 1] = H4::H[r][c] * w[7 - r - c];
  cross_block(w, Q);
  for (int r = 1; r < 4; ++r) g[r - 1] = w[7 - r] * dp;
}

// One elimination step of both chains at their current waypoints: piece a behind (in st),
// piece b ahead of duration Tb, positions p_next beyond it. Writes the slot and moves the
// chains on by one waypoint. The pivots go to `pivots` (kLeft: both chains' ones; else the
// right chain's only).
template <bool kStream, bool kTuck, bool kLeft = true, class V>
FF_INLINE void eliminate(Chains<V>& st, V Tb, V p_next, Slot<V>& slot, bool stream,
                         Pivots<V>& pivots) {
  V Pb[3][3], Qb[3][3], gb[3];
  piece_terms(Tb, p_next - st.p, Pb, Qb, gb);
  // S = R_a + P_b - Q_a^T S_prev^-1 Q_a on derivatives 1..3.
  V S[3][3];
  for (int r = 0; r < 3; ++r) {
    const V X = st.Q[0][r] * st.W[0] + st.Q[1][r] * st.W[1] + st.Q[2][r] * st.W[2];
    for (int c = r; c < 3; ++c)
      S[r][c] = Pb[r][c] + parity(r + c) * st.P[r][c] - st.id * broadcast_lane(X, c);
  }
  // y: the fixed positions of the three waypoints (translation-invariant: only the changes
  // matter; H[r][4] = (-1)^r H[0][4+r]), less what the previous waypoint passes on.
  V y[3];
  for (int r = 0; r < 3; ++r)
    y[r] = H4::H[0][5 + r] * (st.g[r] - parity(r + 1) * gb[r]) -
           (st.Q[0][r] * st.z[0] + st.Q[1][r] * st.z[1] + st.Q[2][r] * st.z[2]);
  V A[3][3], det;
  adjugate(S, A, det);
  const V id = 1.0 / det;
  if constexpr (kLeft)
    pivots.add(det, A[0][0]);
  else
    pivots.add(halves(splat<V>(1.0), det), halves(splat<V>(1.0), A[0][0]));
  for (int r = 0; r < 3; ++r) {
    st.z[r] = (A[r][0] * y[0] + A[r][1] * y[1] + A[r][2] * y[2]) * id;
    store<kStream>(&slot.z[r], st.z[r], stream);
  }
  V Qrow[3];
  for (int k = 0; k < 3; ++k) Qrow[k] = row(Qb[k][0], Qb[k][1], Qb[k][2]);
  for (int r = 0; r < 3; ++r) {
    st.W[r] = A[r][0] * Qrow[0] + A[r][1] * Qrow[1] + A[r][2] * Qrow[2];
    V G = st.W[r] * id;
    if constexpr (kTuck)
      G = r == 0   ? in_halves<0, 1, 2, 4>(G, st.p)
          : r == 1 ? in_halves<0, 1, 2, 5>(G, st.p)
                   : in_halves<0, 1, 2, 6>(G, st.p);
    store<kStream>(&slot.G[r], G, stream);
  }
  st.id = id;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (c >= r) st.P[r][c] = Pb[r][c];  // the upper triangle is all there is
      st.Q[r][c] = Qb[r][c];
    }
    st.g[r] = gb[r];
  }
  st.p = p_next;
}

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

template <class V, int L, bool kLeft, bool kStream>
FF_INLINE void emit(const Powers<V>& pw, V pa, V pb, const V* ua, const V* ub, double* left,
                    double* right, V& cost, bool stream) {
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
      if constexpr (kLeft) store<kStream>(left + d * 8 + 4 * h, half(rows[d], 0), stream);
      store<kStream>(right + d * 8 + 4 * h, half(rows[d], 1), stream);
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
template <class V, int L, SnapStages kStages, bool kStream, bool kTuck>
FF_INLINE bool snap_kernel(const Args& a) {
  static_assert(sizeof(Slot<V>) == sizeof(SlotStorage));
  static_assert(!kTuck || (kStream && L <= 3));
  Slot<V>* const slots = reinterpret_cast<Slot<V>*>(a.slots);
  const int N = a.N, m = N / 2;
  // The left chain eliminates waypoints 1..m-1, the right one N-1..m+1 (chain waypoint c is
  // original N - c); for odd N the right one takes one step more, alone. Slot s holds step s
  // of both.
  const int pairs = m - 1;
  const bool solo = (N - 1 - m) > pairs;
  const V odd = splat<V>(1.0, -1.0);  // derivatives 1 and 3 change sign under reversal
  const V sign[3] = {odd, splat<V>(1.0), odd};

  Chains<V> st;
  st.p = load_positions<V, L>(a, 1, N - 1);
  piece_terms(durations_at<V>(a, 0), st.p - load_positions<V, L>(a, 0, N), st.P, st.Q, st.g);
  for (int k = 0; k < 3; ++k) st.W[k] = splat<V>(0.0);
  st.id = splat<V>(0.0);
  V ends[3];  // the fixed derivatives at the chains' starts
  for (int r = 0; r < 3; ++r) ends[r] = st.z[r] = load_derivative<V, L>(a, 0, N, r + 1) * sign[r];

  Pivots<V> pivots;
  for (int s = 0; s < pairs; ++s)
    eliminate<kStream, kTuck>(st, durations_at<V>(a, s + 1),
                              load_positions<V, L>(a, s + 2, N - 2 - s), slots[s], a.stream,
                              pivots);
  if (solo) {
    // The right chain alone: the left lanes run a step that is not needed and are restored.
    const Chains<V> left = st;
    eliminate<kStream, kTuck, false>(st, durations_at<V>(a, pairs + 1),
                                     load_positions<V, L>(a, pairs + 2, N - 2 - pairs),
                                     slots[pairs], a.stream, pivots);
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) {
        if (c >= k) st.P[k][c] = halves(left.P[k][c], st.P[k][c]);
        st.Q[k][c] = halves(left.Q[k][c], st.Q[k][c]);
      }
      st.g[k] = halves(left.g[k], st.g[k]);
      st.W[k] = halves(left.W[k], st.W[k]);
      st.z[k] = halves(left.z[k], st.z[k]);
    }
    st.id = halves(left.id, st.id);
    st.p = halves(left.p, st.p);
  }

  // The meeting waypoint m, in the left chain's (original) coordinates: its own blocks from
  // pieces m-1 (the left lanes of st.P) and m (the right lanes), less what both neighbours
  // pass on; the right chain's contribution is reversed, entry (r, c) by (-1)^(r+c), y_r by
  // (-1)^r.
  double S[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) {
      double X[2];
      for (int h = 0; h < 2; ++h) {
        const int l = 4 * h;
        X[h] = lane(st.id, l) * (lane(st.Q[0][r], l) * lane(st.W[0], l + c) +
                                 lane(st.Q[1][r], l) * lane(st.W[1], l + c) +
                                 lane(st.Q[2][r], l) * lane(st.W[2], l + c));
      }
      const double sign_rc = parity(r + c);
      S[r][c] = sign_rc * lane(st.P[r][c], 0) + lane(st.P[r][c], 4) - X[0] - sign_rc * X[1];
    }
  V y[3];
  for (int r = 0; r < 3; ++r) {
    const V passed = st.Q[0][r] * st.z[0] + st.Q[1][r] * st.z[1] + st.Q[2][r] * st.z[2];
    const double sign_r = parity(r + 1);
    y[r] = H4::H[0][5 + r] * (st.g[r] + sign_r * swap_halves(st.g[r])) - passed -
           sign_r * swap_halves(passed);
  }
  double A[3][3], det;
  adjugate(S, A, det);
  if (!(det > 0.0) || !(A[0][0] > 0.0) || !std::isfinite(det) || !pivots.positive()) return false;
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
    V pa;
    if (kTuck && s >= 0) {  // from lane 3 of the slot's rows
      const Slot<V>& slot = slots[s];
      pa = in_halves<0, 1, 7, 7>(in_halves<3, 7, 3, 3>(slot.G[0], slot.G[1]), slot.G[2]);
    } else {
      pa = load_positions<V, L>(a, s + 1, N - 1 - s);
    }
    if constexpr (kStages == SnapStages::everything)
      emit<V, L, kLeft, kStream>(pw, pa, pb, ua, ub, kLeft ? piece(s + 1) : nullptr,
                                 piece(N - 2 - s), cost, a.stream);
    else
      cost += ua[0];
    for (int r = 0; r < 3; ++r) ub[r] = kLeft ? ua[r] : halves(ub[r], ua[r]);
    pb = kLeft ? pa : halves(pb, pa);
  };
  if (solo) back(pairs, std::false_type());  // the right chain's last step
  for (int s = pairs - 1; s >= 0; --s) back(s, std::true_type());
  back(-1, std::true_type());
  store_fence<kStream>(a.stream);
  for (int d = 0; d < L; ++d) a.cost[d] += lane(cost, d) + lane(cost, 4 + d);
  return true;
}

using Kernel = bool (*)(const Args&);

template <int L, SnapStages kStages>
bool snap_portable(const Args& a) {
  return snap_kernel<P8, L, kStages, false, false>(a);
}
#if defined(__x86_64__) && defined(__GNUC__)
template <int L, SnapStages kStages, bool kTuck>
[[gnu::target("avx2,fma")]] bool snap_avx2(const Args& a) {
  return snap_kernel<P8, L, kStages, true, kTuck>(a);
}
template <int L, SnapStages kStages, bool kTuck>
[[gnu::target("avx512f,avx512vl,avx512dq,avx2,fma")]] bool snap_avx512(const Args& a) {
  return snap_kernel<v8, L, kStages, true, kTuck>(a);
}
#endif

// tuck: the positions travel in the slots (arrays beyond the caches, up to 3 axes).
template <SnapStages kStages>
Kernel kernel_for(SnapIsa isa, int lanes, [[maybe_unused]] bool tuck) {
  const auto pick = [&](auto tag) -> Kernel {
    constexpr int L = decltype(tag)::value;
#if defined(__x86_64__) && defined(__GNUC__)
    if constexpr (L <= 3) {
      if (tuck && isa == SnapIsa::avx512) return snap_avx512<L, kStages, true>;
      if (tuck && isa == SnapIsa::avx2) return snap_avx2<L, kStages, true>;
    }
    if (isa == SnapIsa::avx512) return snap_avx512<L, kStages, false>;
    if (isa == SnapIsa::avx2) return snap_avx2<L, kStages, false>;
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
std::atomic<long> fallbacks{0};
constexpr std::size_t kStreamBytes = std::size_t{16} << 20;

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
  // Beyond the caches, the slots and the coefficients go straight to memory.
  const bool stream = static_cast<std::size_t>(N) * (D + 3) * 64 > kStreamBytes;
  for (int axis0 = 0; axis0 < D; axis0 += 4) {
    const int lanes = std::min(4, D - axis0);
    const Args args{N,
                    D,
                    axis0,
                    problem.durations().data(),
                    problem.values().data(),
                    coefficients,
                    slots.data(),
                    out.cost_per_axis.data() + axis0,
                    stream};
    if (!kernel_for<kStages>(isa, lanes, stream)(args)) return false;
  }
  // A NaN pivot slips through the pivot extremes but not through the cost (a sum of squares).
  for (const double c : out.cost_per_axis)
    if (!std::isfinite(c)) return false;
  return true;
}

}  // namespace

bool solve_min_snap(const MinimumDerivativeProblem& problem, MinimumDerivativeSolution& out) {
  if (run<SnapStages::everything>(problem, out)) return true;
  fallbacks.fetch_add(1, std::memory_order_relaxed);
  return false;
}

long min_snap_fallbacks() {
  return fallbacks.load(std::memory_order_relaxed);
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

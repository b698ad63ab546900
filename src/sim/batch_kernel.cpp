// The batched controller and physics loops (batch_kernel.hpp). This file is built with
// -fno-math-errno (CMakeLists.txt): with errno semantics a sqrt must be able to set errno,
// which keeps GCC from vectorising any loop that takes one.
//
// Each loop body is written once (control_lanes, physics_lanes) and compiled three times:
// for AVX-512, for AVX2 + FMA and for the baseline instruction set, chosen at run time.
// The three are bit-identical (the file is built without floating-point contraction, so no
// clone fuses a multiply and an add that the others do not), which keeps a study's results
// independent of the processor as well as of the thread count.
#include "batch_kernel.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace flatflight::sim::detail {

// GCC vectorises the member loops (checked by tests/sim/batch_vectorised.sh); ivdep tells it
// that members do not depend on each other. Clang 14 does not vectorise them (it cannot
// prove the accesses through the array table independent, with or without its
// assume_safety hint); it compiles them as scalar loops, which give the same bits.
#if defined(__GNUC__) && !defined(__clang__)
#define FLATFLIGHT_IVDEP _Pragma("GCC ivdep")
#else
#define FLATFLIGHT_IVDEP
#endif
// The small loops over rotors and axes unroll completely, so that the loop over members is
// the only loop left for the vectoriser.
#define FLATFLIGHT_UNROLL _Pragma("GCC unroll 32")

namespace {

// The single-vehicle path's sums, in Eigen 3.4's order on the baseline x86-64 build, so
// that the regular case gives the same bits: a dot product, and a row of M^T x, sum left to
// right; a row of a 3x3 product M x or M N sums rows 0 and 1 left to right (one SSE2
// packet) and row 2 as x0 + (x1 + x2).
[[gnu::always_inline]] inline double dot3(double a0, double a1, double a2, double b0, double b1,
                                          double b2) {
  return a0 * b0 + a1 * b1 + a2 * b2;
}
[[gnu::always_inline]] inline double product_row(int row, double a0, double a1, double a2,
                                                 double b0, double b1, double b2) {
  return row < 2 ? a0 * b0 + a1 * b1 + a2 * b2 : a0 * b0 + (a1 * b1 + a2 * b2);
}
// std::max / std::min / std::clamp as the single-vehicle code calls them, written out so
// that the comparison (and with it what a tie or a NaN gives) is the same.
[[gnu::always_inline]] inline double max_of(double a, double b) {
  return a < b ? b : a;
}
[[gnu::always_inline]] inline double min_of(double a, double b) {
  return b < a ? b : a;
}
[[gnu::always_inline]] inline double clamp_to(double v, double lo, double hi) {
  return v < lo ? lo : (hi < v ? hi : v);
}

// Conditions combined without short-circuit evaluation: && and || are branches, which keep
// the loops from being vectorised.
[[gnu::always_inline]] inline bool either(bool a, bool b) {
  return (static_cast<unsigned>(a) | static_cast<unsigned>(b)) != 0;
}
[[gnu::always_inline]] inline bool both(bool a, bool b) {
  return (static_cast<unsigned>(a) & static_cast<unsigned>(b)) != 0;
}

// model::Vehicle::mix's largest_feasible_fraction: the largest s in [0, 1] with
// lo <= base + s d <= hi.
[[gnu::always_inline]] inline double feasible_fraction(const double* base, const double* d,
                                                       const double* lo, const double* hi) {
  double s = 1.0;
  FLATFLIGHT_UNROLL
  for (int r = 0; r < kRotors; ++r) {
    const double q = (d[r] > 0.0 ? hi[r] - base[r] : lo[r] - base[r]) / d[r];
    s = both(d[r] != 0.0, q < s) ? q : s;
  }
  return max_of(0.0, s);
}

// J x for a row of J: with kLean (J diagonal) the products with J's zeros are left out,
// which changes no bit of the sum.
template <bool kLean>
[[gnu::always_inline]] inline double inertia_row(int row, const double (&J)[3][3],
                                                 const double (&x)[3]) {
  if constexpr (kLean) {
    return J[row][row] * x[row];
  } else {
    return product_row(row, J[row][0], J[row][1], J[row][2], x[0], x[1], x[2]);
  }
}

// The geometric controller and the mixer (GeometricController::evaluate, Vehicle::mix,
// Vehicle::speeds_from_forces); kLean as for physics_lanes.
template <bool kLean>
[[gnu::always_inline]] inline std::uint64_t control_lanes(double* const* __restrict a,
                                                          std::size_t begin, std::size_t end) {
  std::uint64_t flagged = 0;
  double* const control_flag = a[kControlFlag];
  FLATFLIGHT_IVDEP
  for (std::size_t i = begin; i < end; ++i) {
    const auto at = [&](int f) -> double { return a[f][i]; };
    double R[3][3], w[3], J[3][3];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      w[r] = at(kOmega + r);
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) {
        R[r][c] = at(kAttitude + 3 * r + c);
        J[r][c] = at(kInertia + 3 * r + c);
      }
    }
    const double m = at(kMass), g = at(kGravity);
    // [Lee10] eq. 12: r''_des = r''_T + K_v (v_T - v) + K_p (r_T - r), t = m (r''_des + g e3).
    double t[3];
    FLATFLIGHT_UNROLL
    for (int k = 0; k < 3; ++k) {
      const double acc = at(kRefAcceleration + k) +
                         at(kGainVelocity + k) * (at(kRefVelocity + k) - at(kVelocity + k)) +
                         at(kGainPosition + k) * (at(kRefPosition + k) - at(kPosition + k));
      t[k] = m * (acc + (k == 2 ? g : 0.0));
    }
    double u1 = max_of(dot3(t[0], t[1], t[2], R[0][2], R[1][2], R[2][2]), at(kMinThrust));

    // Desired attitude, regular case (flatness::body_frame_or_limit): b3 = t / |t|,
    // b2 = b3 x c / |b3 x c|, b1 = b2 x b3; the singular cases are flagged.
    const double norm = std::sqrt(dot3(t[0], t[1], t[2], t[0], t[1], t[2]));
    const bool free_fall = either(!(norm >= at(kThrustTolerance)), norm == 0.0);
    const double inv_norm = 1.0 / norm;
    const double b3[3] = {inv_norm * t[0], inv_norm * t[1], inv_norm * t[2]};
    const double cy = at(kRefCosYaw), sy = at(kRefSinYaw);
    const double bc[3] = {b3[1] * 0.0 - b3[2] * sy, b3[2] * cy - b3[0] * 0.0,
                          b3[0] * sy - b3[1] * cy};
    const double s = std::sqrt(dot3(bc[0], bc[1], bc[2], bc[0], bc[1], bc[2]));
    const bool heading_singular = either(!(s >= at(kHeadingTolerance)), s == 0.0);
    const double b2[3] = {bc[0] / s, bc[1] / s, bc[2] / s};
    const double b1[3] = {b2[1] * b3[2] - b2[2] * b3[1], b2[2] * b3[0] - b2[0] * b3[2],
                          b2[0] * b3[1] - b2[1] * b3[0]};
    const double* const Rd_col[3] = {b1, b2, b3};

    // attitude_moment: R^T R_des, e_R = -vee(R^T R_des) [Lee10] eq. 10, e_w [Lee10] eq. 11.
    double RtRd[3][3];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) {
        RtRd[r][c] = dot3(R[0][r], R[1][r], R[2][r], Rd_col[c][0], Rd_col[c][1], Rd_col[c][2]);
      }
    }
    const double e_R[3] = {-(0.5 * (RtRd[2][1] - RtRd[1][2])), -(0.5 * (RtRd[0][2] - RtRd[2][0])),
                           -(0.5 * (RtRd[1][0] - RtRd[0][1]))};
    double w_des_B[3], fb[3], Jw[3];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      w_des_B[r] = product_row(r, RtRd[r][0], RtRd[r][1], RtRd[r][2], at(kRefOmega),
                               at(kRefOmega + 1), at(kRefOmega + 2));
      const double e_w = w[r] - w_des_B[r];
      fb[r] = at(kGainAttitude + r) * e_R[r] + at(kGainRate + r) * e_w;
      Jw[r] = inertia_row<kLean>(r, J, w);
    }
    // u2 = w x J w - J (K_R e_R + K_w e_w) - J (w x w_des_B - R^T R_des w'_des)  [Lee10] eq. 16
    const double cross_w_des[3] = {w[1] * w_des_B[2] - w[2] * w_des_B[1],
                                   w[2] * w_des_B[0] - w[0] * w_des_B[2],
                                   w[0] * w_des_B[1] - w[1] * w_des_B[0]};
    double ff[3];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      ff[r] = cross_w_des[r] - product_row(r, RtRd[r][0], RtRd[r][1], RtRd[r][2], at(kRefOmegaDot),
                                           at(kRefOmegaDot + 1), at(kRefOmegaDot + 2));
    }
    const bool scaled = at(kInertiaScaled) != 0.0, feed_forward = at(kFeedForward) != 0.0;
    double u2[3] = {w[1] * Jw[2] - w[2] * Jw[1], w[2] * Jw[0] - w[0] * Jw[2],
                    w[0] * Jw[1] - w[1] * Jw[0]};
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      const double Jfb = inertia_row<kLean>(r, J, fb);
      u2[r] = u2[r] - (scaled ? Jfb : fb[r]);
    }
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      const double Jff = inertia_row<kLean>(r, J, ff);
      u2[r] = feed_forward ? u2[r] - Jff : u2[r];
    }

    // Attitude priority (control::ThrustRange::clamp).
    double P[kRotors][4], f_lo[kRotors], f_hi[kRotors];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) {
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 4; ++c) P[r][c] = at(kAllocationInverse + 4 * r + c);
      f_lo[r] = at(kForceMin + r);
      f_hi[r] = at(kForceMax + r);
    }
    {
      double lo = -std::numeric_limits<double>::infinity();
      double hi = std::numeric_limits<double>::infinity();
      FLATFLIGHT_UNROLL
      for (int r = 0; r < kRotors; ++r) {
        const double from_moment = dot3(P[r][1], P[r][2], P[r][3], u2[0], u2[1], u2[2]);
        const double inv = at(kInversePerNewton + r);
        lo = max_of(lo, (f_lo[r] - from_moment) * inv);
        hi = min_of(hi, (f_hi[r] - from_moment) * inv);
      }
      const double shaped = lo > hi ? 0.5 * (lo + hi) : clamp_to(u1, lo, hi);
      u1 = at(kAttitudePriority) != 0.0 ? shaped : u1;
    }

    // The saturating mixer (model::Vehicle::mix) for a finite request within its reach.
    const double reach = at(kMixerReach);
    const bool exceptional =
        either(either(!(std::abs(u1) <= reach), !(std::abs(u2[0]) <= 0.5 * reach)),
               either(!(std::abs(u2[1]) <= 0.5 * reach), !(std::abs(u2[2]) <= reach)));
    double f[kRotors];
    bool inside = true;
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) {
      f[r] = P[r][0] * u1 + P[r][1] * u2[0] + P[r][2] * u2[1] + P[r][3] * u2[2];
      inside = both(inside, both(f[r] - f_lo[r] >= 0.0, f_hi[r] - f[r] >= 0.0));
    }
    const double thrust = clamp_to(u1, at(kThrustLow), at(kThrustHigh));
    double F[kRotors], roll_pitch[kRotors], yaw[kRotors];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) {
      F[r] = min_of(max_of(P[r][0] * thrust, f_lo[r]), f_hi[r]);
      roll_pitch[r] = P[r][1] * u2[0] + P[r][2] * u2[1];
      yaw[r] = P[r][3] * u2[2];
    }
    const double s_roll_pitch = feasible_fraction(F, roll_pitch, f_lo, f_hi);
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) F[r] = F[r] + s_roll_pitch * roll_pitch[r];
    const double s_yaw = feasible_fraction(F, yaw, f_lo, f_hi);
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) {
      F[r] = min_of(max_of(F[r] + s_yaw * yaw[r], f_lo[r]), f_hi[r]);
      const double force = inside ? f[r] : F[r];
      // Vehicle::speeds_from_forces: rotors do not reverse.
      a[kRotorCommand + r][i] = std::sqrt(max_of(0.0, force) / at(kThrustCoefficient + r));
    }
    const bool flag = either(either(free_fall, heading_singular), exceptional);
    control_flag[i] = flag ? 1.0 : 0.0;
    flagged |= flag ? 1u : 0u;

    // The norms a divergence check compares, as Eigen's norm() gives them, and whether the
    // state is finite (x * 0 is 0 for every finite x and NaN otherwise).
    double dp[3], v[3], nonfinite = 0.0;
    FLATFLIGHT_UNROLL
    for (int k = 0; k < 3; ++k) {
      dp[k] = at(kPosition + k) - at(kRefPosition + k);
      v[k] = at(kVelocity + k);
      nonfinite = nonfinite + at(kPosition + k) * 0.0 + v[k] * 0.0 + w[k] * 0.0 + R[k][0] * 0.0 +
                  R[k][1] * 0.0 + R[k][2] * 0.0;
    }
    a[kCheckPositionError][i] = std::sqrt(dot3(dp[0], dp[1], dp[2], dp[0], dp[1], dp[2]));
    a[kCheckSpeed][i] = std::sqrt(dot3(v[0], v[1], v[2], v[0], v[1], v[2]));
    a[kCheckBodyRate][i] = std::sqrt(dot3(w[0], w[1], w[2], w[0], w[1], w[2]));
    a[kCheckFinite][i] = nonfinite == 0.0 ? 1.0 : 0.0;
  }
  return flagged;
}

// The state of one member as RK4 carries it: p (0..2), v (3..5), R row-major (6..14),
// w (15..17); a derivative has the same layout.
inline constexpr int kStateSize = 18;
inline constexpr int kP = 0, kV = 3, kR = 6, kW = 15;

// One RK4 step (model::Integrator::step). kLean: every member of the block has a diagonal
// inertia and no drag; the single-vehicle path then adds exact zeros where this leaves
// terms out, so both forms give the same bits.
template <bool kLean>
[[gnu::always_inline]] inline std::uint64_t physics_lanes(double* const* __restrict a,
                                                          std::size_t begin, std::size_t end,
                                                          double h) {
  const double half_h = 0.5 * h, sixth_h = h / 6.0;
  std::uint64_t flagged = 0;
  FLATFLIGHT_IVDEP
  for (std::size_t i = begin; i < end; ++i) {
    const auto at = [&](int f) -> double { return a[f][i]; };
    double J[3][3], J_inv[3][3];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) {
        J[r][c] = at(kInertia + 3 * r + c);
        J_inv[r][c] = at(kInertiaInverse + 3 * r + c);
      }
    }
    const double m = at(kMass), g = at(kGravity);

    // Exact motor lag at the stage times 0, h/2 and h; the wrench [u1; u2] at each
    // (Vehicle::wrench_from_speeds: rotor forces kF w^2 times the allocation's columns).
    double wrench[3][4];
    double w_full[kRotors];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) {
      const double w_cmd = at(kRotorCommand + r), w0 = at(kRotorSpeed + r);
      const double decay[3] = {at(kDecayStart + r), at(kDecayHalf + r), at(kDecayFull + r)};
      const double kF = at(kThrustCoefficient + r);
      FLATFLIGHT_UNROLL
      for (int stage = 0; stage < 3; ++stage) {
        const double speed = w_cmd + decay[stage] * (w0 - w_cmd);
        if (stage == 2) w_full[r] = speed;
        const double force = kF * speed * speed;
        wrench[stage][0] = r == 0 ? force : wrench[stage][0] + force;
        FLATFLIGHT_UNROLL
        for (int k = 1; k < 4; ++k) {
          const double part = force * at(kAllocation + kRotors * (k - 1) + r);
          wrench[stage][k] = r == 0 ? part : wrench[stage][k] + part;
        }
      }
    }

    double x0[kStateSize];
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      x0[kP + r] = at(kPosition + r);
      x0[kV + r] = at(kVelocity + r);
      x0[kW + r] = at(kOmega + r);
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) x0[kR + 3 * r + c] = at(kAttitude + 3 * r + c);
    }
    // model::rigid_body_derivative.
    const auto derivative = [&](const double(&x)[kStateSize], const double(&u)[4],
                                double(&d)[kStateSize]) {
      const auto R = [&](int r, int c) { return x[kR + 3 * r + c]; };
      const double w[3] = {x[kW], x[kW + 1], x[kW + 2]};
      // Thrust (0, 0, u1) less the body drag -D v_B - C |v_B| v_B, v_B = R^T v.
      double force_B[3] = {0.0, 0.0, u[0]};
      if constexpr (!kLean) {
        FLATFLIGHT_UNROLL
        for (int c = 0; c < 3; ++c) {
          const double v_B = dot3(R(0, c), R(1, c), R(2, c), x[kV], x[kV + 1], x[kV + 2]);
          const double drag =
              at(kLinearDrag + c) * v_B + at(kQuadraticDrag + c) * (std::abs(v_B) * v_B);
          force_B[c] = force_B[c] - drag;
        }
      }
      FLATFLIGHT_UNROLL
      for (int r = 0; r < 3; ++r) {
        d[kP + r] = x[kV + r];
        const double thrust_W =
            kLean ? R(r, 2) * force_B[2]
                  : product_row(r, R(r, 0), R(r, 1), R(r, 2), force_B[0], force_B[1], force_B[2]);
        d[kV + r] = thrust_W / m;
        // R' = R hat(w)
        d[kR + 3 * r + 0] = R(r, 1) * w[2] - R(r, 2) * w[1];
        d[kR + 3 * r + 1] = R(r, 2) * w[0] - R(r, 0) * w[2];
        d[kR + 3 * r + 2] = R(r, 0) * w[1] - R(r, 1) * w[0];
      }
      d[kV + 2] = d[kV + 2] - g;
      // J w' = u2 - w x J w
      double Jw[3];
      FLATFLIGHT_UNROLL
      for (int r = 0; r < 3; ++r) Jw[r] = inertia_row<kLean>(r, J, w);
      const double rhs[3] = {u[1] - (w[1] * Jw[2] - w[2] * Jw[1]),
                             u[2] - (w[2] * Jw[0] - w[0] * Jw[2]),
                             u[3] - (w[0] * Jw[1] - w[1] * Jw[0])};
      FLATFLIGHT_UNROLL
      for (int r = 0; r < 3; ++r) d[kW + r] = inertia_row<kLean>(r, J_inv, rhs);
    };
    // The stages, with the RK4 sum x0 + h/6 (k1 + 2 (k2 + k3) + k4) taken in that order but
    // folded as soon as its terms exist, so that fewer of them are live at once.
    double x[kStateSize], k[kStateSize], k1[kStateSize], sum[kStateSize];
    const auto advance = [&](const double(&d)[kStateSize], double step) {
      FLATFLIGHT_UNROLL
      for (int j = 0; j < kStateSize; ++j) x[j] = x0[j] + step * d[j];
    };
    derivative(x0, wrench[0], k1);
    advance(k1, half_h);
    derivative(x, wrench[1], k);  // k2
    advance(k, half_h);
    FLATFLIGHT_UNROLL
    for (int j = 0; j < kStateSize; ++j) sum[j] = k[j];
    derivative(x, wrench[1], k);  // k3
    advance(k, h);
    FLATFLIGHT_UNROLL
    for (int j = 0; j < kStateSize; ++j) {
      const double k2_plus_k3 = sum[j] + k[j];
      sum[j] = k1[j] + (k2_plus_k3 + k2_plus_k3);  // 2 (k2 + k3), exactly
    }
    derivative(x, wrench[2], k);  // k4
    FLATFLIGHT_UNROLL
    for (int j = 0; j < kStateSize; ++j) x[j] = x0[j] + sixth_h * (sum[j] + k[j]);

    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      a[kPosition + r][i] = x[kP + r];
      a[kVelocity + r][i] = x[kV + r];
      a[kOmega + r][i] = x[kW + r];
    }
    // Back onto SO(3): one Newton-Schulz step R (3 I - R^T R) / 2 while the drift is small.
    const auto R = [&](int r, int c) { return x[kR + 3 * r + c]; };
    double M[3][3], drift = 0.0;
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) {
        M[r][c] = dot3(R(0, r), R(1, r), R(2, r), R(0, c), R(1, c), R(2, c));
        drift = max_of(drift, std::abs(M[r][c] - (r == c ? 1.0 : 0.0)));
      }
    }
    const bool small_drift = drift < 1e-7;
    FLATFLIGHT_UNROLL
    for (int r = 0; r < 3; ++r) {
      FLATFLIGHT_UNROLL
      for (int c = 0; c < 3; ++c) {
        const double projected = product_row(
            r, 0.5 * R(r, 0), 0.5 * R(r, 1), 0.5 * R(r, 2), (c == 0 ? 3.0 : 0.0) - M[0][c],
            (c == 1 ? 3.0 : 0.0) - M[1][c], (c == 2 ? 3.0 : 0.0) - M[2][c]);
        a[kAttitude + 3 * r + c][i] = small_drift ? projected : R(r, c);
      }
    }
    FLATFLIGHT_UNROLL
    for (int r = 0; r < kRotors; ++r) a[kRotorSpeed + r][i] = w_full[r];
    a[kPhysicsFlag][i] = small_drift ? 0.0 : 1.0;
    flagged |= small_drift ? 0u : 1u;
  }
  return flagged;
}

#if defined(__x86_64__)
#define FLATFLIGHT_BATCH_X86 1
#define FLATFLIGHT_AVX512 gnu::target("avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")
#define FLATFLIGHT_AVX2 gnu::target("avx2,fma")
template <bool kLean>
[[FLATFLIGHT_AVX512]] std::uint64_t control_avx512(Lanes a, std::size_t begin, std::size_t end) {
  return control_lanes<kLean>(a, begin, end);
}
template <bool kLean>
[[FLATFLIGHT_AVX2]] std::uint64_t control_avx2(Lanes a, std::size_t begin, std::size_t end) {
  return control_lanes<kLean>(a, begin, end);
}
template <bool kLean>
[[FLATFLIGHT_AVX512]] std::uint64_t physics_avx512(Lanes a, std::size_t begin, std::size_t end,
                                                   double h) {
  return physics_lanes<kLean>(a, begin, end, h);
}
template <bool kLean>
[[FLATFLIGHT_AVX2]] std::uint64_t physics_avx2(Lanes a, std::size_t begin, std::size_t end,
                                               double h) {
  return physics_lanes<kLean>(a, begin, end, h);
}
#endif
template <bool kLean>
std::uint64_t control_portable(Lanes a, std::size_t begin, std::size_t end) {
  return control_lanes<kLean>(a, begin, end);
}
template <bool kLean>
std::uint64_t physics_portable(Lanes a, std::size_t begin, std::size_t end, double h) {
  return physics_lanes<kLean>(a, begin, end, h);
}

// Runs `run(lean, b, e)` over the stretches of [begin, end) whose blocks share a variant.
template <class Run>
void by_variant(const std::uint8_t* lean_blocks, std::size_t begin, std::size_t end, Run run) {
  for (std::size_t b = begin; b < end;) {
    const bool lean = lean_blocks[b / kLaneBlock] != 0;
    std::size_t e = b + kLaneBlock;
    while (e < end && (lean_blocks[e / kLaneBlock] != 0) == lean) e += kLaneBlock;
    run(lean, b, e);
    b = e;
  }
}

}  // namespace

Isa detect_isa() {
#if defined(FLATFLIGHT_BATCH_X86)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw")) {
    return Isa::kAvx512;
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Isa::kAvx2;
#endif
  return Isa::kPortable;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kAvx512:
      return "avx512";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kPortable:
      break;
  }
  return "portable";
}

bool control_kernel(Isa isa, Lanes a, const std::uint8_t* lean_blocks, std::size_t begin,
                    std::size_t end) {
  std::uint64_t flagged = 0;
  by_variant(lean_blocks, begin, end, [&](bool lean, std::size_t b, std::size_t e) {
#if defined(FLATFLIGHT_BATCH_X86)
    if (isa == Isa::kAvx512) {
      flagged |= lean ? control_avx512<true>(a, b, e) : control_avx512<false>(a, b, e);
      return;
    }
    if (isa == Isa::kAvx2) {
      flagged |= lean ? control_avx2<true>(a, b, e) : control_avx2<false>(a, b, e);
      return;
    }
#endif
    flagged |= lean ? control_portable<true>(a, b, e) : control_portable<false>(a, b, e);
  });
  return flagged != 0;
}

bool physics_kernel(Isa isa, Lanes a, const std::uint8_t* lean_blocks, std::size_t begin,
                    std::size_t end, double h) {
  std::uint64_t flagged = 0;
  by_variant(lean_blocks, begin, end, [&](bool lean, std::size_t b, std::size_t e) {
#if defined(FLATFLIGHT_BATCH_X86)
    if (isa == Isa::kAvx512) {
      flagged |= lean ? physics_avx512<true>(a, b, e, h) : physics_avx512<false>(a, b, e, h);
      return;
    }
    if (isa == Isa::kAvx2) {
      flagged |= lean ? physics_avx2<true>(a, b, e, h) : physics_avx2<false>(a, b, e, h);
      return;
    }
#endif
    flagged |= lean ? physics_portable<true>(a, b, e, h) : physics_portable<false>(a, b, e, h);
  });
  return flagged != 0;
}

}  // namespace flatflight::sim::detail

#pragma once
// Library-internal: the 3D flatness map written once over a scalar type T, so that the
// same formulas give the point map (T = double) and the interval enclosures that the
// feasibility check certifies with (T = Interval, interval.hpp).
//
// Every quantity is carried with its time derivatives up to order K (K = 3 for omega_ddot
// and the rotor-speed rates, K = 2 for omega_dot and the moments). The unit vectors come
// from exact derivatives of u = x / |x| (normalize_derivatives), the frame from [MK11]
// b3 = t/|t|, b2 = b3 x c / |b3 x c|, b1 = b2 x b3 (docs/math.md), and the body rates from
// R^T R' = hat(omega): with R' = R hat(omega), b3' = R (omega x e3) = q b1 - p b2 and
// b2' = R (omega x e2) = -r b1 + p b3, so p = -b2.b3', q = b1.b3', r = -b1.b2'.
// No r ~ psi' (e3.b3) shortcut (docs/math.md).
#include <array>
#include <cmath>

namespace flatflight::flatness::detail {

template <class T>
struct Vec3 {
  T x, y, z;
};

template <class T>
inline Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
inline Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T, class S>
inline Vec3<T> operator*(const S& s, const Vec3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
inline T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

inline double square(double v) {
  return v * v;
}
inline double square_root(double v) {
  return std::sqrt(v);
}

template <class T>
inline T norm_squared(const Vec3<T>& a) {
  return square(a.x) + square(a.y) + square(a.z);
}

// Binomial coefficients for the Leibniz rule up to order 3.
inline constexpr double kBinomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};

template <class T, int K>
using Jet3 = std::array<Vec3<T>, K + 1>;  // a vector and its derivatives 0..K
template <class T, int K>
using Jet = std::array<T, K + 1>;  // a scalar and its derivatives 0..K

// (a x b)^(k) by the Leibniz rule.
template <class T, int K>
inline Jet3<T, K> cross_jet(const Jet3<T, K>& a, const Jet3<T, K>& b) {
  Jet3<T, K> out;
  for (int k = 0; k <= K; ++k) {
    out[k] = cross(a[0], b[k]);
    for (int i = 1; i <= k; ++i) out[k] = out[k] + kBinomial[k][i] * cross(a[i], b[k - i]);
  }
  return out;
}

// Derivatives of nu = |x| and u = x / nu from those of x (x = nu u, u.u = 1):
//   nu' = u.x',  u' = (x' - nu' u) / nu
//   nu'' = u.x'' + nu |u'|^2,  u'' = (x'' - nu'' u - 2 nu' u') / nu
//   nu''' = u.x''' + 3 nu' |u'|^2 + 3 nu u'.u'',  u''' = (x''' - nu''' u - 3 nu'' u' - 3 nu' u'') /
//   nu
// (from u.u' = 0, u.u'' = -|u'|^2, u.u''' = -3 u'.u''). The caller has checked nu > 0.
template <class T, int K>
inline void normalize_derivatives(const Jet3<T, K>& x, const T& nu0, Jet<T, K>& nu, Jet3<T, K>& u) {
  const T inv = T(1.0) / nu0;
  nu[0] = nu0;
  u[0] = inv * x[0];
  if constexpr (K >= 1) {
    nu[1] = dot(u[0], x[1]);
    u[1] = inv * (x[1] - nu[1] * u[0]);
  }
  if constexpr (K >= 2) {
    const T u1u1 = norm_squared(u[1]);
    nu[2] = dot(u[0], x[2]) + nu[0] * u1u1;
    u[2] = inv * (x[2] - nu[2] * u[0] - (2.0 * nu[1]) * u[1]);
    if constexpr (K >= 3) {
      nu[3] = dot(u[0], x[3]) + (3.0 * nu[1]) * u1u1 + (3.0 * nu[0]) * dot(u[1], u[2]);
      u[3] = inv * (x[3] - nu[3] * u[0] - (3.0 * nu[2]) * u[1] - (3.0 * nu[1]) * u[2]);
    }
  }
}

enum class CoreStatus { kOk, kFreeFall, kHeadingParallel };

// Inputs: the thrust vector per unit mass t = a + g e3 and its derivatives (j, s, crackle),
// the heading c = [cos psi, sin psi, 0] through cos/sin of psi and psi's derivatives.
// Tolerances are compared with nu0 = |t| and |b3 x c| (for intervals: their lower bounds,
// via the caller-supplied `positive` predicate).
template <class T, int K>
struct CoreInput {
  Jet3<T, K> thrust_vector;  // t, t', t'', ... (per unit mass)
  T cos_yaw, sin_yaw;
  Jet<T, K> yaw;  // psi, psi', psi'', psi''' (psi itself unused beyond cos/sin)
};

template <class T, int K>
struct CoreOutput {
  Jet3<T, K> b1, b2, b3;
  Jet<T, K> thrust_per_mass;  // |t| and its derivatives: u1 / m, u1' / m, ...
  // omega and its derivatives 0..K-1 (omega needs b' so one order is used up).
  std::array<Vec3<T>, K> omega;
};

template <class T, int K, class Positive>
inline CoreStatus flatness_core(const CoreInput<T, K>& in, double thrust_tolerance,
                                double heading_tolerance, Positive positive,
                                CoreOutput<T, K>& out) {
  const T t_norm = square_root(norm_squared(in.thrust_vector[0]));
  if (!positive(t_norm, thrust_tolerance)) return CoreStatus::kFreeFall;
  normalize_derivatives<T, K>(in.thrust_vector, t_norm, out.thrust_per_mass, out.b3);

  // Heading c and its derivatives; cp = e3 x c = dc/dpsi.
  const T zero(0.0);
  const Vec3<T> c0{in.cos_yaw, in.sin_yaw, zero};
  const Vec3<T> cp{zero - in.sin_yaw, in.cos_yaw, zero};
  Jet3<T, K> c;
  c[0] = c0;
  if constexpr (K >= 1) c[1] = in.yaw[1] * cp;
  if constexpr (K >= 2) c[2] = in.yaw[2] * cp - square(in.yaw[1]) * c0;
  if constexpr (K >= 3) {
    c[3] = (in.yaw[3] - in.yaw[1] * square(in.yaw[1])) * cp - (3.0 * in.yaw[1] * in.yaw[2]) * c0;
  }
  const Jet3<T, K> n = cross_jet<T, K>(out.b3, c);
  const T n_norm = square_root(norm_squared(n[0]));
  if (!positive(n_norm, heading_tolerance)) return CoreStatus::kHeadingParallel;
  Jet<T, K> n_nu;
  normalize_derivatives<T, K>(n, n_norm, n_nu, out.b2);
  out.b1 = cross_jet<T, K>(out.b2, out.b3);

  // omega^(k) = Leibniz on p = -b2.b3', q = b1.b3', r = -b1.b2'.
  for (int k = 0; k < K; ++k) {
    T p = dot(out.b2[0], out.b3[k + 1]);
    T q = dot(out.b1[0], out.b3[k + 1]);
    T r = dot(out.b1[0], out.b2[k + 1]);
    for (int i = 1; i <= k; ++i) {
      const double b = kBinomial[k][i];
      p = p + b * dot(out.b2[i], out.b3[k + 1 - i]);
      q = q + b * dot(out.b1[i], out.b3[k + 1 - i]);
      r = r + b * dot(out.b1[i], out.b2[k + 1 - i]);
    }
    out.omega[k] = Vec3<T>{zero - p, q, zero - r};
  }
  return CoreStatus::kOk;
}

}  // namespace flatflight::flatness::detail

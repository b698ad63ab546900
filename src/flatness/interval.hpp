#pragma once
// Library-internal: closed intervals [lo, hi] with the arithmetic the flatness core needs,
// so that evaluating the core on interval inputs encloses every value the map takes over a
// time interval (the inclusion property: each operation's result contains the operation
// applied to any members of its operands).
//
// Rounding is to nearest, not outward: an enclosure can miss by a few ulps of its bounds.
// The feasibility check covers that with its tolerance (FeasibilityOptions::tolerance,
// many orders of magnitude above 1e-16 relative).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace flatflight::flatness::detail {

struct Interval {
  double lo = 0.0, hi = 0.0;
  Interval() = default;
  explicit Interval(double v) : lo(v), hi(v) {}
  Interval(double l, double h) : lo(l), hi(h) {}
  double width() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
  double magnitude() const { return std::max(std::abs(lo), std::abs(hi)); }
};

inline Interval operator+(const Interval& a, const Interval& b) {
  return {a.lo + b.lo, a.hi + b.hi};
}
inline Interval operator-(const Interval& a, const Interval& b) {
  return {a.lo - b.hi, a.hi - b.lo};
}
inline Interval operator-(const Interval& a) {
  return {-a.hi, -a.lo};
}
inline Interval operator*(const Interval& a, const Interval& b) {
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  return {std::min({p1, p2, p3, p4}), std::max({p1, p2, p3, p4})};
}
inline Interval operator*(double s, const Interval& a) {
  return s >= 0.0 ? Interval{s * a.lo, s * a.hi} : Interval{s * a.hi, s * a.lo};
}
inline Interval operator*(const Interval& a, double s) {
  return s * a;
}
// Division only by intervals not containing 0 (the core checks |t| and |b3 x c| first).
inline Interval operator/(const Interval& a, const Interval& b) {
  return a * Interval{1.0 / b.hi, 1.0 / b.lo};
}
inline Interval operator+(const Interval& a, double s) {
  return {a.lo + s, a.hi + s};
}

inline Interval square(const Interval& a) {
  const double l2 = a.lo * a.lo, h2 = a.hi * a.hi;
  if (a.lo >= 0.0) return {l2, h2};
  if (a.hi <= 0.0) return {h2, l2};
  return {0.0, std::max(l2, h2)};
}
inline Interval square_root(const Interval& a) {
  return {std::sqrt(std::max(0.0, a.lo)), std::sqrt(std::max(0.0, a.hi))};
}
inline Interval hull(const Interval& a, const Interval& b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

// cos over [lo, hi]: the endpoint values, widened to +-1 where a multiple of pi lies inside.
inline Interval cos(const Interval& a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (a.width() >= two_pi) return {-1.0, 1.0};
  const double c1 = std::cos(a.lo), c2 = std::cos(a.hi);
  Interval r{std::min(c1, c2), std::max(c1, c2)};
  if (std::ceil(a.lo / two_pi) * two_pi <= a.hi) r.hi = 1.0;
  if (std::ceil((a.lo - std::numbers::pi) / two_pi) * two_pi + std::numbers::pi <= a.hi) {
    r.lo = -1.0;
  }
  return r;
}
inline Interval sin(const Interval& a) {
  return cos(Interval{a.lo - 0.5 * std::numbers::pi, a.hi - 0.5 * std::numbers::pi});
}

}  // namespace flatflight::flatness::detail

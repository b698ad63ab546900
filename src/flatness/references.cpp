#include "flatflight/flatness/references.hpp"

#include <cmath>
#include <numbers>

#include "flatflight/error.hpp"

namespace flatflight::flatness {

FlatOutput SinusoidalReference::at(double t) const {
  double d[4][6] = {};
  for (int axis = 0; axis < 4; ++axis) {
    d[axis][0] = offset[axis];
    for (const SinusoidTerm& term : terms[axis]) {
      // d^n sin(theta) = sin(theta + n pi / 2): sin, cos, -sin, -cos, ...
      const double theta = term.frequency * t + term.phase;
      const double sn = std::sin(theta), cs = std::cos(theta);
      const double cycle[4] = {sn, cs, -sn, -cs};
      double scale = term.amplitude;
      for (int n = 0; n < 6; ++n, scale *= term.frequency) d[axis][n] += scale * cycle[n % 4];
    }
  }
  d[3][0] += yaw_rate * t;
  d[3][1] += yaw_rate;
  FlatOutput f;
  f.time = t;
  Vector3d* const v[6] = {&f.position, &f.velocity, &f.acceleration, &f.jerk, &f.snap, &f.crackle};
  for (int n = 0; n < 6; ++n) *v[n] = Vector3d(d[0][n], d[1][n], d[2][n]);
  f.yaw = d[3][0];
  f.yaw_rate = d[3][1];
  f.yaw_acceleration = d[3][2];
  f.yaw_jerk = d[3][3];
  return f;
}

DerivativeBounds SinusoidalReference::bounds() const {
  DerivativeBounds b;
  for (int axis = 0; axis < 4; ++axis) {
    double sum = 0.0;
    for (const SinusoidTerm& term : terms[axis]) {
      sum += std::abs(term.amplitude) * std::pow(std::abs(term.frequency), axis < 3 ? 5 : 3);
    }
    if (axis < 3) {
      b.max_crackle = std::max(b.max_crackle, sum);
    } else {
      b.max_yaw_jerk = sum;
    }
  }
  return b;
}

std::vector<std::string> builtin_reference_names() {
  return {"circle", "figure8", "lissajous"};
}

SinusoidalReference builtin_reference(std::string_view name) {
  constexpr double pi = std::numbers::pi;
  SinusoidalReference r;
  r.name = std::string(name);
  if (name == "circle") {
    r.period = 4.0;
    const double w = 2.0 * pi / r.period;
    r.terms[0] = {{1.0, w, pi / 2}};  // cos(w t)
    r.terms[1] = {{1.0, w, 0.0}};     // sin(w t)
    r.offset[2] = 1.0;
    r.offset[3] = pi / 2;  // facing along the velocity, which leads the radius by pi/2
    r.yaw_rate = w;
  } else if (name == "figure8") {
    r.period = 6.0;
    const double w = 2.0 * pi / r.period;
    r.terms[0] = {{1.5, w, 0.0}};
    r.terms[1] = {{0.75, 2.0 * w, 0.0}};
    r.offset[2] = 1.0;
    r.terms[3] = {{0.5, w, 0.0}};
  } else if (name == "lissajous") {
    r.period = 10.0;
    const double w = 2.0 * pi / r.period;
    r.terms[0] = {{1.2, 3.0 * w, 0.0}};
    r.terms[1] = {{1.2, 2.0 * w, pi / 2}};
    r.terms[2] = {{0.3, w, 0.0}};
    r.offset[2] = 1.0;
    r.terms[3] = {{0.8, w, 0.0}};
  } else {
    std::string known;
    for (const std::string& n : builtin_reference_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("reference",
                     "unknown reference '" + std::string(name) + "' (known: " + known + ")");
  }
  return r;
}

}  // namespace flatflight::flatness

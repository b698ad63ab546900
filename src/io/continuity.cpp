#include "continuity.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "flatflight/error.hpp"

namespace flatflight::io::detail {
namespace {

constexpr int kMaxSampled = 4096;

// Significant digits and digits after the decimal point of v's shortest decimal form.
void shortest_digits(double v, int& significant, int& decimals) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  const std::string_view s(buf, static_cast<std::size_t>(r.ptr - buf));
  const std::size_t e = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, e);
  const int exponent =
      e == std::string_view::npos ? 0 : std::atoi(std::string(s.substr(e + 1)).c_str());
  const std::size_t point = mantissa.find('.');
  const int after_point =
      point == std::string_view::npos ? 0 : static_cast<int>(mantissa.size() - point - 1);
  decimals = std::max(0, after_point - exponent);
  std::string digits;
  for (const char c : mantissa) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const std::size_t first = digits.find_first_not_of('0');
  const std::size_t last = digits.find_last_not_of('0');
  significant = first == std::string::npos ? 0 : static_cast<int>(last - first + 1);
}

double falling_factorial(int j, int r) {
  double f = 1.0;
  for (int m = j - r + 1; m <= j; ++m) f *= m;
  return f;
}

bool is_yaw(const std::vector<std::string>& names, int axis) {
  return axis < static_cast<int>(names.size()) && names[axis] == "yaw";
}

bool is_spatial(const std::vector<std::string>& names, int axis) {
  if (axis >= static_cast<int>(names.size())) return false;
  const std::string& n = names[axis];
  return n == "x" || n == "y" || n == "z";
}

std::string quantity(const std::vector<std::string>& names, int axis, int r) {
  static const char* spatial[] = {"position", "velocity", "acceleration", "jerk", "snap"};
  static const char* yaw[] = {"yaw", "yaw rate", "yaw acceleration", "yaw jerk", "yaw snap"};
  if (r <= 4 && is_spatial(names, axis)) return spatial[r];
  if (r <= 4 && is_yaw(names, axis)) return yaw[r];
  return r == 0 ? "value" : "derivative " + std::to_string(r);
}

std::string unit(const std::vector<std::string>& names, int axis, int r) {
  std::string u;
  if (is_spatial(names, axis)) {
    u = " m";
  } else if (is_yaw(names, axis)) {
    u = " rad";
  } else {
    return "";
  }
  if (r == 1) u += "/s";
  if (r > 1) u += "/s^" + std::to_string(r);
  return u;
}

std::string axis_name(const std::vector<std::string>& names, int axis) {
  return axis < static_cast<int>(names.size()) ? names[axis] : "axis " + std::to_string(axis);
}

}  // namespace

double PrintedPrecision::relative() const {
  return 0.5 * std::pow(10.0, 1 - digits);
}

double PrintedPrecision::absolute() const {
  // Integers and numbers of 1..3 decimals are taken as printed to 4 decimals, as digits are
  // taken as at least 4: a hand-written "50" is exact, not a rounded 50.4.
  return 0.5 * std::pow(10.0, -std::max(decimals, 4));
}

PrintedPrecision estimate_precision(std::span<const double> durations,
                                    std::span<const double> coefficients) {
  const std::size_t total = durations.size() + coefficients.size();
  const std::size_t stride = std::max<std::size_t>(1, total / kMaxSampled);
  std::vector<int> digits;
  int decimals = 0;
  for (std::size_t k = 0; k < total; k += stride) {
    const double v = k < durations.size() ? durations[k] : coefficients[k - durations.size()];
    if (v == 0.0 || !std::isfinite(v)) continue;
    int s = 0, d = 0;
    shortest_digits(v, s, d);
    digits.push_back(s);
    decimals = std::max(decimals, d);
  }
  PrintedPrecision p;
  if (digits.empty()) return p;
  const std::size_t at = (digits.size() * 9 + 9) / 10 - 1;  // ceil(0.9 n) - 1
  std::nth_element(digits.begin(), digits.begin() + static_cast<std::ptrdiff_t>(at), digits.end());
  p.digits = std::clamp(digits[at], 4, 17);
  p.decimals = decimals;
  return p;
}

ContinuityCheck check_continuity(const trajectory::PiecewisePolynomial& traj,
                                 const std::vector<std::string>& names) {
  ContinuityCheck out;
  out.precision = estimate_precision(traj.durations(), traj.coefficients());
  const double eps = out.precision.relative();
  const double quantum = out.precision.absolute();
  const int n = traj.degree();
  const int dim = traj.dimension();
  const int pieces = traj.piece_count();
  const int top = std::min(n, 4);  // derivatives checked for overflow (the flatness map's)
  const int meet = std::min(n, kWarnThrough);
  const auto c = traj.coefficients();
  const auto coefficient = [&](int i, int d, int j) {
    return c[(static_cast<std::size_t>(i) * dim + d) * (n + 1) + j];
  };
  std::vector<double> powers(n + 1);
  // Position-level scale of each piece and axis: sum_j |c_j| T^j, at least |p| on the piece.
  std::vector<double> position_scale(static_cast<std::size_t>(pieces) * dim);
  for (int i = 0; i < pieces; ++i) {
    const double T = traj.duration(i);
    for (int d = 0; d < dim; ++d) {
      double s = 0.0, power = 1.0;
      for (int j = 0; j <= n; ++j, power *= T) s += std::abs(coefficient(i, d, j)) * power;
      position_scale[static_cast<std::size_t>(i) * dim + d] = s;
    }
  }
  std::optional<Discontinuity> jerk, turn;
  int jerk_count = 0, turn_count = 0;
  for (int i = 0; i < pieces && !out.error; ++i) {
    const double T = traj.duration(i);
    powers[0] = 1.0;
    for (int j = 1; j <= n; ++j) powers[j] = powers[j - 1] * T;
    const bool last = i + 1 == pieces;
    const double T_short = last ? T : std::min(T, traj.duration(i + 1));
    for (int r = 0; r <= top && !out.error; ++r) {
      for (int d = 0; d < dim && !out.error; ++d) {
        // p^(r)(T) = sum_j c_j j!/(j-r)! T^(j-r): its terms' magnitudes set the scale.
        double end = 0.0, scale = 0.0, sensitivity = 0.0, duration_sensitivity = 0.0;
        double coefficient_sum = 0.0;
        for (int j = r; j <= n; ++j) {
          const double f = falling_factorial(j, r) * powers[j - r];
          const double term = coefficient(i, d, j) * f;
          end += term;
          scale += std::abs(term);
          sensitivity += f;
          duration_sensitivity += (j - r) * std::abs(term) / T;
          coefficient_sum += std::abs(coefficient(i, d, j));
        }
        if (!std::isfinite(scale) || !std::isfinite(coefficient_sum)) {
          Discontinuity bad;
          bad.piece = i, bad.axis = d, bad.derivative = r, bad.overflow = true;
          out.error = bad;
          break;
        }
        if (last || r > meet) continue;
        const double start = falling_factorial(r, r) * coefficient(i + 1, d, r);
        scale += std::abs(start);
        sensitivity += falling_factorial(r, r);
        const double position = std::max(position_scale[static_cast<std::size_t>(i) * dim + d],
                                         position_scale[static_cast<std::size_t>(i + 1) * dim + d]);
        const double axis_scale = position > 0.0 ? position / std::pow(T_short, r) : 0.0;
        // First-order bound of what printing each number can move the two sides apart
        // (relative eps on every term and on T, (n + 1) covering T^(j - r); plus the absolute
        // quantum of fixed-decimal files), and what computing them can.
        const double tolerance = (n + 1) * eps * scale +
                                 quantum * (sensitivity + duration_sensitivity) +
                                 (n + 1) * kComputedRelativePrecision * (scale + axis_scale);
        double gap = std::abs(end - start);
        Discontinuity found;
        found.piece = i + 1, found.axis = d, found.derivative = r;
        found.end_value = end, found.start_value = start, found.tolerance = tolerance;
        if (r == 0 && is_yaw(names, d) && gap > tolerance) {
          const double turns = std::round((start - end) / (2.0 * std::numbers::pi));
          const double rest = std::abs(start - end - turns * 2.0 * std::numbers::pi);
          if (turns != 0.0 && rest <= tolerance + 1e-15 * std::abs(turns)) {
            found.gap = gap;
            if (!turn) turn = found;
            ++turn_count;
            continue;
          }
        }
        found.gap = gap;
        if (gap <= tolerance) continue;
        if (r <= kMustMeetThrough) {
          out.error = found;
        } else {
          if (!jerk || gap / tolerance > jerk->gap / jerk->tolerance) jerk = found;
          ++jerk_count;
        }
      }
    }
  }
  if (out.error) return out;
  if (jerk) {
    out.warnings.push_back(describe(*jerk, names, out.precision) + "; jerk does not meet at " +
                           std::to_string(jerk_count) + " place" + (jerk_count > 1 ? "s" : "") +
                           " in all: the flatness feed-forward's body rates step there");
  }
  if (turn) {
    out.warnings.push_back(axis_name(names, turn->axis) + ": yaw turns by " +
                           format_number((turn->start_value - turn->end_value) / std::numbers::pi) +
                           " pi from piece " + std::to_string(turn->piece - 1) + " to piece " +
                           std::to_string(turn->piece) + " (" + std::to_string(turn_count) +
                           " place" + (turn_count > 1 ? "s" : "") +
                           " in all): whole turns, the same heading, read as they are");
  }
  return out;
}

std::string describe(const Discontinuity& d, const std::vector<std::string>& names,
                     const PrintedPrecision& precision) {
  const std::string axis = axis_name(names, d.axis);
  if (d.overflow) {
    return axis + ": piece " + std::to_string(d.piece) + " overflows double precision: its " +
           quantity(names, d.axis, d.derivative) + " terms sum to more than 1.8e308";
  }
  const std::string u = unit(names, d.axis, d.derivative);
  const std::string printed =
      precision.digits >= 17
          ? "numbers exact to double precision"
          : "numbers printed with " + std::to_string(precision.digits) + " significant digits";
  return axis + ": " + quantity(names, d.axis, d.derivative) + " jumps by " +
         format_number(d.gap, 3) + u + " from piece " + std::to_string(d.piece - 1) + " to piece " +
         std::to_string(d.piece) + " (piece " + std::to_string(d.piece - 1) + " ends at " +
         format_number(d.end_value) + u + ", piece " + std::to_string(d.piece) + " starts at " +
         format_number(d.start_value) + u + "; the file's " + printed + " allow " +
         format_number(d.tolerance, 2) + u + ")";
}

}  // namespace flatflight::io::detail

#pragma once
// Where one piece of a trajectory file ends and the next begins, the readers check that the
// derivatives a flight needs meet, against a tolerance that respects how precisely the file's
// numbers were printed (docs/formats.md, "Continuity between pieces"). Internal to src/io.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::io::detail {

// Derivatives 0..kMustMeetThrough (position, velocity, acceleration) that do not meet are an
// error: a jump in velocity needs an infinite force, one in acceleration a jump in attitude.
inline constexpr int kMustMeetThrough = 2;
// Derivative 3 (jerk) that does not meet is a warning: the flatness feed-forward's body rates
// step there (trajectories of minimum acceleration are only C^2). Snap (omega_dot) is not
// checked: Crazyswarm's trajectories, C^3 by construction, jump in snap at every piece.
inline constexpr int kWarnThrough = 3;
// Computation is trusted to 1e-7 of an axis's scale (its position terms carried down to
// derivative r by dividing by T^r), whatever the digits printed: our own minimum-snap
// solutions with neighbouring durations 8000x apart meet to 2e-10 (position..acceleration) and
// 3e-8 (jerk) of the terms' scale, and an axis that stays put holds derivatives that are
// rounding noise of its position.
inline constexpr double kComputedRelativePrecision = 1e-7;

// How precisely the numbers of a file were printed, estimated from the numbers themselves
// (their shortest decimal forms, which our writers reproduce exactly, so the estimate survives
// a round trip): `digits` significant digits, the 90th percentile over the nonzero numbers
// (at most 4096 sampled), clamped to 4..17; and `decimals`, the most digits after the decimal
// point (a file printed with a fixed number of decimals is precise to 0.5 10^-decimals
// absolute; fewer than 4 count as 4).
struct PrintedPrecision {
  int digits = 17;
  int decimals = 340;
  double relative() const;  // 0.5 10^(1 - digits)
  double absolute() const;  // 0.5 10^-max(decimals, 4)
};
PrintedPrecision estimate_precision(std::span<const double> durations,
                                    std::span<const double> coefficients);

struct Discontinuity {
  int piece = 0;  // the piece that starts where piece - 1 ends; or the overflowing piece
  int axis = 0;
  int derivative = 0;
  double end_value = 0.0, start_value = 0.0, gap = 0.0, tolerance = 0.0;
  bool overflow = false;  // the piece's terms overflow double precision
};

struct ContinuityCheck {
  std::optional<Discontinuity> error;  // the first, by junction, then derivative, then axis
  std::vector<std::string> warnings;   // at most one per kind
  PrintedPrecision precision;
};

// axis_names: one per dimension ("x", "y", "z", "yaw", ...); a "yaw" axis may turn by whole
// multiples of 2 pi between pieces (the same heading; a warning).
ContinuityCheck check_continuity(const trajectory::PiecewisePolynomial& trajectory,
                                 const std::vector<std::string>& axis_names);

// "x: position jumps by 49 m from piece 0 to piece 1 (...)".
std::string describe(const Discontinuity& d, const std::vector<std::string>& axis_names,
                     const PrintedPrecision& precision);

}  // namespace flatflight::io::detail

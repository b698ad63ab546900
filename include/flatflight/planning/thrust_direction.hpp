#pragma once
// An attitude required at a waypoint, as a constraint on the flat outputs. The quadrotor is
// flat: its thrust direction b3 follows from the acceleration, m a = u1 b3 - m g e3 [MK11],
// so a required thrust direction (and thrust) is a fixed acceleration at that waypoint:
//   a = (u1 / m) b3 - g e3,  b3 = direction / |direction|.
// Without a thrust the choice is level flight, zero vertical acceleration (a . e3 = 0):
//   u1 = m g / (b3 . e3),  a = g (b3 / (b3 . e3) - e3),
// which needs b3 to point upwards; a horizontal or downward thrust direction needs the
// thrust given. (The other natural choice, the smallest |a|, u1 = m g (b3 . e3), sinks at
// g sin^2(tilt); level flight is what a rolled pass through a window is usually meant as.)
// Heading about b3 is the yaw's business and is not constrained here.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "flatflight/model/vehicle.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::planning {

// The acceleration (m/s^2) for a thrust direction and optional collective thrust u1 (N).
// InputError(field + ".thrust_direction") for a zero or non-finite direction, or a
// horizontal/downward one without thrust; InputError(field + ".thrust") for a thrust that is
// not a positive finite number.
Eigen::Vector3d thrust_acceleration(const Eigen::Vector3d& direction, std::optional<double> thrust,
                                    double mass, double gravity,
                                    const std::string& field = "waypoint");
Eigen::Vector3d thrust_acceleration(const Eigen::Vector3d& direction, std::optional<double> thrust,
                                    const model::Vehicle& vehicle,
                                    const std::string& field = "waypoint");

// Fixes that acceleration (derivative 2, all three axes) at `waypoint` of a 3-axis problem
// of order jerk or snap. InputError(field + ".thrust_direction") when the problem's order is
// 2 (the acceleration is then not a free derivative) or it has not 3 axes; the problem
// reports a bad waypoint index.
void fix_thrust_direction(trajectory::MinimumDerivativeProblem& problem, int waypoint,
                          const Eigen::Vector3d& direction, std::optional<double> thrust,
                          const model::Vehicle& vehicle, const std::string& field = "waypoint");

}  // namespace flatflight::planning

#include "flatflight/planning/thrust_direction.hpp"

#include <cmath>

#include "flatflight/error.hpp"

namespace flatflight::planning {

Eigen::Vector3d thrust_acceleration(const Eigen::Vector3d& direction, std::optional<double> thrust,
                                    double mass, double gravity, const std::string& field) {
  const std::string direction_field = field + ".thrust_direction";
  if (!direction.allFinite()) throw InputError(direction_field, "must be finite numbers");
  const double norm = direction.norm();
  if (!(norm > 0.0)) throw InputError(direction_field, "must not be zero");
  const Eigen::Vector3d b3 = direction / norm;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  if (thrust) {
    if (!std::isfinite(*thrust) || !(*thrust > 0.0)) {
      throw InputError(field + ".thrust", "must be a positive number of newtons");
    }
    return (*thrust / mass) * b3 - gravity * e3;
  }
  // Level flight: u1 = m g / (b3 . e3), so that a . e3 = 0.
  const double up = b3.dot(e3);
  if (!(up > 1e-9)) {
    throw InputError(direction_field,
                     "points horizontally or downwards: level flight cannot hold it; give the "
                     "thrust (N) as well");
  }
  return gravity * (b3 / up - e3);
}

Eigen::Vector3d thrust_acceleration(const Eigen::Vector3d& direction, std::optional<double> thrust,
                                    const model::Vehicle& vehicle, const std::string& field) {
  return thrust_acceleration(direction, thrust, vehicle.mass(), vehicle.gravity(), field);
}

void fix_thrust_direction(trajectory::MinimumDerivativeProblem& problem, int waypoint,
                          const Eigen::Vector3d& direction, std::optional<double> thrust,
                          const model::Vehicle& vehicle, const std::string& field) {
  if (problem.order() < 3) {
    throw InputError(field + ".thrust_direction",
                     "fixes the acceleration, which needs order jerk or snap (not acc)");
  }
  if (problem.dimension() != 3) {
    throw InputError(field + ".thrust_direction", "needs a problem with the 3 axes x, y, z");
  }
  problem.fix(waypoint, 2, thrust_acceleration(direction, thrust, vehicle, field));
}

}  // namespace flatflight::planning

#include "flatflight/sim/environment.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::sim {
namespace {

void require_non_negative(double v, const std::string& field) {
  require_finite(v, field);
  if (v < 0.0) throw InputError(field, "must not be negative, got " + format_number(v));
}

void validate(const AirDrag& d, const std::string& field) {
  require_non_negative(d.linear, field + ".linear");
  require_non_negative(d.quadratic, field + ".quadratic");
}

// One gust's velocity at t (docs/simulation.md, "Wind").
Eigen::Vector3d gust_velocity(const Gust& g, double t) {
  const double tau = t - g.start;
  if (tau <= 0.0) return Eigen::Vector3d::Zero();
  if (g.hold) {
    if (tau >= g.duration) return g.peak_W;
    return 0.5 * (1.0 - std::cos(std::numbers::pi * tau / g.duration)) * g.peak_W;
  }
  if (tau >= g.duration) return Eigen::Vector3d::Zero();
  return 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * tau / g.duration)) * g.peak_W;
}

}  // namespace

Eigen::Vector3d wind_velocity(const Wind& wind, double t) {
  Eigen::Vector3d v = wind.velocity_W;
  for (const Gust& g : wind.gusts) v += gust_velocity(g, t);
  return v;
}

const AirDrag& air_drag(const Wind& wind, std::size_t agent) {
  return wind.vehicle_drag.empty() ? wind.drag : wind.vehicle_drag[agent];
}

void validate(const Wind& wind, std::size_t agents) {
  for (int i = 0; i < 3; ++i) require_finite(wind.velocity_W[i], "wind.velocity");
  for (std::size_t k = 0; k < wind.gusts.size(); ++k) {
    const Gust& g = wind.gusts[k];
    const std::string field = "wind.gusts[" + std::to_string(k) + "]";
    require_finite(g.start, field + ".start");
    require_finite(g.duration, field + ".duration");
    if (!(g.duration > 0.0)) {
      throw InputError(field + ".duration", "must be positive, got " + std::to_string(g.duration));
    }
    for (int i = 0; i < 3; ++i) require_finite(g.peak_W[i], field + ".peak");
  }
  validate(wind.drag, "wind.drag");
  if (!wind.vehicle_drag.empty() && wind.vehicle_drag.size() != agents) {
    throw InputError("wind.vehicle_drag", "has " + std::to_string(wind.vehicle_drag.size()) +
                                              " entries for " + std::to_string(agents) +
                                              " vehicles");
  }
  for (std::size_t k = 0; k < wind.vehicle_drag.size(); ++k) {
    validate(wind.vehicle_drag[k], "wind.vehicle_drag[" + std::to_string(k) + "]");
  }
}

void validate(const Ground& ground) {
  require_finite(ground.height, "ground.height");
  require_non_negative(ground.restitution, "ground.restitution");
  if (ground.restitution > 1.0) {
    throw InputError("ground.restitution", "must be at most 1 (more would add energy), got " +
                                               std::to_string(ground.restitution));
  }
  require_non_negative(ground.friction, "ground.friction");
}

}  // namespace flatflight::sim

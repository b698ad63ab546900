#pragma once
// Library-internal: how planning's messages write numbers (one line, units given).
#include <Eigen/Core>
#include <cstdio>
#include <numbers>
#include <string>

namespace flatflight::planning::detail {

inline std::string format_number(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
inline std::string metres(double v) {
  return format_number("%.3g m", v);
}
inline std::string mm(double v) {
  return format_number("%.1f mm", 1e3 * v);
}
inline std::string speed(double v) {
  return format_number("%.3g m/s", v);
}
inline std::string degrees(double v) {
  return format_number("%.1f deg", v * 180.0 / std::numbers::pi);
}
inline std::string point(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace flatflight::planning::detail

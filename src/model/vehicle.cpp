#include "flatflight/model/vehicle.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/error.hpp"

namespace flatflight::model {
namespace {

void require_positive(double v, const std::string& field) {
  require_finite(v, field);
  if (!(v > 0.0)) throw InputError(field, "must be positive, got " + format_number(v));
}
void require_non_negative(double v, const std::string& field) {
  require_finite(v, field);
  if (v < 0.0) throw InputError(field, "must not be negative, got " + format_number(v));
}
void require_finite_vector(const Vector3d& v, const std::string& field) {
  for (int i = 0; i < 3; ++i) require_finite(v[i], field);
}

AllocationMatrix build_allocation(const std::vector<Rotor>& rotors) {
  AllocationMatrix A(4, static_cast<Eigen::Index>(rotors.size()));
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const Rotor& r = rotors[i];
    const auto c = static_cast<Eigen::Index>(i);
    // Unit force along b3 at r_i: moment r_i x e3 = (y, -x, 0); drag moment spin kM/kF.
    A(0, c) = 1.0;
    A(1, c) = r.position_B.y();
    A(2, c) = -r.position_B.x();
    A(3, c) = r.spin * r.moment_coefficient / r.thrust_coefficient;
  }
  return A;
}

// Largest s in [0, 1] with lo <= base + s d <= hi componentwise (base assumed inside).
double largest_feasible_fraction(const RotorVector& base, const RotorVector& d,
                                 const RotorVector& lo, const RotorVector& hi) {
  double s = 1.0;
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    if (d[i] > 0.0) s = std::min(s, (hi[i] - base[i]) / d[i]);
    if (d[i] < 0.0) s = std::min(s, (lo[i] - base[i]) / d[i]);
  }
  return std::max(0.0, s);
}

}  // namespace

void validate(const VehicleParams& p) {
  require_positive(p.mass, "mass");
  require_non_negative(p.gravity, "gravity");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) require_finite(p.inertia(i, j), "inertia");
  const double scale = p.inertia.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) throw InputError("inertia", "must be positive definite, got zero");
  if ((p.inertia - p.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw InputError("inertia", "must be symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(p.inertia);
  const Vector3d principal = eig.eigenvalues();
  if (!(principal.minCoeff() > 0.0)) {
    throw InputError("inertia", "must be positive definite (smallest principal moment " +
                                    format_number(principal.minCoeff()) + ")");
  }
  if (!p.inertia.inverse().allFinite()) {
    throw InputError("inertia", "is too close to singular: its inverse is not finite");
  }
  for (int i = 0; i < 3; ++i) {
    const double others = principal.sum() - principal[i];
    if (principal[i] > others * (1.0 + 1e-12)) {
      throw InputError("inertia", "principal moments violate the triangle inequality (" +
                                      format_number(principal[i]) + " > " + format_number(others) +
                                      "): no rigid body has this inertia");
    }
  }
  const auto n = p.rotors.size();
  if (n < 4) throw InputError("rotors", "needs at least 4 rotors, got " + std::to_string(n));
  if (n > static_cast<std::size_t>(kMaxRotors)) {
    throw InputError("rotors", "at most " + std::to_string(kMaxRotors) + " rotors supported");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[i];
    const std::string f = "rotors[" + std::to_string(i) + "].";
    require_finite_vector(r.position_B, f + "position");
    if (r.spin != 1 && r.spin != -1) throw InputError(f + "spin", "must be +1 or -1");
    require_positive(r.thrust_coefficient, f + "thrust_coefficient");
    require_non_negative(r.moment_coefficient, f + "moment_coefficient");
    require_non_negative(r.min_speed, f + "min_speed");
    require_positive(r.max_speed, f + "max_speed");
    if (!(r.max_speed > r.min_speed)) throw InputError(f + "max_speed", "must exceed min_speed");
    require_non_negative(r.motor_time_constant, f + "motor_time_constant");
    if (!std::isfinite(r.thrust_coefficient * r.max_speed * r.max_speed) ||
        !std::isfinite(r.moment_coefficient * r.max_speed * r.max_speed)) {
      throw InputError(f + "thrust_coefficient",
                       "with max_speed gives an infinite rotor force or moment (kF w_max^2)");
    }
  }
  const AllocationMatrix A = build_allocation(p.rotors);
  const Eigen::MatrixXd A_dense = A;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A_dense);
  const auto& sv = svd.singularValues();
  if (!(sv[3] > 1e-9 * sv[0])) {
    throw InputError("rotors",
                     "the allocation matrix does not have full rank: the rotors cannot produce "
                     "independent thrust, roll, pitch and yaw");
  }
  require_finite_vector(p.linear_drag, "linear_drag");
  require_finite_vector(p.quadratic_drag, "quadratic_drag");
  if (p.linear_drag.minCoeff() < 0.0) throw InputError("linear_drag", "must not be negative");
  if (p.quadratic_drag.minCoeff() < 0.0) throw InputError("quadratic_drag", "must not be negative");
  require_non_negative(p.radius, "radius");
  require_non_negative(p.tip_to_tip, "tip_to_tip");
  require_non_negative(p.body_height, "body_height");
  require_non_negative(p.rotor_radius, "rotor_radius");
  if (!(p.limits.max_speed > 0.0)) throw InputError("limits.max_speed", "must be positive");
  if (!(p.limits.max_body_rate > 0.0)) throw InputError("limits.max_body_rate", "must be positive");
  if (!(p.limits.max_tilt > 0.0)) throw InputError("limits.max_tilt", "must be positive");
}

Vehicle::Vehicle(VehicleParams params) : params_(std::move(params)) {
  validate(params_);
  inertia_inverse_ = params_.inertia.inverse();
  allocation_ = build_allocation(params_.rotors);
  const Eigen::MatrixXd A = allocation_;
  allocation_inverse_ = A.transpose() * (A * A.transpose()).inverse();
  const auto n = static_cast<Eigen::Index>(params_.rotors.size());
  force_min_.resize(n);
  force_max_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Rotor& r = params_.rotors[static_cast<std::size_t>(i)];
    force_min_[i] = r.thrust_coefficient * r.min_speed * r.min_speed;
    force_max_[i] = r.thrust_coefficient * r.max_speed * r.max_speed;
  }
}

RotorVector Vehicle::forces_from_speeds(const RotorVector& speeds) const {
  RotorVector f(speeds.size());
  for (Eigen::Index i = 0; i < speeds.size(); ++i) {
    f[i] = params_.rotors[static_cast<std::size_t>(i)].thrust_coefficient * speeds[i] * speeds[i];
  }
  return f;
}

Vector4d Vehicle::wrench_from_speeds(const RotorVector& speeds) const {
  // One pass, no temporary rotor vector: this runs three times per physics step.
  Vector4d wrench = Vector4d::Zero();
  for (Eigen::Index i = 0; i < speeds.size(); ++i) {
    const double force =
        params_.rotors[static_cast<std::size_t>(i)].thrust_coefficient * speeds[i] * speeds[i];
    wrench += force * allocation_.col(i);
  }
  return wrench;
}

RotorVector Vehicle::speeds_from_forces(const RotorVector& forces) const {
  RotorVector w(forces.size());
  for (Eigen::Index i = 0; i < forces.size(); ++i) {
    w[i] = std::sqrt(std::max(0.0, forces[i]) /
                     params_.rotors[static_cast<std::size_t>(i)].thrust_coefficient);
  }
  return w;
}

RotorVector Vehicle::hover_rotor_speeds() const {
  return speeds_from_forces(forces_from_wrench(hover_thrust(), Vector3d::Zero()));
}

RotorVector Vehicle::forces_from_wrench(double u1, const Vector3d& u2) const {
  return allocation_inverse_ * Vector4d(u1, u2.x(), u2.y(), u2.z());
}

MixResult Vehicle::mix(double u1_request, const Vector3d& u2_request) const {
  // Requests far beyond anything the rotors give saturate to the same forces as a request
  // of bounded size in the same direction; bound them first so that the inverse allocation
  // cannot overflow (a moment near DBL_MAX gave inf - inf). Non-finite parts count as zero.
  const double reach =
      1e6 * (1.0 + force_max_.sum()) * (1.0 + allocation_.bottomRows<3>().cwiseAbs().maxCoeff());
  const bool finite_request = std::isfinite(u1_request) && u2_request.allFinite();
  const double u1 = std::isfinite(u1_request) ? std::clamp(u1_request, -reach, reach) : 0.0;
  Vector3d u2 = u2_request.unaryExpr([](double x) { return std::isfinite(x) ? x : 0.0; });
  const double roll_pitch_size = std::hypot(u2.x(), u2.y());  // no overflow near DBL_MAX
  if (roll_pitch_size > reach) u2.head<2>() *= reach / roll_pitch_size;
  u2.z() = std::clamp(u2.z(), -reach, reach);

  MixResult out;
  out.forces = forces_from_wrench(u1, u2);
  const bool inside = ((out.forces - force_min_).minCoeff() >= 0.0) &&
                      ((force_max_ - out.forces).minCoeff() >= 0.0);
  if (inside && finite_request) {
    out.achieved = Vector4d(u1, u2.x(), u2.y(), u2.z());
    return out;
  }
  out.saturated = true;
  const AllocationInverse& P = allocation_inverse_;
  // 1. Thrust: the forces for pure thrust move along P e1; clamp u1 so they stay in range.
  const RotorVector per_newton = P.col(0);
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < per_newton.size(); ++i) {
    if (per_newton[i] > 0.0) {
      lo = std::max(lo, force_min_[i] / per_newton[i]);
      hi = std::min(hi, force_max_[i] / per_newton[i]);
    }
  }
  const double thrust = std::clamp(u1, lo, std::max(lo, hi));
  RotorVector forces = per_newton * thrust;
  // Pure thrust may still leave the box for an asymmetric layout: clip it back.
  forces = forces.cwiseMax(force_min_).cwiseMin(force_max_);
  // 2. Roll and pitch, 3. yaw, each scaled to the largest fraction that fits.
  const RotorVector roll_pitch = P.col(1) * u2.x() + P.col(2) * u2.y();
  forces += largest_feasible_fraction(forces, roll_pitch, force_min_, force_max_) * roll_pitch;
  const RotorVector yaw = P.col(3) * u2.z();
  forces += largest_feasible_fraction(forces, yaw, force_min_, force_max_) * yaw;
  out.forces = forces.cwiseMax(force_min_).cwiseMin(force_max_);
  out.achieved = allocation_ * out.forces;
  return out;
}

}  // namespace flatflight::model

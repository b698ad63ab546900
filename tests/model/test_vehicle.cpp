#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>

#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"

using namespace flatflight::model;
using Eigen::Vector3d;

namespace {
std::string error_of(const VehicleParams& p) {
  try {
    Vehicle v(p);
  } catch (const flatflight::InputError& e) {
    return e.field() + " | " + e.what();
  }
  return "no error";
}
}  // namespace

TEST(Vehicle, PresetsAreValidAndNamed) {
  for (const auto& name : preset_names()) {
    const Vehicle v = preset(name);
    EXPECT_EQ(v.name(), name);
    EXPECT_EQ(v.rotor_count(), 4);
    // Hover is inside the rotors' range for every preset.
    const RotorVector w = v.hover_rotor_speeds();
    for (int i = 0; i < 4; ++i) {
      EXPECT_GT(w[i], v.rotor(i).min_speed);
      EXPECT_LT(w[i], v.rotor(i).max_speed);
    }
  }
  EXPECT_THROW(preset("zeppelin"), flatflight::InputError);
}

TEST(Vehicle, CrazyflieMatchesTheStatedSources) {
  const Vehicle cf = preset("crazyflie");
  EXPECT_EQ(cf.mass(), 0.03);
  EXPECT_EQ(cf.inertia().diagonal(), Vector3d(1.657e-5, 1.666e-5, 2.926e-5));
  EXPECT_NEAR(cf.rotor(0).position_B.head<2>().norm(), 0.043, 1e-15);
  EXPECT_EQ(cf.rotor(0).thrust_coefficient, 2.3e-8);
  EXPECT_EQ(cf.rotor(0).moment_coefficient, 7.8e-10);
  EXPECT_EQ(cf.rotor(0).max_speed, 2500.0);
  EXPECT_EQ(cf.rotor(0).motor_time_constant, 0.072);
}

TEST(Vehicle, RotorpyCrazyflieInertiaIsRejected) {
  VehicleParams p = preset_params("crazyflie");
  p.inertia = Vector3d(1.43e-5, 1.43e-5, 2.89e-5).asDiagonal();
  const std::string e = error_of(p);
  EXPECT_NE(e.find("inertia |"), std::string::npos) << e;
  EXPECT_NE(e.find("triangle inequality"), std::string::npos) << e;
}

TEST(Vehicle, ValidationNamesTheField) {
  const VehicleParams good = preset_params("crazyflie");
  auto with = [&](auto change) {
    VehicleParams p = good;
    change(p);
    return error_of(p);
  };
  EXPECT_EQ(with([](VehicleParams&) {}), "no error");
  EXPECT_EQ(with([](VehicleParams& p) { p.mass = -1; }).rfind("mass |", 0), 0u);
  EXPECT_EQ(with([](VehicleParams& p) { p.mass = std::nan(""); }).rfind("mass |", 0), 0u);
  EXPECT_EQ(with([](VehicleParams& p) { p.inertia(0, 1) = 1e-6; }).rfind("inertia |", 0), 0u);
  EXPECT_EQ(with([](VehicleParams& p) { p.inertia(2, 2) = -1e-5; }).rfind("inertia |", 0), 0u);
  EXPECT_EQ(with([](VehicleParams& p) { p.rotors.pop_back(); }).rfind("rotors |", 0), 0u);
  EXPECT_EQ(with([](VehicleParams& p) { p.rotors[2].max_speed = -3; }),
            "rotors[2].max_speed | rotors[2].max_speed: must be positive, got -3");
  EXPECT_EQ(with([](VehicleParams& p) { p.rotors[1].spin = 0; }).rfind("rotors[1].spin |", 0), 0u);
  // All rotors on one line: no roll moment, the allocation loses rank.
  const std::string rank = with([](VehicleParams& p) {
    for (auto& r : p.rotors) r.position_B.y() = 0.0;
  });
  EXPECT_NE(rank.find("full rank"), std::string::npos) << rank;
  // All rotors spinning the same way with zero arm: also rank deficient.
  EXPECT_NE(with([](VehicleParams& p) {
              for (auto& r : p.rotors) r.spin = 1;
            }).find("full rank"),
            std::string::npos);
}

TEST(Vehicle, FullInertiaIsAcceptedWhenItIsARigidBody) {
  VehicleParams p = preset_params("hummingbird");
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.inertia = Q * Vector3d(2e-3, 3e-3, 4e-3).asDiagonal() * Q.transpose();
  p.inertia = 0.5 * (p.inertia + p.inertia.transpose()).eval();
  EXPECT_EQ(error_of(p), "no error");
}

TEST(Allocation, PlusLayoutReproducesTheMixerOfMathMd) {
  const Vehicle v = preset("plus");
  const double L = 0.17, gamma = v.rotor(0).moment_coefficient / v.rotor(0).thrust_coefficient;
  Eigen::Matrix4d expected;
  // u1 = F1+F2+F3+F4; u2 = [L(F2-F4), L(F3-F1), gamma(F1-F2+F3-F4)]
  expected << 1, 1, 1, 1,  //
      0, L, 0, -L,         //
      -L, 0, L, 0,         //
      gamma, -gamma, gamma, -gamma;
  EXPECT_LT((Eigen::Matrix4d(v.allocation()) - expected).cwiseAbs().maxCoeff(), 1e-17);
}

TEST(Allocation, InverseThenForwardIsIdentityInsideTheLimits) {
  for (const auto& name : preset_names()) {
    const Vehicle v = preset(name);
    const double T = v.hover_thrust();
    const Vector3d u2(0.01 * T * 0.03, -0.02 * T * 0.03, 0.001 * T * 0.01);
    const RotorVector F = v.forces_from_wrench(T, u2);
    const Eigen::Vector4d back = v.wrench_from_forces(F);
    EXPECT_LT((back - Eigen::Vector4d(T, u2.x(), u2.y(), u2.z())).cwiseAbs().maxCoeff(), 1e-15);
    const MixResult m = v.mix(T, u2);
    EXPECT_FALSE(m.saturated);
    EXPECT_LT((m.forces - F).cwiseAbs().maxCoeff(), 1e-16);
    // Speeds and forces are inverse to each other.
    EXPECT_LT((v.forces_from_speeds(v.speeds_from_forces(F)) - F).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Allocation, SaturationKeepsThrustAndRollPitchBeforeYaw) {
  const Vehicle v = preset("crazyflie");
  const double T = v.hover_thrust();
  // A yaw request far beyond the rotors: thrust and roll/pitch survive exactly.
  const Vector3d u2(2e-4, -1e-4, 1.0);
  const MixResult m = v.mix(T, u2);
  EXPECT_TRUE(m.saturated);
  EXPECT_NEAR(m.achieved[0], T, 1e-14);
  EXPECT_NEAR(m.achieved[1], u2.x(), 1e-15);
  EXPECT_NEAR(m.achieved[2], u2.y(), 1e-15);
  EXPECT_GT(m.achieved[3], 0.0);
  EXPECT_LT(m.achieved[3], u2.z());
  // Some rotor is at a limit (the yaw fraction is the largest that fits).
  const double slack = std::min((m.forces - v.force_min()).minCoeff(),
                                (v.force_max() - m.forces).minCoeff());
  EXPECT_NEAR(slack, 0.0, 1e-15);
  // A roll request beyond the rotors: thrust exact, roll/pitch scaled along its direction.
  const MixResult r = v.mix(T, Vector3d(0.05, 0.025, 0.0));
  EXPECT_NEAR(r.achieved[0], T, 1e-14);
  EXPECT_NEAR(r.achieved[1] / r.achieved[2], 2.0, 1e-9);
  EXPECT_LT(r.achieved[1], 0.05);
  // More thrust than the rotors have: all rotors at maximum.
  const MixResult t = v.mix(10.0, Vector3d::Zero());
  EXPECT_LT((t.forces - v.force_max()).cwiseAbs().maxCoeff(), 1e-15);
  // Every result is within the limits.
  for (const MixResult* x : {&m, &r, &t}) {
    EXPECT_GE((x->forces - v.force_min()).minCoeff(), 0.0);
    EXPECT_GE((v.force_max() - x->forces).minCoeff(), 0.0);
  }
}

TEST(Presets, PicoFollowsItsScalingModel) {
  const Vehicle pico = preset("pico"), cf = preset("crazyflie");
  EXPECT_EQ(pico.mass(), 0.020);
  EXPECT_EQ(pico.params().tip_to_tip, 0.11);
  EXPECT_EQ(pico.params().limits.max_speed, 6.0);
  auto thrust_to_weight = [](const Vehicle& v) {
    return v.force_max().sum() / (v.mass() * v.gravity());
  };
  EXPECT_NEAR(thrust_to_weight(pico), thrust_to_weight(cf), 1e-12);
  EXPECT_LT(pico.inertia()(0, 0), cf.inertia()(0, 0));
}

TEST(Presets, GeometricScalingHasTheStatedExponents) {
  const VehicleParams p = preset_params("hummingbird");
  const double s = 0.5;
  const Vehicle q(scale_geometrically(p, s));
  EXPECT_NEAR(q.mass(), p.mass * s * s * s, 1e-15);
  EXPECT_NEAR(q.inertia()(2, 2), p.inertia(2, 2) * std::pow(s, 5), 1e-18);
  const Vehicle v(p);
  EXPECT_NEAR(q.force_max().sum() / q.mass(), v.force_max().sum() / v.mass(), 1e-9);
}

TEST(Presets, AirframeGeometryIsConsistent) {
  for (const std::string& name : preset_names()) {
    const VehicleParams p = preset_params(name);
    SCOPED_TRACE(name);
    EXPECT_GT(p.body_height, 0.0);
    EXPECT_GT(p.rotor_radius, 0.0);
    // Every rotor disc lies inside the enclosing sphere and the tip-to-tip span.
    for (const Rotor& r : p.rotors) {
      EXPECT_LE(r.position_B.norm() + p.rotor_radius, p.radius + 1e-12);
      EXPECT_LE(2.0 * (r.position_B.norm() + p.rotor_radius), p.tip_to_tip + 1e-12);
    }
    EXPECT_LT(p.body_height, p.tip_to_tip);
    const VehicleParams q = scale_geometrically(p, 0.5);
    EXPECT_DOUBLE_EQ(q.body_height, 0.5 * p.body_height);
    EXPECT_DOUBLE_EQ(q.rotor_radius, 0.5 * p.rotor_radius);
  }
  VehicleParams bad = preset_params("crazyflie");
  bad.body_height = -0.01;
  EXPECT_THROW(Vehicle{bad}, flatflight::InputError);
}

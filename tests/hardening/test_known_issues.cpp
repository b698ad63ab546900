// Failures found by the hardening work in code this folder does not own. Each is written as
// the test that should pass, DISABLED_ until its owner fixes it (docs/errors.md, "Known
// issues"); run them with --gtest_also_run_disabled_tests.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/expect_error.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace flatflight::hardening {
namespace {

using flatflight::testing::input_error;
using flatflight::testing::Thrown;
using flatflight::testing::thrown_by;

// src/io/trajectory_json.cpp: nlohmann::json throws out_of_range.406 (not parse_error) for a
// number that overflows a double; it escapes as a std::exception without field or line.
TEST(KnownIssues, JsonNumberOverflowIsAnInputError) {
  const std::string text =
      R"({"format": "flatflight-trajectory", "version": 1, "dimension": 1, "degree": 1,)"
      "\n"
      R"( "durations": [1], "coefficients": [[[0, 1e999]]]})";
  const Thrown t = thrown_by([&] { io::parse_trajectory_json(text, "t.json"); });
  EXPECT_EQ(t.kind, "InputError") << t.what;
  EXPECT_EQ(t.file, "t.json");
  EXPECT_EQ(t.line, 2);
}

// Fixed in src/model/dynamics.cpp (kept as a regression test). It was: one
// Newton-Schulz step pulled R back only for small drift. At a
// body rate with |omega| h = 2 rad (2000 rad/s at h = 1 ms, reachable in an open-loop
// spin-up) R stops being a rotation (|R^T R - I| = 0.6 after 1000 steps) and past
// |omega| h ~ 3.2 it becomes NaN within 6 steps; the simulator then reports "the state is
// not finite" instead of the cause. Wanted: R stays on SO(3) (e.g. integrate with exp_so3
// or project by SVD when the drift is large), or simulate() refuses / reports |omega| h
// beyond a stated bound.
TEST(KnownIssues, IntegratorKeepsRotationAtLargeBodyRates) {
  const model::Vehicle v = model::preset("crazyflie");
  const double h = 1e-3;
  const model::Integrator integrator(v, h);
  for (const double omega_h : {1.0, 2.0, 3.0, 3.5}) {
    model::State s = model::hover_state(v);
    s.omega_B = Eigen::Vector3d(0.0, 0.0, omega_h / h);
    const model::RotorSpeedCommand hold{s.rotor_speeds};
    for (int k = 0; k < 1000; ++k) s = integrator.step(s, hold);
    ASSERT_TRUE(s.R_WB.allFinite()) << "omega h = " << omega_h;
    EXPECT_LT((s.R_WB.transpose() * s.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-9)
        << "omega h = " << omega_h;
  }
}

// src/model/vehicle.cpp (found by fuzz_vehicle): a moment request near DBL_MAX (1.6e308)
// overflows in the inverse allocation (inf - inf) and the mixer returns NaN rotor forces,
// against its contract (forces within [force_min, force_max]). Requests up to 1e300 are fine.
TEST(KnownIssues, MixerOverflowsNearDblMax) {
  const model::Vehicle v = model::preset("crazyflie");
  for (const double m : {1e300, 1.6e308, 1.7976931348623157e308}) {
    const model::MixResult r = v.mix(0.3, Eigen::Vector3d(0.0, -m, 0.0));
    ASSERT_TRUE(r.forces.allFinite()) << m;
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(r.forces[i], v.force_min()[i]);
      EXPECT_LE(r.forces[i], v.force_max()[i]);
    }
  }
}

// src/model/vehicle.cpp (found by fuzz_vehicle, regression-force-overflow): validate()
// accepts kF = 1.6e308 with a finite max speed, and force_max = kF w^2 is then +inf.
// Wanted: InputError naming rotors[i].thrust_coefficient (or max_speed).
TEST(KnownIssues, VehicleRejectsOverflowingForceRange) {
  model::VehicleParams p = model::preset_params("crazyflie");
  p.rotors[1].thrust_coefficient = 1.6143989328763541e308;
  const Thrown t = thrown_by([&] { model::Vehicle v(p); });
  EXPECT_EQ(t.kind, "InputError");
  EXPECT_EQ(t.field.rfind("rotors[1].", 0), 0u) << t.what;
}

// The enabled counterpart: huge but not extreme requests saturate cleanly.
TEST(KnownIssues, MixerSaturatesHugeRequests) {
  const model::Vehicle v = model::preset("crazyflie");
  for (const double m : {1e10, 1e100, 1e300}) {
    for (const Eigen::Vector3d& u2 : {Eigen::Vector3d(0.0, -m, 0.0), Eigen::Vector3d(m, m, m)}) {
      const model::MixResult r = v.mix(0.3, u2);
      ASSERT_TRUE(r.forces.allFinite() && r.achieved.allFinite()) << m;
      EXPECT_TRUE(r.saturated);
      for (int i = 0; i < 4; ++i) {
        EXPECT_GE(r.forces[i], v.force_min()[i]);
        EXPECT_LE(r.forces[i], v.force_max()[i]);
      }
    }
  }
}

// src/trajectory/min_derivative*.cpp (found by fuzz_min_derivative, regression-huge-waypoint):
// finite but huge waypoints give an infinite cost from ~1e155 and NaN coefficients from
// ~1e300, with no InputError ("never NaN"). Wanted: InputError("waypoints", ...) or a
// finite result.
TEST(KnownIssues, SolverHugeWaypointsNeverNaN) {
  for (const double v : {1e200, 1e300, 7.12e307}) {
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(1, 6);
    w(0, 1) = v;
    const trajectory::MinimumDerivativeProblem p(4, w, std::vector<double>(5, 0.24));
    const Thrown t = thrown_by([&] {
      const auto s = trajectory::solve_minimum_derivative(p);
      EXPECT_TRUE(std::isfinite(s.cost)) << v;
      for (double c : s.trajectory.coefficients()) ASSERT_TRUE(std::isfinite(c)) << v;
    });
    EXPECT_NE(t.kind, "other") << t.what;
  }
}

// The regime the simulator is meant for keeps R orthonormal (the enabled counterpart).
TEST(KnownIssues, IntegratorKeepsRotationAtModerateBodyRates) {
  const model::Vehicle v = model::preset("crazyflie");
  const double h = 1e-3;
  const model::Integrator integrator(v, h);
  for (const double omega_h : {0.01, 0.1, 0.3}) {
    model::State s = model::hover_state(v);
    s.omega_B = Eigen::Vector3d(0.3, -0.2, 1.0).normalized() * (omega_h / h);
    const model::RotorSpeedCommand hold{s.rotor_speeds};
    for (int k = 0; k < 1000; ++k) s = integrator.step(s, hold);
    EXPECT_LT((s.R_WB.transpose() * s.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-9)
        << "omega h = " << omega_h;
  }
}

}  // namespace
}  // namespace flatflight::hardening

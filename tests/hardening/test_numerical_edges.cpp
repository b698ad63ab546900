// Numerical edge cases, each checked against something independent: Eigen's
// AngleAxis for rotations, the limit of the regular formula at the heading singularity,
// the exact time-scaling law of minimum-derivative costs, the optimality conditions
// (continuity of derivatives up to 2k-2), the hover equilibrium, and the closed-form motor
// lag.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "flatflight/control/geometric.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FLATFLIGHT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLATFLIGHT_ASAN 1
#endif
#endif

namespace flatflight::hardening {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// --- rotations within 1e-8 of pi -----------------------------------------------------------

TEST(NearPi, LogExpAngleAndQuaternion) {
  std::mt19937_64 gen(6);
  std::normal_distribution<double> normal;
  for (const double delta : {1e-8, 3e-9, 1e-10, 1e-12, 1e-14, 0.0}) {
    for (int k = 0; k < 20; ++k) {
      Vector3d axis(normal(gen), normal(gen), normal(gen));
      axis.normalize();
      const double theta = kPi - delta;
      const Matrix3d R = Eigen::AngleAxisd(theta, axis).toRotationMatrix();  // independent
      EXPECT_NEAR(math::rotation_angle(R), theta, 1e-14) << "delta " << delta;
      const Vector3d phi = math::log_so3(R);
      ASSERT_TRUE(phi.allFinite());
      EXPECT_NEAR(phi.norm(), theta, 1e-14);
      if (delta >= 1e-12) {
        // Off pi the axis sign is defined, by the skew part: phi = theta * axis.
        EXPECT_LT((phi - theta * axis).norm(), 1e-13) << "delta " << delta;
      } else {
        EXPECT_LT(std::min((phi - theta * axis).norm(), (phi + theta * axis).norm()), 1e-12);
      }
      EXPECT_LT((math::exp_so3(phi) - R).norm(), 1e-14);
      const Eigen::Vector4d q = math::quaternion_wxyz_from_rotation(R);
      EXPECT_GE(q[0], 0.0);
      EXPECT_NEAR(q[0], std::cos(theta / 2.0), 1e-15);
      EXPECT_LT((math::rotation_from_quaternion_wxyz(q) - R).norm(), 1e-14);
    }
  }
}

TEST(NearPi, AttitudeErrorsAndControllerStayFinite) {
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController vee(v);
  control::GeometricOptions rodrigues_options;
  rodrigues_options.error_form = control::AttitudeErrorForm::kRodrigues;
  const control::GeometricController rodrigues(v, {}, rodrigues_options);
  for (const double delta : {1e-8, 1e-11, 0.0}) {
    const Vector3d axis = Vector3d(1.0, 2.0, 0.5).normalized();
    model::State s = model::hover_state(v);
    s.R_WB = Eigen::AngleAxisd(kPi - delta, axis).toRotationMatrix();
    const Matrix3d I = Matrix3d::Identity();
    // [Lee10]: e_R = sin(theta) a, so |e_R| = sin(delta); the lecture's form: |e_R| = theta.
    const Vector3d e_vee = control::attitude_error(s.R_WB, I, control::AttitudeErrorForm::kVee);
    EXPECT_NEAR(e_vee.norm(), std::sin(delta), 1e-15);
    const Vector3d e_rod =
        control::attitude_error(s.R_WB, I, control::AttitudeErrorForm::kRodrigues);
    EXPECT_NEAR(e_rod.norm(), kPi - delta, 1e-13);
    for (const auto* c : {&vee, &rodrigues}) {
      const control::GeometricOutput out = c->evaluate(s, control::Reference::hover());
      EXPECT_TRUE(std::isfinite(out.command.thrust));
      EXPECT_TRUE(out.command.moment_B.allFinite());
      EXPECT_TRUE(out.e_R.allFinite() && out.e_omega.allFinite());
    }
  }
}

// --- thrust direction parallel to the heading vector ---------------------------------------

TEST(HeadingSingularity, DesiredAttitudeIsTheLimitFromAbove) {
  const double yaw = 0.3;
  const Vector3d c(std::cos(yaw), std::sin(yaw), 0.0);
  const Vector3d b3_current(0.0, 0.0, 1.0);
  Matrix3d R;
  EXPECT_EQ(flatness::body_frame_or_limit(c, flatness::Heading(yaw), b3_current, R),
            flatness::Singularity::kThrustParallelToHeading);
  ASSERT_TRUE(R.allFinite());
  EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT((R.col(2) - c).norm(), 1e-15);
  // The regular formula tilted towards c from above converges to it, linearly in the tilt.
  for (const double eps : {1e-2, 1e-3, 1e-4}) {
    const Vector3d force = c + eps * Vector3d::UnitZ();
    Matrix3d near;
    EXPECT_EQ(flatness::body_frame_or_limit(force, flatness::Heading(yaw), b3_current, near),
              flatness::Singularity::kNone);
    EXPECT_LT((near - R).norm(), 3.0 * eps) << "eps " << eps;
  }
}

TEST(HeadingSingularity, FlatnessMapReportsItAndFreeFall) {
  const model::Vehicle v = model::preset("crazyflie");
  const double g = v.gravity();
  flatness::FlatOutput f;
  f.time = 1.25;
  f.yaw = 0.0;
  f.acceleration = Vector3d(g, 0.0, -g);  // t = a + g e3 = g e1, parallel to c = e1
  flatness::FlatState out;
  out.thrust = -7.0;  // must be left as it was
  EXPECT_EQ(flatness::flat_state(f, v, out), flatness::Singularity::kThrustParallelToHeading);
  EXPECT_EQ(out.thrust, -7.0);
  try {
    flatness::flat_state(f, v);
    ADD_FAILURE() << "no SingularityError";
  } catch (const flatness::SingularityError& e) {
    EXPECT_EQ(e.kind(), flatness::Singularity::kThrustParallelToHeading);
    EXPECT_EQ(e.time(), 1.25);
  }
  f.acceleration = Vector3d(0.0, 0.0, -g);  // free fall: t = 0
  EXPECT_EQ(flatness::flat_state(f, v, out), flatness::Singularity::kFreeFall);
  // Just off the singular point the map is finite.
  f.acceleration = Vector3d(g, 0.0, -g + 1e-6);
  EXPECT_EQ(flatness::flat_state(f, v, out), flatness::Singularity::kNone);
  EXPECT_TRUE(out.R_WB.allFinite() && out.omega_B.allFinite() && std::isfinite(out.thrust));
}

// Free fall in the controller (catalogue): the thrust vector is zero.
TEST(FreeFall, ControllerKeepsTheCurrentThrustAxis) {
  const model::Vehicle v = model::preset("crazyflie");
  const control::GeometricController c(v);
  model::State s = model::hover_state(v);
  s.R_WB = Eigen::AngleAxisd(0.4, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  control::Reference ref = control::Reference::hover();
  ref.flat.acceleration = Vector3d(0.0, 0.0, -v.gravity());  // r''_des = -g e3: t = 0
  const control::GeometricOutput out = c.evaluate(s, ref);
  EXPECT_TRUE(out.free_fall);
  EXPECT_LT(out.force_des.norm(), 1e-12);
  EXPECT_LT((out.R_des.col(2) - s.R_WB.col(2)).norm(), 1e-15);  // no attitude demanded
  EXPECT_TRUE(out.command.moment_B.allFinite());
  // Attitude priority (the default) lifts u1 just enough for the moment to fit the rotors.
  EXPECT_TRUE(std::isfinite(out.command.thrust));
  EXPECT_GE(out.command.thrust, 0.0);
  EXPECT_LT(out.command.thrust, 0.1 * v.mass() * v.gravity());
  // The plain projection of [Lee10]: u1 = t . R e3 = 0.
  control::GeometricOptions plain;
  plain.attitude_priority = false;
  const control::GeometricOutput out0 = control::GeometricController(v, {}, plain).evaluate(s, ref);
  EXPECT_TRUE(out0.free_fall);
  EXPECT_NEAR(out0.command.thrust, 0.0, 1e-12);
  EXPECT_TRUE(out0.command.moment_B.allFinite());
}

// --- durations from 1e-3 to 1e3 s ----------------------------------------------------------

// J(alpha T) = alpha^(1 - 2k) J(T), and the coefficients of power j scale by alpha^-j: the
// same curve traversed alpha times slower (exact; PiecewisePolynomial::time_scaled).
TEST(Durations, TimeScalingLawFrom1e3To1e3Seconds) {
  const trajectory::MinimumDerivativeProblem base = trajectory::reference_problem(10);
  const auto ref = trajectory::solve_minimum_derivative(base);
  for (const double T : {1e-3, 1e-2, 1.0, 1e2, 1e3}) {
    trajectory::MinimumDerivativeProblem p = base;
    p.set_durations(std::vector<double>(10, T));
    const auto s = trajectory::solve_minimum_derivative(p);
    EXPECT_NEAR(s.cost / (ref.cost * std::pow(T, -7.0)), 1.0, 1e-10) << "T = " << T;
    for (int i = 0; i < 10; ++i) {
      for (int d = 0; d < 3; ++d) {
        for (int j = 0; j <= 7; ++j) {
          const double want = ref.trajectory.coefficient(i, d, j) * std::pow(T, -j);
          const double scale = std::abs(ref.trajectory.coefficient(i, d, 0)) + 1.0;
          EXPECT_NEAR(s.trajectory.coefficient(i, d, j) * std::pow(T, j), want * std::pow(T, j),
                      1e-9 * scale);
        }
      }
    }
  }
}

// Waypoints met, and derivatives 1..6 of the minimum-snap optimum continuous at every
// interior waypoint (its optimality conditions). Every scale from 1e-3 to 1e3 s, two decades within one problem. Six decades side by side
// are beyond what ascending-power coefficients hold (docs/trajectory.md, known limits): the
// continuity of derivatives 4..6 there is off by 1e-2 relative.
TEST(Durations, TwoDecadesInOneProblemAtEveryScale) {
  for (const double lowest : {-3.0, -1.0, 1.0}) {
    const int n = 9;
    std::vector<double> durations;
    for (int i = 0; i < n; ++i) durations.push_back(std::pow(10.0, lowest + 2.0 * i / (n - 1)));
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    Eigen::MatrixXd points(3, n + 1);
    for (int j = 0; j <= n; ++j) points.col(j) = Vector3d(u(gen), u(gen), u(gen));
    const trajectory::MinimumDerivativeProblem p(4, points, durations);
    const auto s = trajectory::solve_minimum_derivative(p);
    const auto& tr = s.trajectory;
    for (double c : tr.coefficients()) ASSERT_TRUE(std::isfinite(c));
    for (int j = 1; j < n; ++j) {
      const double t = tr.breakpoints()[j];
      const double Tl = durations[j - 1], Tr = durations[j];
      for (int r = 0; r <= 6; ++r) {
        Eigen::VectorXd left(3), right(3);
        // End of piece j-1 from its own coefficients (evaluate() at the breakpoint would pick
        // piece j, which starts there).
        for (int d = 0; d < 3; ++d) {
          double v = 0.0;
          for (int m = tr.degree(); m >= r; --m) {
            double falling = 1.0;
            for (int q = m - r + 1; q <= m; ++q) falling *= q;
            v = v * Tl + tr.coefficient(j - 1, d, m) * falling;
          }
          left[d] = v;
        }
        right = tr.evaluate(t, r);  // start of piece j
        // Scale of derivative r near this knot: |waypoint spread| / min(T)^r.
        const double scale = 10.0 / std::pow(std::min(Tl, Tr), r);
        // Derivatives 0..5 meet to 1e-7 of their scale on every build; the sixth, the highest
        // continuous one, measured 1.2e-7 in the -O1 sanitizer build (no FMA contraction, the
        // portable elimination) and below 1e-7 in Release: it carries the elimination's
        // rounding amplified by the two decades of durations.
        const double tolerance = r == 6 ? 3e-7 : 1e-7;
        EXPECT_LT((left - right).norm(), tolerance * scale) << "knot " << j << " derivative " << r;
        if (r == 0) {
          EXPECT_LT((right - points.col(j)).norm(), 1e-12);
        }
      }
    }
  }
}

// --- 10^6 pieces ---------------------------------------------------------------------------

TEST(Durations, OneMillionPieces) {
#ifdef FLATFLIGHT_ASAN
  GTEST_SKIP() << "10^6 pieces take ~1 GB and long under AddressSanitizer; run in Release";
#endif
  const int n = 1'000'000;
  const trajectory::MinimumDerivativeProblem p = trajectory::reference_problem(n);
  const auto s = trajectory::solve_minimum_derivative(p);
  const auto& tr = s.trajectory;
  ASSERT_EQ(tr.piece_count(), n);
  EXPECT_TRUE(std::isfinite(s.cost));
  // The reference problem's cost grows about linearly in N (the figures of docs/trajectory.md:
  // 8.187e7 at N = 1000): per piece it must stay within a factor of 2 of that.
  EXPECT_GT(s.cost / n, 0.5 * 8.187026897750e+07 / 1000);
  EXPECT_LT(s.cost / n, 2.0 * 8.187026897750e+07 / 1000);
  for (double c : tr.coefficients()) {
    if (!std::isfinite(c)) FAIL() << "non-finite coefficient";
  }
  for (int j = 1; j < n; j += 99'991) {
    for (int r = 0; r <= 6; ++r) {
      Eigen::VectorXd left(3), right(3);
      tr.evaluate(tr.breakpoints()[j - 1] + p.durations()[j - 1], r, left.data());
      right = tr.evaluate(tr.breakpoints()[j], r);
      EXPECT_LT((left - right).norm(), 1e-6 * (1.0 + right.norm())) << j << " " << r;
    }
    Eigen::VectorXd q(3);
    tr.evaluate(tr.breakpoints()[j], 0, q.data());
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(q[d], p.value(j, 0, d), 1e-9);
  }
}

// --- very small vehicles: the Pico ---------------------------------------------------------

TEST(Pico, HoverIsAnExactEquilibrium) {
  const model::Vehicle v = model::preset("pico");
  const Eigen::Vector4d w = v.wrench_from_speeds(v.hover_rotor_speeds());
  EXPECT_NEAR(w[0] / (v.mass() * v.gravity()), 1.0, 1e-14);
  EXPECT_LT(w.tail<3>().norm(), 1e-15 * v.mass() * v.gravity());
  std::vector<sim::Agent> agents{
      sim::open_loop_agent(v, model::hover_state(v), v.hover_rotor_speeds(), 500.0)};
  sim::Options o;
  o.duration = 2.0;
  o.log_rate = 0.0;
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LT(r.final_states[0].position.norm(), 1e-9);
  EXPECT_LT(r.final_states[0].omega_B.norm(), 1e-9);
}

// The geometric controller at 500 Hz flies the Pico (J ~ 1e-6 kg m^2, angular accelerations
// ~ 1/s of the Crazyflie's) back from a 0.2 m offset to the equilibrium.
TEST(Pico, ClosedLoopReturnsToHover) {
  const model::Vehicle v = model::preset("pico");
  const control::GeometricController c(v);
  model::State s0 = model::hover_state(v, Vector3d(0.2, -0.1, 0.1));
  s0.R_WB = Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix();
  std::vector<sim::Agent> agents{sim::Agent{
      v,
      s0,
      c,
      [](double) { return control::Reference::hover(); },
      500.0,
      {},
      {},
      {},
      {}}};
  sim::Options o;
  o.duration = 5.0;
  o.physics_dt = 1e-4;
  o.log_rate = 0.0;
  o.ground.mode = sim::GroundMode::kOff;  // its hover at the origin lies half below z = 0
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LT(r.final_states[0].position.norm(), 1e-3);
  EXPECT_LT(math::rotation_angle(r.final_states[0].R_WB), 1e-3);
}

// --- stiff motor lags ----------------------------------------------------------------------

model::Vehicle with_motor_lag(double tau) {
  model::VehicleParams p = model::preset_params("crazyflie");
  for (auto& r : p.rotors) r.motor_time_constant = tau;
  return model::Vehicle(p);
}

// w(t) = w_cmd + (w0 - w_cmd) exp(-t / tau), for tau from h/3 down to h * 1e-6.
TEST(StiffMotorLag, RotorSpeedsFollowTheClosedForm) {
  const double h = 1e-3;
  for (const double tau : {h / 3.0, h / 100.0, h * 1e-6}) {
    const model::Vehicle v = with_motor_lag(tau);
    const model::Integrator integrator(v, h);
    model::State s = model::hover_state(v);
    const model::RotorVector w0 = s.rotor_speeds;
    model::RotorSpeedCommand cmd{model::RotorVector::Constant(4, 0.8 * v.rotor(0).max_speed)};
    for (int k = 1; k <= 20; ++k) {
      s = integrator.step(s, cmd);
      ASSERT_TRUE(s.rotor_speeds.allFinite() && s.omega_B.allFinite() && s.velocity.allFinite());
      for (int i = 0; i < 4; ++i) {
        const double want = cmd.speeds[i] + (w0[i] - cmd.speeds[i]) * std::exp(-k * h / tau);
        EXPECT_NEAR(s.rotor_speeds[i], want, 1e-12 * cmd.speeds[i]) << "tau " << tau << " k " << k;
      }
    }
  }
}

// A closed loop with a lag 1000 times shorter than the physics step stays stable and holds
// hover (the exact exponential cannot overshoot, whatever h / tau).
TEST(StiffMotorLag, ClosedLoopWithMicrosecondLag) {
  const model::Vehicle v = with_motor_lag(1e-6);
  const control::GeometricController c(v);
  std::vector<sim::Agent> agents{sim::Agent{
      v,
      model::hover_state(v, Vector3d(0.1, 0.0, 0.0)),
      c,
      [](double) { return control::Reference::hover(); },
      500.0,
      {},
      {},
      {},
      {}}};
  sim::Options o;
  o.duration = 4.0;
  o.physics_dt = 1e-3;
  o.log_rate = 0.0;
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_LT(r.final_states[0].position.norm(), 1e-3);
}

}  // namespace
}  // namespace flatflight::hardening

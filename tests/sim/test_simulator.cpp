#include <gtest/gtest.h>

#include "../support/timed_law.hpp"

#include "flatflight/error.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"

using namespace flatflight;
using Eigen::Vector3d;

namespace {
sim::Agent hovering(const model::Vehicle& v, const Vector3d& p, double rate = 500.0) {
  const model::State s = model::hover_state(v, p);
  return sim::open_loop_agent(v, s, s.rotor_speeds, rate);
}
}  // namespace

TEST(Simulator, HoldsTheCommandBetweenControlStepsAndLogsAtItsRate) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{hovering(v, Vector3d::Zero(), 50.0)};
  std::vector<double> calls;
  agents[0].controller = flatflight::testing::TimedLaw{[&](double t, const model::State& s) {
    calls.push_back(t);
    return model::Command::speeds(s.rotor_speeds);
  }};
  sim::Options o;
  o.duration = 1.0;
  o.physics_dt = 1e-3;
  o.log_rate = 10.0;
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_EQ(calls.size(), 51u);  // t = 0, 0.02, ..., 1.0
  for (std::size_t i = 0; i < calls.size(); ++i)
    EXPECT_NEAR(calls[i], 0.02 * static_cast<double>(i), 1e-12);
  ASSERT_EQ(r.logs[0].samples.size(), 11u);
  EXPECT_NEAR(r.logs[0].samples.back().t, 1.0, 1e-12);
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.final_states[0].position.norm(), 1e-12);
}

TEST(Simulator, ZeroOrderHoldMatchesSteppingByHand) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{hovering(v, Vector3d::Zero(), 100.0)};
  // A law that depends on the state: its output must be held for 10 physics steps.
  auto law = [&v](double, const model::State& s) {
    return model::Command::thrust_moment(v.hover_thrust() * (1.0 - s.position.z()),
                                         Vector3d(1e-6, 0, 0));
  };
  agents[0].controller = flatflight::testing::TimedLaw{law};
  sim::Options o;
  o.duration = 0.5;
  o.physics_dt = 1e-3;
  o.log_rate = 0.0;
  const sim::Result r = sim::simulate(agents, o);
  model::State s = agents[0].initial;
  const model::Integrator integrator(v, 1e-3);
  model::RotorSpeedCommand held;
  for (int k = 0; k < 500; ++k) {
    if (k % 10 == 0) held.speeds = model::rotor_speed_setpoints(v, law(0.0, s));
    s = integrator.step(s, held);
  }
  EXPECT_EQ(r.final_states[0].position, s.position);
  EXPECT_EQ(r.final_states[0].R_WB, s.R_WB);
}

TEST(Simulator, DetectsDivergenceAndReportsTheTime) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{hovering(v, Vector3d::Zero())};
  agents[0].controller = flatflight::testing::TimedLaw{[](double, const model::State&) {
    return model::Command::thrust_moment(0.3, Vector3d(0, 0, std::nan("")));
  }};
  agents[0].disturbance = [](double t, const model::State&) {
    model::Disturbance d;
    d.torque_B = Vector3d(0, 0, t > 0.25 ? 1e3 : 0.0);
    return d;
  };
  sim::Options o;
  o.duration = 1.0;
  o.physics_dt = 1e-3;
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_TRUE(r.diverged);
  EXPECT_GT(r.divergence_time, 0.25);
  EXPECT_LT(r.divergence_time, 0.3);
  EXPECT_NE(r.message.find("vehicle 0 (crazyflie) diverged at t = "), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("|omega|"), std::string::npos) << r.message;
  EXPECT_FALSE(r.logs[0].samples.empty());  // the log up to then is kept
}

TEST(Simulator, RejectsAControlPeriodThatIsNotAWholeNumberOfSteps) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{hovering(v, Vector3d::Zero(), 300.0)};
  sim::Options o;
  o.physics_dt = 1e-3;
  try {
    sim::simulate(agents, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "agents[0].control_rate");
  }
  o.physics_dt = -1;
  EXPECT_THROW(sim::simulate(agents, o), InputError);
}

TEST(Simulator, ImpulsesAndCollisionsConserveMomentum) {
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{hovering(v, Vector3d(0, 0, 1)), hovering(v, Vector3d(0.5, 0, 1))};
  sim::Options o;
  o.duration = 0.5;
  o.physics_dt = 1e-4;
  o.restitution = 0.5;
  // Push them at each other at 1 m/s each: 2 m/s relative, as in the lecture's experiment.
  o.impulses = {{0.0, 0, Vector3d(v.mass() * 1.0, 0, 0), Vector3d::Zero()},
                {0.0, 1, Vector3d(-v.mass() * 1.0, 0, 0), Vector3d::Zero()}};
  const sim::Result r = sim::simulate(agents, o);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_NEAR(r.contacts[0].relative_speed, 2.0, 1e-9);
  const Vector3d va = r.final_states[0].velocity, vb = r.final_states[1].velocity;
  EXPECT_NEAR(va.x() + vb.x(), 0.0, 1e-12);       // momentum
  EXPECT_NEAR(vb.x() - va.x(), 0.5 * 2.0, 1e-9);  // restitution
}

TEST(Simulator, SeveralVehiclesStepIndependently) {
  const model::Vehicle cf = model::preset("crazyflie"), hb = model::preset("hummingbird");
  std::vector<sim::Agent> both{hovering(cf, Vector3d(0, 0, 0)), hovering(hb, Vector3d(5, 0, 0))};
  model::RotorVector w = cf.hover_rotor_speeds();
  w[0] += 50;
  both[0].controller = control::RotorSpeedHold(w);
  std::vector<sim::Agent> one{both[0]};
  sim::Options o;
  o.duration = 0.3;
  o.physics_dt = 1e-3;
  const sim::Result a = sim::simulate(both, o), b = sim::simulate(one, o);
  EXPECT_EQ(a.final_states[0].position, b.final_states[0].position);
  EXPECT_LT((a.final_states[1].position - Vector3d(5, 0, 0)).norm(), 1e-12);
}

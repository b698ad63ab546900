// The ground in the simulator: bounces, rest, take-off, the default placement rule, and
// several vehicles touching.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/timed_law.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"

using namespace flatflight;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

model::RotorVector stopped(const model::Vehicle& v) {
  return model::RotorVector::Zero(v.rotor_count());
}

// A vehicle whose rotors stand still: a rigid body in free fall.
sim::Agent falling(const model::Vehicle& v, const Vector3d& p,
                   const Matrix3d& R = Matrix3d::Identity(), const Vector3d& v0 = Vector3d::Zero(),
                   const Vector3d& omega_B = Vector3d::Zero()) {
  model::State s;
  s.position = p;
  s.R_WB = R;
  s.velocity = v0;
  s.omega_B = omega_B;
  s.rotor_speeds = stopped(v);
  return sim::open_loop_agent(v, s, s.rotor_speeds);
}

double mechanical_energy(const model::Vehicle& v, const model::State& s) {
  return 0.5 * v.mass() * s.velocity.squaredNorm() + model::rotational_kinetic_energy(v, s) +
         v.mass() * v.gravity() * s.position.z();
}

}  // namespace

TEST(Ground, ABallReboundsToESquaredOfItsDropHeight) {
  const model::Vehicle v = model::preset("crazyflie");
  const double r = 0.02, H = 0.5, e = 0.6, dt = 1e-4;
  std::vector<sim::Agent> agents{falling(v, Vector3d(0, 0, H + r))};
  sim::Options o;
  o.duration = 1.2;
  o.physics_dt = dt;
  o.log_rate = 1.0 / dt;
  o.shapes = {sim::make_shape({{Vector3d::Zero(), Vector3d::Zero(), r}})};
  o.ground.restitution = e;
  const sim::Result res = sim::simulate(agents, o);
  ASSERT_TRUE(res.contact.ground);
  ASSERT_GE(res.contacts.size(), 2u);
  const sim::Contact& first = res.contacts[0];
  EXPECT_EQ(first.a, sim::kGround);
  EXPECT_EQ(first.b, 0);
  // It strikes at sqrt(2 g H), to within the step's penetration.
  const double strike = std::sqrt(2.0 * v.gravity() * H);
  EXPECT_NEAR(first.relative_speed, strike, v.gravity() * dt + 1e-9);
  EXPECT_NEAR(first.impulse_W.z(), v.mass() * (1 + e) * first.relative_speed, 1e-12);
  EXPECT_NEAR(first.impulse_W.head<2>().norm(), 0.0, 1e-15);
  double apex = 0.0;
  for (const sim::LogSample& s : res.logs[0].samples) {
    if (s.t > first.end_time && s.t < res.contacts[1].time)
      apex = std::max(apex, s.state.position.z());
  }
  // The rebound reaches e^2 H, to within a step of motion at the strike speed.
  EXPECT_NEAR(apex - r, e * e * H, strike * dt);
  const double speed_ratio = res.contacts[1].relative_speed / first.relative_speed;
  std::printf(
      "rebound %.5f m of %.5f m = %.5f e^2 H; strike %.4f m/s, sqrt(2 g H) %.4f m/s; kinetic "
      "energy at the second strike over the first %.5f = %.5f e^2\n",
      apex - r, H, (apex - r) / (e * e * H), first.relative_speed, strike,
      speed_ratio * speed_ratio, speed_ratio * speed_ratio / (e * e));
  // The second strike: the rebound speed e times the first.
  EXPECT_NEAR(res.contacts[1].relative_speed, e * first.relative_speed, 2 * v.gravity() * dt);
}

TEST(Ground, AnElasticBallKeepsBouncingToItsDropHeight) {
  // e = 1: each rebound reaches the drop height again, to within a step's motion, and never
  // climbs above it (lifting it out of the overlap at a bounce would pump energy in).
  const model::Vehicle v = model::preset("crazyflie");
  const double r = 0.02, H = 0.3, dt = 5e-4;
  std::vector<sim::Agent> agents{falling(v, Vector3d(0, 0, H + r))};
  sim::Options o;
  o.duration = 2.5;
  o.physics_dt = dt;
  o.log_rate = 1.0 / dt;
  o.shapes = {sim::make_shape({{Vector3d::Zero(), Vector3d::Zero(), r}})};
  o.ground.restitution = 1.0;
  const sim::Result res = sim::simulate(agents, o);
  ASSERT_GE(res.contacts.size(), 5u);
  const double strike = std::sqrt(2.0 * v.gravity() * H);
  for (std::size_t k = 0; k + 1 < res.contacts.size(); ++k) {
    double apex = 0.0;
    for (const sim::LogSample& s : res.logs[0].samples) {
      if (s.t > res.contacts[k].end_time && s.t < res.contacts[k + 1].time) {
        apex = std::max(apex, s.state.position.z() - r);
      }
    }
    EXPECT_LE(apex, H + 1e-9) << "bounce " << k;
    EXPECT_GT(apex, H - 2 * strike * dt) << "bounce " << k;
  }
}

TEST(Ground, ADroppedVehicleComesToRestOnItWithoutGainingEnergy) {
  const model::Vehicle v = model::preset("crazyflie");
  const Matrix3d R = math::exp_so3(Vector3d(0.4, -0.3, 0.2));
  std::vector<sim::Agent> agents{
      falling(v, Vector3d(0, 0, 0.3), R, Vector3d(0.5, -0.2, 0.0), Vector3d(3.0, -2.0, 5.0))};
  sim::Options o;
  o.duration = 3.0;
  o.physics_dt = 5e-4;
  o.log_rate = 2000.0;
  o.ground.restitution = 0.3;
  o.ground.friction = 0.5;
  const sim::Result res = sim::simulate(agents, o);
  ASSERT_TRUE(res.contact.ground);
  const sim::CollisionShape shape = sim::collision_shape(v.params());
  const std::vector<sim::LogSample>& log = res.logs[0].samples;
  const double e0 = mechanical_energy(v, log.front().state);
  double lowest = 1e9, highest_energy = -1e9, largest_rise = 0.0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const model::State& s = log[k].state;
    lowest = std::min(lowest, sim::lowest_point(shape, s.position, s.R_WB));
    const double e = mechanical_energy(v, s);
    highest_energy = std::max(highest_energy, e);
    if (k > 0) largest_rise = std::max(largest_rise, e - mechanical_energy(v, log[k - 1].state));
  }
  std::printf("drop: lowest point %.3g mm, largest energy rise in a step %.3g J (of %.3g J)\n",
              1e3 * lowest, largest_rise, e0);
  EXPECT_GT(lowest, -1e-3);                    // no tunnelling, no sinking
  EXPECT_LE(highest_energy, e0 * (1 + 1e-9));  // never above the energy it was dropped with
  // At rest at the end: still, level enough to lie on its frame, its lowest point on the ground.
  const model::State& end = res.final_states[0];
  EXPECT_LT(end.velocity.norm(), 1e-9);
  EXPECT_LT(end.omega_B.norm(), 1e-7);
  const double rest = sim::lowest_point(shape, end.position, end.R_WB);
  EXPECT_LE(rest, 0.0);
  EXPECT_GT(rest, -o.contact.slop - 1e-5);
  // No jitter: once it rests, one contact event lasts to the end and nothing else starts.
  ASSERT_FALSE(res.contacts.empty());
  EXPECT_NEAR(res.contacts.back().end_time, o.duration, 1e-9);
  EXPECT_LT(res.contacts.back().time, 1.5);
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (log[k].t > 2.0) {
      EXPECT_LT((log[k].state.position - end.position).norm(), 1e-8);
    }
  }
}

TEST(Ground, FrictionStopsAVehicleSpinningFlatOnIt) {
  // Set down level, spinning about b3: its weight rests on the patch's corners (the rings),
  // whose friction brakes the spin at about mu m g r / J_zz, r ~ 5 cm: in milliseconds.
  const model::Vehicle v = model::preset("crazyflie");
  std::vector<sim::Agent> agents{falling(v, Vector3d(0, 0, 0.5 * v.params().body_height),
                                         Matrix3d::Identity(), Vector3d::Zero(),
                                         Vector3d(0, 0, 2.0))};
  sim::Options o;
  o.duration = 0.1;
  o.ground.friction = 0.5;
  const sim::Result res = sim::simulate(agents, o);
  EXPECT_LT(res.final_states[0].omega_B.norm(), 1e-6);
  EXPECT_LT(res.final_states[0].velocity.norm(), 1e-6);
}

TEST(Ground, AVehicleRestingOnItTakesOffAndLeavesIt) {
  const model::Vehicle v = model::preset("crazyflie");
  const double h = v.params().body_height;
  std::vector<sim::Agent> agents{falling(v, Vector3d(0.2, 0.1, 0.5 * h))};
  const model::RotorVector climb = v.hover_rotor_speeds() * std::sqrt(1.3);
  agents[0].controller = flatflight::testing::TimedLaw{[&](double t, const model::State&) {
    return model::Command::speeds(t < 0.5 ? stopped(v) : climb);
  }};
  sim::Options o;
  o.duration = 1.5;
  o.physics_dt = 5e-4;
  o.log_rate = 100.0;
  const sim::Result res = sim::simulate(agents, o);
  ASSERT_TRUE(res.contact.ground);  // it starts on it, not in it: the default rule puts it there
  // Resting, it sinks s = g h^2 / 2 a step and is lifted by `correction` c of its depth
  // beyond the slop: it settles at slop + s (1 - c) / c deep after each step.
  const double c = o.contact.correction;
  const double settled =
      o.contact.slop + 0.5 * v.gravity() * o.physics_dt * o.physics_dt * (1 - c) / c;
  for (const sim::LogSample& s : res.logs[0].samples) {
    if (s.t <= 0.5) {
      EXPECT_LE(s.state.position.z(), 0.5 * h);
      EXPECT_GE(s.state.position.z(), 0.5 * h - settled - 1e-9);
    }
  }
  EXPECT_NEAR(res.logs[0].samples[40].state.position.z(), 0.5 * h - settled, 1e-9);
  ASSERT_EQ(res.contacts.size(), 1u);  // resting from the first step until it lifted off
  EXPECT_LT(res.contacts[0].time, 0.01);
  EXPECT_GT(res.contacts[0].end_time, 0.5);
  EXPECT_LT(res.contacts[0].end_time, 0.7);
  // Until the rotors start at 0.5 s the ground carries all its weight, then less and less.
  const double weight = v.mass() * v.gravity();
  EXPECT_GT(res.contacts[0].impulse_W.z(), weight * (0.5 - o.physics_dt) * (1 - 1e-9));
  EXPECT_LT(res.contacts[0].impulse_W.z(), weight * res.contacts[0].end_time);
  EXPECT_GT(res.final_states[0].position.z(), 0.1);
}

TEST(Ground, OnByDefaultOnlyWhenEveryVehicleStartsAboveIt) {
  const model::Vehicle v = model::preset("crazyflie");
  auto run = [&](const Vector3d& p, sim::GroundMode mode) {
    const model::State s = model::hover_state(v, p);
    model::RotorVector w = s.rotor_speeds;
    w[0] *= 0.999;  // drifts and tilts a little
    std::vector<sim::Agent> agents{sim::open_loop_agent(v, s, w)};
    sim::Options o;
    o.duration = 0.5;
    o.ground.mode = mode;
    return sim::simulate(agents, o);
  };
  // Hovering at the origin (its lower half below z = 0): no ground, the same as without.
  const sim::Result at_origin = run(Vector3d::Zero(), sim::GroundMode::kAuto);
  EXPECT_FALSE(at_origin.contact.ground);
  EXPECT_EQ(at_origin.final_states[0].position,
            run(Vector3d::Zero(), sim::GroundMode::kOff).final_states[0].position);
  EXPECT_LT(at_origin.final_states[0].position.z(), -1e-4);  // sinking where z = 0 would stop it
  // Above it and never touching: the ground is there and changes nothing.
  const sim::Result above = run(Vector3d(0, 0, 1), sim::GroundMode::kAuto);
  EXPECT_TRUE(above.contact.ground);
  EXPECT_TRUE(above.contacts.empty());
  EXPECT_EQ(above.final_states[0].position,
            run(Vector3d(0, 0, 1), sim::GroundMode::kOff).final_states[0].position);
  // Forced on at the origin, the vehicle is pushed out of it.
  const sim::Result forced = run(Vector3d::Zero(), sim::GroundMode::kOn);
  EXPECT_TRUE(forced.contact.ground);
  const model::State& s = forced.final_states[0];
  EXPECT_GT(sim::lowest_point(sim::collision_shape(v.params()), s.position, s.R_WB), -2e-4);
}

TEST(Ground, AnOpenLoopVehicleLandsInsteadOfFallingForEver) {
  const model::Vehicle v = model::preset("hummingbird");
  std::vector<sim::Agent> agents{falling(v, Vector3d(0, 0, 2.0))};
  sim::Options o;
  o.duration = 5.0;  // long enough to fall 120 m without a ground
  const sim::Result res = sim::simulate(agents, o);
  const model::State& s = res.final_states[0];
  EXPECT_NEAR(s.position.z(), 0.5 * v.params().body_height, 2e-4);
  EXPECT_LT(s.velocity.norm(), 1e-9);
  EXPECT_FALSE(res.diverged);
}

TEST(Ground, AVehicleDroppedOnAnotherRestsOnItAndMomentumIsKeptBetweenThem) {
  const model::Vehicle v = model::preset("crazyflie");
  const double h = v.params().body_height;
  std::vector<sim::Agent> agents{
      falling(v, Vector3d(0, 0, 0.5 * h)),
      falling(v, Vector3d(0.01, 0.0, 0.2), math::exp_so3(Vector3d(0, 0, 0.3)))};
  sim::Options o;
  o.duration = 2.0;
  o.physics_dt = 5e-4;
  o.restitution = 0.2;
  const sim::Result res = sim::simulate(agents, o);
  const model::State& low = res.final_states[0];
  const model::State& high = res.final_states[1];
  // Stacked: the upper one lies on the lower, one body height up, both still.
  EXPECT_NEAR(high.position.z() - low.position.z(), h, 5e-4);
  EXPECT_NEAR(low.position.z(), 0.5 * h, 5e-4);
  EXPECT_LT(high.velocity.norm() + low.velocity.norm(), 1e-6);
  bool between = false;
  for (const sim::Contact& c : res.contacts) between = between || (c.a == 0 && c.b == 1);
  EXPECT_TRUE(between);
}

TEST(Ground, VehicleContactConservesLinearMomentumThroughARun) {
  // Without gravity and thrust only contact acts between the two: their momentum is kept
  // exactly, position correction included.
  model::VehicleParams p = model::preset_params("crazyflie");
  p.gravity = 0.0;
  const model::Vehicle v(p);
  std::vector<sim::Agent> agents{
      falling(v, Vector3d(0, 0, 1), Matrix3d::Identity(), Vector3d(1.0, 0.1, 0.05),
              Vector3d(0, 0, 4)),
      falling(v, Vector3d(0.2, 0.02, 1.01), math::exp_so3(Vector3d(0.2, 0.1, 0.5)),
              Vector3d(-1.0, 0, 0), Vector3d(2, -3, 0))};
  sim::Options o;
  o.duration = 0.4;
  o.physics_dt = 5e-4;
  o.friction = 0.6;
  const sim::Result res = sim::simulate(agents, o);
  ASSERT_FALSE(res.contacts.empty());
  const Vector3d before = v.mass() * (agents[0].initial.velocity + agents[1].initial.velocity);
  const Vector3d after = v.mass() * (res.final_states[0].velocity + res.final_states[1].velocity);
  EXPECT_LT((after - before).norm(), 1e-14);
  EXPECT_GT((res.final_states[0].velocity - agents[0].initial.velocity).norm(), 0.5);
  // The logged impulses account for the change of each one's momentum.
  Vector3d logged = Vector3d::Zero();
  for (const sim::Contact& c : res.contacts) logged += c.impulse_W;
  EXPECT_LT(
      (logged - v.mass() * (res.final_states[1].velocity - agents[1].initial.velocity)).norm(),
      1e-14);
}

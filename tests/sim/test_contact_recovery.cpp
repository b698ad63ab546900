// The Nonlinear Control lecture's experiment: two vehicles commanded into each other at a
// relative speed of 2 m/s collide, are kicked in attitude, and recover to hover under the
// geometric controller.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"

using namespace flatflight;
using Eigen::Vector3d;

namespace {

struct Encounter {
  double restitution = 0.5;
  double friction = 0.3;
  double altitude = 1.0;          // m, of the encounter above the ground
  double height_offset = 0.01;    // m, B above A
  double lateral_offset = 0.0;    // m, B beside A (y)
  double yaw_b = 0.0;             // rad, B's heading
  bool hover_controller = false;  // the linearised hover controller instead of the geometric
};

struct Outcome {
  bool collided = false, diverged = false;
  double impact_time = 0.0;     // s
  double relative_speed = 0.0;  // m/s, along the normal, at the impact
  double kick = 0.0;            // rad/s, the jump of |omega| over the impact step
  double max_tilt = 0.0;        // deg, after the impact
  double max_rate = 0.0;        // rad/s, |omega| after the impact
  double recovery = 1e9;        // s after the impact until tilt < 2 deg, |omega| < 1 rad/s and
                                // position error < 2 cm for good
  double final_error = 1e9;     // m, to the station, at the end
  int events = 0;               // vehicle-vehicle contact events
  int ground_events = 0;        // contact events with the ground
  double lowest = 1e9;          // m, the lowest centre height after the impact
};

constexpr double kStart = 0.2;     // m, each starts this far from the middle ...
constexpr double kSpeed = 1.0;     // m/s, flying at this speed towards the other
constexpr double kStation = 0.15;  // m, the station each holds after the impact
constexpr double kDuration = 4.0;

// Each reference flies its vehicle at 1 m/s straight at the other, until just after their
// shapes would touch (centres 2 x 66 mm apart), then holds a station 8 cm back from there.
Outcome collide(const Encounter& setup) {
  const model::Vehicle cf = model::preset("crazyflie");
  const control::GeometricController geometric(cf);
  const control::HoverController hover(cf);
  const bool linear = setup.hover_controller;
  const double reach = 2.0 * cf.params().radius;
  const double t_switch = (2.0 * kStart - reach) / (2.0 * kSpeed) + 0.02;
  struct Side {
    Vector3d start, velocity, station;
    double yaw;
  };
  const Side sides[2] = {
      {Vector3d(-kStart, -0.5 * setup.lateral_offset, setup.altitude - 0.5 * setup.height_offset),
       Vector3d(kSpeed, 0, 0), Vector3d(-kStation, -0.5 * setup.lateral_offset, setup.altitude),
       0.0},
      {Vector3d(kStart, 0.5 * setup.lateral_offset, setup.altitude + 0.5 * setup.height_offset),
       Vector3d(-kSpeed, 0, 0), Vector3d(kStation, 0.5 * setup.lateral_offset, setup.altitude),
       setup.yaw_b}};
  std::vector<sim::Agent> agents;
  for (const Side& side : sides) {
    auto reference = [side, t_switch](double t) {
      if (t >= t_switch) return control::Reference::hover(side.station, side.yaw);
      control::Reference r = control::Reference::hover(side.start + side.velocity * t, side.yaw);
      r.flat.velocity = side.velocity;
      return r;
    };
    model::State s = model::hover_state(cf, side.start);
    s.velocity = side.velocity;
    s.R_WB = math::exp_so3(Vector3d(0, 0, side.yaw));
    control::AnyController controller =
        linear ? control::AnyController(hover) : control::AnyController(geometric);
    agents.push_back(sim::Agent{cf, s, controller, reference, 500.0, {}, {}, {}, {}});
  }
  sim::Options o;
  o.duration = kDuration;
  o.physics_dt = 5e-4;
  o.log_rate = 2000.0;  // every physics step
  o.restitution = setup.restitution;
  o.friction = setup.friction;
  const sim::Result r = sim::simulate(agents, o);
  Outcome out;
  out.diverged = r.diverged;
  for (const sim::Contact& c : r.contacts) {
    if (c.a == sim::kGround) {
      ++out.ground_events;
      continue;
    }
    if (!out.collided) {
      out.impact_time = c.time;
      out.relative_speed = c.relative_speed;
    }
    out.collided = true;
    ++out.events;
  }
  if (!out.collided) return out;
  double last_bad = out.impact_time;
  out.final_error = 0.0;
  for (int i = 0; i < 2; ++i) {
    const std::vector<sim::LogSample>& log = r.logs[static_cast<std::size_t>(i)].samples;
    for (std::size_t k = 1; k < log.size(); ++k) {
      // The first sample at the impact time holds the state after the impulse.
      if (std::abs(log[k].t - out.impact_time) < 1e-9) {
        out.kick = std::max(out.kick, (log[k].state.omega_B - log[k - 1].state.omega_B).norm());
      }
    }
    for (const sim::LogSample& s : log) {
      if (s.t < out.impact_time) continue;
      const double tilt = std::acos(std::clamp(s.state.R_WB(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
      const double rate = s.state.omega_B.norm();
      const double error = (s.state.position - sides[i].station).norm();
      out.max_tilt = std::max(out.max_tilt, tilt);
      out.max_rate = std::max(out.max_rate, rate);
      out.lowest = std::min(out.lowest, s.state.position.z());
      if (tilt > 2.0 || rate > 1.0 || error > 0.02) last_bad = std::max(last_bad, s.t);
    }
    out.final_error =
        std::max(out.final_error,
                 (r.final_states[static_cast<std::size_t>(i)].position - sides[i].station).norm());
  }
  out.recovery = last_bad - out.impact_time;
  return out;
}

void print(const char* what, const Encounter& s, const Outcome& o) {
  std::printf(
      "%-14s e %.1f mu %.1f dz %3.1f cm dy %3.1f cm: hit at %.4f s, %.3f m/s normal, %d "
      "event(s); kick %5.1f rad/s, max tilt %5.1f deg, max |omega| %5.1f rad/s, recovered "
      "%.2f s after, final error %.1e m; lowest %.3f m, %d ground event(s)\n",
      what, s.restitution, s.friction, 100 * s.height_offset, 100 * s.lateral_offset, o.impact_time,
      o.relative_speed, o.events, o.kick, o.max_tilt, o.max_rate, o.recovery, o.final_error,
      o.lowest, o.ground_events);
}

// The experiment: B 1 cm higher, 2 cm aside and turned 45 degrees, so that a propeller ring
// strikes an arm and a ring on a slant.
Encounter slanted(double restitution = 0.5, double friction = 0.3, double altitude = 1.0) {
  Encounter s;
  s.altitude = altitude;
  s.restitution = restitution;
  s.friction = friction;
  s.lateral_offset = 0.02;
  s.yaw_b = M_PI / 4;
  return s;
}

}  // namespace

TEST(CollisionRecovery, HeadOnAtTheSameHeightIsAPureBounce) {
  Encounter s;
  s.height_offset = 0.0;
  const Outcome o = collide(s);
  print("head-on, level", s, o);
  ASSERT_TRUE(o.collided);
  EXPECT_NEAR(o.relative_speed, 2.0, 1e-9);  // tracked exactly until the impact
  EXPECT_LT(o.kick, 1e-9);                   // symmetric about both centres: no spin
  EXPECT_LT(o.recovery, 1.5);
  EXPECT_LT(o.final_error, 2e-3);
}

TEST(CollisionRecovery, TwoCrazyfliesAt2MetresPerSecondAreKickedAndRecoverToHover) {
  const Encounter s = slanted();
  const Outcome o = collide(s);
  print("the experiment", s, o);
  ASSERT_TRUE(o.collided);
  EXPECT_FALSE(o.diverged);
  EXPECT_GT(o.relative_speed, 1.0);  // the closing speed of 2 m/s along a tilted normal
  EXPECT_LE(o.relative_speed, 2.0 + 1e-9);
  EXPECT_GT(o.kick, 10.0);  // kicked in attitude ...
  EXPECT_GT(o.max_tilt, 20.0);
  EXPECT_LT(o.recovery, 3.0);  // ... and back at hover, in the air
  EXPECT_LT(o.final_error, 2e-3);
  EXPECT_EQ(o.ground_events, 0);
}

// In free air (5 m up, the ground out of reach for all that recover). Frictionless with
// e >= 0.5 the impact flips the pair past 120 degrees and spins them: they fall more than 3 m
// and have not recovered within the run (docs/simulation.md); printed, not asserted.
TEST(CollisionRecovery, RecoversAcrossRestitutionAndFriction) {
  for (double e : {0.0, 0.5, 0.9}) {
    for (double mu : {0.0, 0.3, 0.8}) {
      const Encounter s = slanted(e, mu, 5.0);
      const Outcome o = collide(s);
      print("sweep", s, o);
      ASSERT_TRUE(o.collided);
      EXPECT_FALSE(o.diverged);
      if (mu == 0.0 && e >= 0.5) continue;
      EXPECT_LT(o.recovery, 3.0) << "e " << e << " mu " << mu;
      EXPECT_LT(o.final_error, 2e-3) << "e " << e << " mu " << mu;
      EXPECT_EQ(o.ground_events, 0) << "e " << e << " mu " << mu;
    }
  }
}

TEST(CollisionRecovery, TheHoverControllerLosesWhatTheGeometricOneRecovers) {
  // The experiment under the linearised hover controller: tilted 72 degrees, it is lost.
  Encounter s = slanted();
  s.hover_controller = true;
  const Outcome lost = collide(s);
  print("hover", s, lost);
  EXPECT_GT(lost.final_error, 1.0);
  // In free air it recovers only where friction keeps the tilt small (mu = 0.8).
  for (double e : {0.0, 0.5, 0.9}) {
    for (double mu : {0.0, 0.3, 0.8}) {
      s = slanted(e, mu, 5.0);
      s.hover_controller = true;
      const Outcome o = collide(s);
      print("hover sweep", s, o);
      ASSERT_TRUE(o.collided);
      if (mu > 0.5) {
        EXPECT_LT(o.final_error, 2e-3) << "e " << e << " mu " << mu;
      } else {
        EXPECT_GT(o.final_error, 0.1) << "e " << e << " mu " << mu;
      }
    }
  }
}

// Collision shapes, segment distance and the contact impulses, checked against brute force,
// conservation laws and the analytic one-point solutions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/contact.hpp"

using namespace flatflight;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Linear and angular momentum about the world origin, and kinetic energy, of several bodies.
struct Invariants {
  Vector3d linear = Vector3d::Zero(), angular = Vector3d::Zero();
  double energy = 0.0;
};
Invariants invariants(const std::vector<sim::ContactBody>& bodies,
                      const std::vector<model::State>& states) {
  Invariants out;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const model::State& s = states[i];
    const double m = bodies[i].mass;
    const Matrix3d& J = bodies[i].inertia;
    out.linear += m * s.velocity;
    out.angular += s.position.cross(m * s.velocity) + s.R_WB * (J * s.omega_B);
    out.energy += 0.5 * m * s.velocity.squaredNorm() + 0.5 * s.omega_B.dot(J * s.omega_B);
  }
  return out;
}

sim::ContactWorld frictionless(double restitution) {
  sim::ContactWorld w;
  w.vehicles = {restitution, 0.0};
  w.solver.correction = 0.0;  // velocities only: the conservation laws hold exactly
  return w;
}

sim::ContactBody ball(double mass, double radius) {
  sim::ContactBody b;
  b.mass = mass;
  b.inertia = 0.4 * mass * radius * radius * Matrix3d::Identity();
  b.shape = sim::make_shape({{Vector3d::Zero(), Vector3d::Zero(), radius}});
  return b;
}

model::State at(const Vector3d& p, const Vector3d& v = Vector3d::Zero(),
                const Matrix3d& R = Matrix3d::Identity(), const Vector3d& w = Vector3d::Zero()) {
  model::State s;
  s.position = p;
  s.velocity = v;
  s.R_WB = R;
  s.omega_B = w;
  return s;
}

// The smallest surface gap between two shapes at their poses (negative: overlap).
double gap(const sim::CollisionShape& a, const model::State& sa, const sim::CollisionShape& b,
           const model::State& sb) {
  double g = 1e300;
  for (const sim::Capsule& ca : a.capsules) {
    for (const sim::Capsule& cb : b.capsules) {
      const sim::SegmentClosestPoints c =
          sim::closest_points(sa.position + sa.R_WB * ca.p0, sa.position + sa.R_WB * ca.p1,
                              sb.position + sb.R_WB * cb.p0, sb.position + sb.R_WB * cb.p1);
      g = std::min(g, (c.on_q - c.on_p).norm() - ca.radius - cb.radius);
    }
  }
  return g;
}

// Moves b along `direction` from a until the shapes overlap by `depth`.
void place_touching(const sim::CollisionShape& a, const model::State& sa,
                    const sim::CollisionShape& b, model::State& sb, const Vector3d& direction,
                    double depth) {
  double lo = 0.0, hi = a.bounding_radius + b.bounding_radius;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    sb.position = sa.position + mid * direction;
    (gap(a, sa, b, sb) > -depth ? hi : lo) = mid;
  }
  sb.position = sa.position + lo * direction;
}

// Random numbers drawn in a fixed order: function arguments are evaluated in an unspecified
// order, so Vector3d(g(rng), g(rng), g(rng)) would differ between compilers.
class Random {
 public:
  explicit Random(unsigned seed) : rng_(seed) {}
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  double uniform() { return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_); }
  Vector3d normal3() {
    const double x = normal(), y = normal(), z = normal();  // in order: comma-separated
    return Vector3d(x, y, z);                               // declarators are sequenced
  }
  Vector3d uniform3() {
    const double x = uniform(), y = uniform(), z = uniform();
    return Vector3d(x, y, z);
  }
  Matrix3d rotation(double scale = 1.0) { return math::exp_so3(scale * normal3()); }
  // A random motion: velocity, attitude (rotation vector scaled by `turn`), body rates scaled
  // by `spin`.
  model::State moving(const Vector3d& p, double spin, double turn = 1.0) {
    const Vector3d v = normal3();
    const Matrix3d R = rotation(turn);
    const Vector3d w = spin * normal3();
    return at(p, v, R, w);
  }

 private:
  std::mt19937 rng_;
};

}  // namespace

TEST(SegmentDistance, MatchesADenseSearchOnRandomAndParallelSegments) {
  Random random(7);
  for (int trial = 0; trial < 300; ++trial) {
    Vector3d p0 = random.uniform3(), p1 = random.uniform3();
    Vector3d q0 = random.uniform3(), q1 = random.uniform3();
    if (trial % 5 == 1) q1 = q0 + 0.7 * (p1 - p0);                // parallel
    if (trial % 5 == 2) q1 = q0;                                  // a point
    if (trial % 5 == 3) p1 = p0 + 1e-3 * (q1 - q0).normalized();  // a short one
    const sim::SegmentClosestPoints c = sim::closest_points(p0, p1, q0, q1);
    const double d = (c.on_q - c.on_p).norm();
    EXPECT_LE(c.s, 1.0);
    EXPECT_GE(c.s, 0.0);
    EXPECT_LE(c.t, 1.0);
    EXPECT_GE(c.t, 0.0);
    EXPECT_LT((c.on_p - (p0 + c.s * (p1 - p0))).norm(), 1e-12);
    // Dense search over both parameters, refined around its best.
    double best = 1e300, bs = 0, bt = 0;
    const int n = 200;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        const double e = ((q0 + t * (q1 - q0)) - (p0 + s * (p1 - p0))).norm();
        if (e < best) best = e, bs = s, bt = t;
      }
    }
    for (int i = -100; i <= 100; ++i) {
      for (int j = -100; j <= 100; ++j) {
        const double s = std::clamp(bs + i * 1e-4 / n * 100, 0.0, 1.0);
        const double t = std::clamp(bt + j * 1e-4 / n * 100, 0.0, 1.0);
        best = std::min(best, ((q0 + t * (q1 - q0)) - (p0 + s * (p1 - p0))).norm());
      }
    }
    EXPECT_LE(d, best + 1e-12) << "trial " << trial;
    EXPECT_GT(d, best - 1e-6) << "trial " << trial;
  }
}

TEST(SegmentDistance, ParallelOverlapGivesItsMiddle) {
  const sim::SegmentClosestPoints c = sim::closest_points(
      Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0.4, 0.1, 0), Vector3d(2.0, 0.1, 0));
  EXPECT_NEAR(c.s, 0.7, 1e-12);  // overlap [0.4, 1.0]
  EXPECT_NEAR(c.on_q.x(), 0.7, 1e-12);
  EXPECT_NEAR((c.on_q - c.on_p).norm(), 0.1, 1e-12);
}

TEST(CollisionShape, CrazyflieReachesItsPropellerTipsAndSpansItsHeight) {
  const model::VehicleParams p = model::preset_params("crazyflie");
  const sim::CollisionShape s = sim::collision_shape(p);
  EXPECT_EQ(s.capsules.size(), 1u + 4u + 4u * 8u);     // hull, arms, rings
  EXPECT_EQ(s.end_spheres.size(), 1u + 4u + 4u * 8u);  // shared ends counted once
  // Hub at 0.043 m plus the 23 mm propeller: the 66 mm of half tip-to-tip.
  EXPECT_NEAR(s.bounding_radius, 0.043 + 0.023, 1e-12);
  EXPECT_NEAR(s.bounding_radius, p.radius, 1e-12);
  EXPECT_NEAR(sim::lowest_point(s, Vector3d(0, 0, 1), Matrix3d::Identity()),
              1.0 - 0.5 * p.body_height, 1e-12);
  // Rolled 90 degrees about x (body y -> world z), the propeller tip of a rotor at body
  // y = -d is lowest: the ring vertex at 270 degrees, -(d + ring) - r = -(d + rotor_radius).
  const Matrix3d roll = math::exp_so3(Vector3d(M_PI / 2, 0, 0));
  const double d = 0.043 * std::sqrt(0.5);
  EXPECT_NEAR(sim::lowest_point(s, Vector3d::Zero(), roll), -(d + 0.023), 1e-12);
  double lowest = 1e9;
  for (const sim::Capsule& c : s.capsules) {
    for (const Vector3d& e : {c.p0, c.p1}) lowest = std::min(lowest, (roll * e).z() - c.radius);
  }
  EXPECT_DOUBLE_EQ(sim::lowest_point(s, Vector3d::Zero(), roll), lowest);
}

TEST(CollisionShape, WithoutAHeightIsTheEnclosingSphereAndRejectsBadShapes) {
  model::VehicleParams p = model::preset_params("hummingbird");
  p.body_height = 0.0;
  const sim::CollisionShape s = sim::collision_shape(p);
  ASSERT_EQ(s.capsules.size(), 1u);
  EXPECT_DOUBLE_EQ(s.capsules[0].radius, p.radius);
  EXPECT_THROW(sim::make_shape({{Vector3d::Zero(), Vector3d(1, 0, 0), -0.1}}), InputError);
  EXPECT_THROW(sim::make_shape({{Vector3d(NAN, 0, 0), Vector3d(1, 0, 0), 0.1}}), InputError);
  sim::ShapeOptions o;
  o.ring_segments = 2;
  EXPECT_THROW(sim::collision_shape(p, o), InputError);
}

TEST(ContactImpulse, HeadOnSpheresFollowNewtonsLawAndLoseTheAnalyticEnergy) {
  for (double e : {0.0, 0.3, 1.0}) {
    const double ma = 0.03, mb = 0.05, r = 0.02;
    std::vector<sim::ContactBody> bodies{ball(ma, r), ball(mb, r)};
    std::vector<model::State> s{at(Vector3d(0, 0, 0), Vector3d(1.5, 0, 0)),
                                at(Vector3d(0.0399, 0, 0), Vector3d(-0.5, 0, 0))};
    const Invariants before = invariants(bodies, s);
    sim::ContactSystem contacts(bodies, frictionless(e), 1e-3, 9.81);
    contacts.step(0.0, s);
    ASSERT_EQ(contacts.points().size(), 1u);
    // 1D impact: the relative velocity -2 m/s becomes +2e m/s, momentum conserved.
    const double closing = 2.0, reduced = ma * mb / (ma + mb);
    EXPECT_NEAR(s[1].velocity.x() - s[0].velocity.x(), e * closing, 1e-12);
    const Invariants after = invariants(bodies, s);
    EXPECT_NEAR((after.linear - before.linear).norm(), 0.0, 1e-15);
    EXPECT_NEAR(after.energy, before.energy - 0.5 * reduced * (1 - e * e) * closing * closing,
                1e-14);
    EXPECT_NEAR(contacts.points()[0].approach_speed, closing, 1e-12);
    EXPECT_NEAR(contacts.points()[0].impulse_W.x(), (1 + e) * reduced * closing, 1e-12);
  }
}

TEST(ContactImpulse, RandomVehicleCollisionsConserveMomentumAndNeverGainEnergy) {
  const model::Vehicle cf = model::preset("crazyflie"), hb = model::preset("hummingbird");
  Random random(11);
  int collided = 0, several = 0;
  long fallbacks = 0;
  double worst_linear = 0.0, worst_angular = 0.0, worst_energy = 0.0;  // relative
  for (int trial = 0; trial < 400; ++trial) {
    const bool mixed = trial % 2 == 1;
    std::vector<sim::ContactBody> bodies{
        sim::contact_body(cf, sim::collision_shape(cf.params())),
        mixed ? sim::contact_body(hb, sim::collision_shape(hb.params()))
              : sim::contact_body(cf, sim::collision_shape(cf.params()))};
    // Every third pair nearly level, so that arms and rings lie side by side.
    const double turn = trial % 3 == 0 ? 0.05 : 1.0;
    std::vector<model::State> s{random.moving(Vector3d(0.3, -0.2, 1.0), 10.0, turn)};
    s.push_back(random.moving(Vector3d::Zero(), 10.0, turn));
    const Vector3d direction = random.normal3().normalized();
    place_touching(bodies[0].shape, s[0], bodies[1].shape, s[1], direction,
                   1e-3 * std::abs(random.uniform()));
    // Closing along the line of centres, so most of them collide.
    s[1].velocity -= 2.0 * direction;
    sim::ContactWorld world;
    const double e = std::abs(random.uniform()), mu = 1.5 * std::abs(random.uniform());
    world.vehicles = {e, mu};
    world.solver.correction = 0.0;
    const Invariants before = invariants(bodies, s);
    sim::ContactSystem contacts(bodies, world, 5e-4, 9.81);
    contacts.step(0.0, s);
    const Invariants after = invariants(bodies, s);
    bool impulse = false;
    for (const sim::ContactPoint& p : contacts.points()) impulse = impulse || !p.impulse_W.isZero();
    if (!impulse) continue;
    ++collided;
    several += contacts.points().size() > 1;
    fallbacks += contacts.summary().friction_fallbacks;
    const double p_scale = bodies[0].mass * s[0].velocity.norm() + 1e-3;
    EXPECT_LT((after.linear - before.linear).norm(), 1e-12 * p_scale) << trial;
    const double l_scale = before.angular.norm() + after.angular.norm();
    EXPECT_LT((after.angular - before.angular).norm(), 1e-12 * l_scale) << trial;
    EXPECT_LE(after.energy, before.energy * (1 + 1e-10)) << trial;
    worst_linear = std::max(worst_linear, (after.linear - before.linear).norm() / p_scale);
    worst_angular = std::max(worst_angular, (after.angular - before.angular).norm() / l_scale);
    worst_energy = std::max(worst_energy, after.energy / before.energy - 1.0);
  }
  EXPECT_GT(collided, 300);
  EXPECT_GT(several, 15);
  std::printf(
      "random vehicle pairs: %d collided (%d at several points), %ld friction fallbacks; "
      "largest relative change of linear momentum %.1e, angular momentum %.1e, largest energy "
      "gain %.1e\n",
      collided, several, fallbacks, worst_linear, worst_angular, worst_energy);
}

TEST(ContactImpulse, ElasticFrictionlessVehicleCollisionsConserveEnergy) {
  const model::Vehicle cf = model::preset("crazyflie");
  Random random(5);
  int collided = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<sim::ContactBody> bodies(2,
                                         sim::contact_body(cf, sim::collision_shape(cf.params())));
    std::vector<model::State> s{random.moving(Vector3d::Zero(), 5.0)};
    s.push_back(random.moving(Vector3d::Zero(), 5.0));
    const Vector3d direction = random.normal3().normalized();
    place_touching(bodies[0].shape, s[0], bodies[1].shape, s[1], direction, 5e-4);
    s[1].velocity -= 2.0 * direction;
    const Invariants before = invariants(bodies, s);
    sim::ContactSystem contacts(bodies, frictionless(1.0), 5e-4, 9.81);
    contacts.step(0.0, s);
    if (contacts.points().empty()) continue;
    ++collided;
    const Invariants after = invariants(bodies, s);
    EXPECT_NEAR(after.energy, before.energy, 1e-12 * before.energy) << trial;
    EXPECT_EQ(contacts.summary().iteration_limits, 0);
    EXPECT_EQ(contacts.summary().friction_fallbacks + contacts.summary().inelastic_fallbacks, 0);
  }
  EXPECT_GT(collided, 150);
}

TEST(ContactImpulse, MirrorImageCollisionGivesMirrorImageResults) {
  const model::Vehicle cf = model::preset("crazyflie");
  const Matrix3d M = Eigen::Vector3d(-1, 1, 1).asDiagonal();  // the plane x = 0
  Random random(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<sim::ContactBody> bodies(2,
                                         sim::contact_body(cf, sim::collision_shape(cf.params())));
    const Matrix3d Ra = math::exp_so3(0.3 * random.normal3());
    const Vector3d offset = 0.01 * random.normal3();
    const Vector3d pa(-0.062, offset.y(), 1.0 + offset.z()), va(1.0, 10 * offset.x(), 0.0);
    const Vector3d wa_W = random.normal3();
    // The image: positions and velocities reflected, R -> M R M, and the angular velocity
    // (a pseudo-vector) -M w.
    std::vector<model::State> s{
        at(pa, va, Ra, Ra.transpose() * wa_W),
        at(M * pa, M * va, M * Ra * M, (M * Ra * M).transpose() * (-M * wa_W))};
    sim::ContactWorld world;
    world.vehicles = {0.5, 0.4};
    world.solver.correction = 0.0;
    sim::ContactSystem contacts(bodies, world, 5e-4, 9.81);
    contacts.step(0.0, s);
    if (contacts.points().empty()) continue;
    EXPECT_LT((s[1].velocity - M * s[0].velocity).norm(), 1e-9) << trial;
    EXPECT_LT((s[1].R_WB * s[1].omega_B + M * (s[0].R_WB * s[0].omega_B)).norm(), 1e-7) << trial;
    EXPECT_LT(s[0].velocity.x(), 1.0) << trial;  // it was pushed back
  }
}

TEST(ContactImpulse, AnOffCentreHitSpinsTheVehicleAsRCrossPPredicts) {
  // A ball flies along -y into the tip of a resting crazyflie's +x propeller ring.
  const model::Vehicle cf = model::preset("crazyflie");
  std::vector<sim::ContactBody> bodies{sim::contact_body(cf, sim::collision_shape(cf.params())),
                                       ball(0.01, 0.01)};
  const double d = 0.043 * std::sqrt(0.5);
  const Vector3d tip(d + 0.023, d, 0.0);  // the outermost point of rotor 1's ring, +x side
  std::vector<model::State> s{at(Vector3d::Zero()),
                              at(tip + Vector3d(0.0099, 0, 0), Vector3d(-2.0, 0, 0))};
  sim::ContactSystem contacts(bodies, frictionless(0.5), 5e-4, 9.81);
  contacts.step(0.0, s);
  ASSERT_FALSE(contacts.points().empty());
  Vector3d P = Vector3d::Zero(), L = Vector3d::Zero();  // on the vehicle (body a)
  for (const sim::ContactPoint& p : contacts.points()) {
    P -= p.impulse_W;
    L += p.point_W.cross(-p.impulse_W);
  }
  EXPECT_LT(P.x(), 0.0);
  // Pushed along -x at y = +d: r x P points along +z, so the vehicle yaws positively.
  const Vector3d w_W = s[0].R_WB * s[0].omega_B;
  EXPECT_GT(w_W.z(), 0.0);
  EXPECT_LT((w_W - cf.inertia_inverse() * L).norm(), 1e-9 * w_W.norm());
  EXPECT_LT((s[0].velocity - P / cf.mass()).norm(), 1e-12);
}

TEST(ContactImpulse, SlidingFrictionIsMuTimesTheNormalImpulseAndSticksWhenItCan) {
  const double mu = 0.4;
  sim::ContactWorld world;
  world.ground = true;
  world.ground_material = {0.0, mu};
  world.solver.correction = 0.0;
  std::vector<sim::ContactBody> bodies{ball(0.03, 0.02)};
  {
    // Fast slip, slow closing: slides; the impulse opposes the slip, |lambda_t| = mu lambda_n.
    std::vector<model::State> s{at(Vector3d(0, 0, 0.0199), Vector3d(3.0, -1.0, -0.5))};
    sim::ContactSystem contacts(bodies, world, 5e-4, 9.81);
    contacts.step(0.0, s);
    ASSERT_EQ(contacts.points().size(), 1u);
    const Vector3d lambda = contacts.points()[0].impulse_W;
    const Vector3d tangential(lambda.x(), lambda.y(), 0.0);
    EXPECT_NEAR(tangential.norm(), mu * lambda.z(), 1e-12 * lambda.norm());
    EXPECT_NEAR(tangential.normalized().dot(-Vector3d(3.0, -1.0, 0).normalized()), 1.0, 1e-12);
    EXPECT_NEAR(s[0].velocity.z(), 0.0, 1e-12);  // inelastic
    EXPECT_NEAR(lambda.z(), 0.03 * 0.5, 1e-12);
  }
  {
    // Slow slip, fast closing: sticks; the contact point stops (the ball rolls).
    std::vector<model::State> s{at(Vector3d(0, 0, 0.0199), Vector3d(0.1, 0.0, -2.0))};
    sim::ContactSystem contacts(bodies, world, 5e-4, 9.81);
    contacts.step(0.0, s);
    const Vector3d w_W = s[0].R_WB * s[0].omega_B;
    const Vector3d contact_velocity = s[0].velocity + w_W.cross(Vector3d(0, 0, -0.0199));
    EXPECT_LT(contact_velocity.norm(), 1e-12);
    // A solid ball keeps 5/7 of its speed (the angular momentum about the contact point).
    EXPECT_NEAR(s[0].velocity.x(), 0.1 * 5.0 / 7.0, 1e-3);
  }
}

TEST(ContactImpulse, RejectsBadMaterialsNamingTheField) {
  sim::ContactWorld world;
  world.vehicles.restitution = 1.5;
  try {
    sim::ContactSystem c({ball(1, 1)}, world, 1e-3, 9.81);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "restitution");
  }
  world.vehicles.restitution = 0.5;
  world.ground_material.friction = -1;
  try {
    sim::ContactSystem c({ball(1, 1)}, world, 1e-3, 9.81);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ground.friction");
  }
}

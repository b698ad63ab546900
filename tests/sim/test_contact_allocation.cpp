// A contact step allocates nothing: everything it needs is reserved when the system is
// built. Counted by counting_allocator.hpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "counting_allocator.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/contact.hpp"

using namespace flatflight;
using Eigen::Vector3d;

TEST(ContactAllocation, StepsAllocateNothing) {
  // Three vehicles: one lying on the ground, one falling onto it, one striking the second
  // side-on; hundreds of steps of impacts, resting contact, polishing and event logging.
  const model::Vehicle cf = model::preset("crazyflie");
  const sim::CollisionShape shape = sim::collision_shape(cf.params());
  sim::ContactWorld world;
  world.ground = true;
  sim::ContactSystem contacts(std::vector<sim::ContactBody>(3, sim::contact_body(cf, shape)), world,
                              5e-4, cf.gravity(), 2000);
  std::vector<model::State> s(3);
  s[0].position = Vector3d(0, 0, 0.0145 - 1e-5);
  s[1].position = Vector3d(0.01, 0, 0.0145 + 0.028);
  s[1].velocity = Vector3d(0, 0, -1.0);
  s[1].R_WB = math::exp_so3(Vector3d(0.1, 0.0, 0.4));
  s[2].position = Vector3d(-0.11, 0, 0.0145 + 0.03);
  s[2].velocity = Vector3d(2.0, 0, -0.5);
  const model::Integrator integrator(cf, 5e-4);
  const model::RotorSpeedCommand off{model::RotorVector::Zero(4)};
  for (model::State& x : s) x.rotor_speeds = off.speeds;
  long points = 0;
  const long allocations = flatflight::testing::allocations_during([&] {
    for (int k = 0; k < 2000; ++k) {
      for (model::State& x : s) x = integrator.step(x, off);
      contacts.step(5e-4 * (k + 1), s);
      points += static_cast<long>(contacts.points().size());
    }
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(points, 2000);                  // contact went on all the while
  EXPECT_GE(contacts.events().size(), 3u);  // with the ground and between vehicles
}

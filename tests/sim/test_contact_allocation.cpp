// A contact step allocates nothing: everything it needs is reserved when the system is
// built. Counted by replacing the global allocation functions for this test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/contact.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void* allocate(std::size_t size, std::size_t alignment) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  void* p = alignment > alignof(std::max_align_t)
                ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
                : std::malloc(size == 0 ? 1 : size);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) {
  return allocate(size, 0);
}
void* operator new[](std::size_t size) {
  return allocate(size, 0);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return allocate(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return allocate(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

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
  counting = true;
  for (int k = 0; k < 2000; ++k) {
    for (model::State& x : s) x = integrator.step(x, off);
    contacts.step(5e-4 * (k + 1), s);
    points += static_cast<long>(contacts.points().size());
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(points, 2000);                  // contact went on all the while
  EXPECT_GE(contacts.events().size(), 3u);  // with the ground and between vehicles
}

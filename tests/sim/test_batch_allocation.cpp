// No heap allocation in a batch step: this test binary replaces the global operator new
// with one that counts while a test asks it to; a batch is set up, then stepped (the regular
// kernels and every single-vehicle redo path, on one thread and on a pool) with counting on.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>

#include "batch_fixtures.hpp"
#include "flatflight/sim/batch.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::vector<double>* volatile g_sink = nullptr;
std::atomic<long> g_allocations{0};

void* counted_allocation(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_allocation(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const auto align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_allocation(n);
}
void* operator new[](std::size_t n) {
  return counted_allocation(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_allocation(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_allocation(n, a);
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

namespace flatflight::sim {
namespace {

long allocations_during(const std::function<void()>& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

BatchSimulator special_cases_batch(int threads) {
  std::mt19937_64 gen(5);
  std::vector<BatchVehicle> vehicles;
  for (int k = 0; k < 3; ++k) vehicles.push_back(testing::random_batch_vehicle(gen));
  vehicles.push_back({model::preset("hummingbird"), {}, {}});  // a lean block
  vehicles[1].gains.position *= 1e12;                          // beyond the mixer's reach
  vehicles[1].options.attitude_priority = false;
  std::vector<int> member(100);
  for (std::size_t i = 0; i < member.size(); ++i) member[i] = i < 48 ? 3 : static_cast<int>(i % 3);
  BatchOptions o;
  o.threads = threads;
  BatchSimulator b(vehicles, member, o);
  for (std::size_t i = 48; i < member.size(); ++i) {
    const model::Vehicle& v = vehicles[static_cast<std::size_t>(member[i])].vehicle;
    b.set_state(i, testing::random_state(gen, v, 20.0));
    b.set_reference(i, testing::random_reference(gen));
  }
  // Free fall, and a spin that needs the SVD projection.
  model::State s = model::hover_state(vehicles[0].vehicle);
  b.set_state(51, s);
  control::Reference falling = control::Reference::hover();
  falling.flat.acceleration.z() = -vehicles[0].vehicle.gravity();
  b.set_reference(51, falling);
  s.omega_B = Eigen::Vector3d(3000.0, -1000.0, 500.0);
  b.set_state(54, s);
  return b;
}

TEST(BatchAllocation, NoHeapAllocationInAStepOnOneThread) {
  BatchSimulator b = special_cases_batch(1);
  b.step();  // anything lazily set up happens before counting
  const long n = allocations_during([&] { b.step(50); });
  EXPECT_EQ(n, 0);
  // The counter counts: a step that allocates is seen.
  EXPECT_GT(allocations_during([&] {
              std::vector<double> v(3);
              g_sink = &v;
            }),
            0);
}

TEST(BatchAllocation, NoHeapAllocationInAStepOnAPool) {
  BatchSimulator b = special_cases_batch(2);
  b.step();
  EXPECT_EQ(allocations_during([&] {
              for (int k = 0; k < 50; ++k) b.step();
            }),
            0);
  EXPECT_EQ(allocations_during([&] {
              b.control(0, b.padded_size());
              b.physics(0, b.padded_size());
            }),
            0);
}

}  // namespace
}  // namespace flatflight::sim

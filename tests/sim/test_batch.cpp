// The batched simulator against the single-vehicle path (GeometricController + Vehicle::mix +
// Integrator), its independence of thread count, batch composition and instruction set,
// its array layout, and its refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "batch_fixtures.hpp"
#include "flatflight/error.hpp"
#include "flatflight/sim/batch.hpp"

namespace flatflight::sim {
namespace {

using testing::random_batch_vehicle;
using testing::random_reference;
using testing::random_state;

// |a - b| relative to max(1, |b|), over every component of the state.
double state_difference(const model::State& a, const model::State& b) {
  double d = 0.0;
  const auto cmp = [&](double x, double y) {
    d = std::max(d, std::abs(x - y) / std::max(1.0, std::abs(y)));
    if (std::isnan(x) != std::isnan(y)) d = INFINITY;
  };
  for (int i = 0; i < 3; ++i) {
    cmp(a.position[i], b.position[i]);
    cmp(a.velocity[i], b.velocity[i]);
    cmp(a.omega_B[i], b.omega_B[i]);
    for (int j = 0; j < 3; ++j) cmp(a.R_WB(i, j), b.R_WB(i, j));
  }
  for (Eigen::Index r = 0; r < b.rotor_speeds.size(); ++r)
    cmp(a.rotor_speeds[r], b.rotor_speeds[r]);
  return d;
}

double relative_difference(const model::RotorVector& a, const model::RotorVector& b) {
  double d = 0.0;
  for (Eigen::Index r = 0; r < b.size(); ++r) {
    d = std::max(d, std::abs(a[r] - b[r]) / std::max(1.0, std::abs(b[r])));
  }
  return d;
}

struct Case {
  std::vector<BatchVehicle> vehicles;
  std::vector<model::State> states;
  std::vector<control::Reference> references;
};

// K members, each its own random vehicle, controller, state and reference; some made to hit
// the cases the vector loop hands to the single-vehicle code.
Case random_case(int members, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  Case c;
  for (int i = 0; i < members; ++i) {
    c.vehicles.push_back(random_batch_vehicle(gen));
    const model::Vehicle& v = c.vehicles.back().vehicle;
    c.states.push_back(random_state(gen, v, 25.0));
    c.references.push_back(i % 4 == 3 ? control::Reference::hover(c.states.back().position)
                                      : random_reference(gen));
  }
  // Free fall: at the reference with r''_T = -g e3 the commanded force is zero.
  c.references[1] = control::Reference::hover(c.states[1].position);
  c.references[1].flat.acceleration.z() = -c.vehicles[1].vehicle.gravity();
  c.states[1].velocity.setZero();
  // A horizontal force along the heading: b3_des parallel to c.
  c.references[2] = control::Reference::hover(c.states[2].position);
  c.references[2].flat.acceleration = Eigen::Vector3d(4.0, 0.0, -c.vehicles[2].vehicle.gravity());
  c.states[2].velocity.setZero();
  // A request far beyond the mixer's reach.
  c.vehicles[5].gains.position *= 1e12;
  c.vehicles[5].options.attitude_priority = false;
  // |w| h of order 1: the integrator's SVD projection.
  c.states[6].omega_B = Eigen::Vector3d(2500.0, -1500.0, 900.0);
  return c;
}

BatchSimulator make_batch(const Case& c, const BatchOptions& o) {
  std::vector<int> index(c.vehicles.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<int>(i);
  BatchSimulator b(c.vehicles, index, o);
  for (std::size_t i = 0; i < c.states.size(); ++i) {
    b.set_state(i, c.states[i]);
    b.set_reference(i, c.references[i]);
  }
  return b;
}

TEST(Batch, AgreesWithTheSingleVehiclePathStepByStep) {
  const Case c = random_case(37, 3);
  BatchOptions o;
  o.substeps = 4;
  BatchSimulator batch = make_batch(c, o);
  std::vector<control::GeometricController> controllers;
  std::vector<model::Integrator> integrators;
  for (const BatchVehicle& b : c.vehicles) {
    controllers.emplace_back(b.vehicle, b.gains, b.options);
    integrators.emplace_back(b.vehicle, o.physics_dt);
  }
  double worst_command = 0.0, worst_state = 0.0;
  const std::size_t n = c.vehicles.size();
  for (int k = 0; k < 150; ++k) {
    // Each member's single-vehicle step starts from the batch's state, so that the
    // comparison is per step (a tumbling closed loop amplifies rounding over many steps).
    std::vector<model::State> single(n);
    std::vector<model::RotorSpeedCommand> command(n);
    for (std::size_t i = 0; i < n; ++i) {
      single[i] = batch.state(i);
      command[i].speeds = model::rotor_speed_setpoints(
          c.vehicles[i].vehicle, controllers[i].compute(single[i], c.references[i]));
    }
    batch.control(0, batch.padded_size());
    for (std::size_t i = 0; i < n; ++i) {
      const double d = relative_difference(batch.rotor_command(i), command[i].speeds);
      worst_command = std::max(worst_command, d);
      ASSERT_LE(d, 1e-12) << "member " << i << " control step " << k;
    }
    for (int s = 0; s < o.substeps; ++s) {
      batch.physics(0, batch.padded_size());
      for (std::size_t i = 0; i < n; ++i) {
        single[i] = integrators[i].step(single[i], command[i]);
        const double d = state_difference(batch.state(i), single[i]);
        worst_state = std::max(worst_state, d);
        ASSERT_LE(d, 1e-12) << "member " << i << " control step " << k << " substep " << s;
        batch.set_state(i, single[i]);  // the next substep starts from the same state too
      }
    }
  }
  RecordProperty("worst_command_difference", (std::ostringstream() << worst_command).str());
  RecordProperty("worst_state_difference", (std::ostringstream() << worst_state).str());
}

// The cases the vector loop hands over were met (else the test above proves less).
TEST(Batch, TheTestCaseReachesEverySpecialCase) {
  const Case c = random_case(37, 3);
  const control::GeometricController free_fall(c.vehicles[1].vehicle, c.vehicles[1].gains,
                                               c.vehicles[1].options);
  EXPECT_TRUE(free_fall.evaluate(c.states[1], c.references[1]).free_fall);
  const control::GeometricController heading(c.vehicles[2].vehicle, c.vehicles[2].gains,
                                             c.vehicles[2].options);
  EXPECT_TRUE(heading.evaluate(c.states[2], c.references[2]).heading_singular);
  const control::GeometricController far(c.vehicles[5].vehicle, c.vehicles[5].gains,
                                         c.vehicles[5].options);
  const model::Command cmd = far.compute(c.states[5], c.references[5]);
  EXPECT_GT(std::abs(cmd.thrust), 1e9);
  const model::Integrator integrator(c.vehicles[6].vehicle, 5e-4);
  const model::State after = integrator.step(c.states[6], {c.states[6].rotor_speeds});
  // Newton-Schulz from this far out would leave R visibly off SO(3); the SVD does not.
  EXPECT_LT((after.R_WB.transpose() * after.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

// A closed loop flown for 2 s both ways, without resynchronising: recoveries from any
// attitude stay within 1e-9 of the single-vehicle path. On x86-64, where neither path fuses
// multiply-adds, the two give the same bits (worst_difference 0); the margin is for
// targets whose baseline contracts the single-vehicle code into FMAs.
TEST(Batch, ClosedLoopRecoveriesMatchTheSingleVehiclePath) {
  std::mt19937_64 gen(17);
  const model::Vehicle v = model::preset("hummingbird");
  const BatchVehicle b{v, {}, {}};
  constexpr int kMembers = 24;
  BatchSimulator batch(b, kMembers);
  std::vector<model::State> single(kMembers);
  for (int i = 0; i < kMembers; ++i) {
    single[static_cast<std::size_t>(i)] = model::hover_state(v);
    single[static_cast<std::size_t>(i)].R_WB = math::random_rotation(gen);
    single[static_cast<std::size_t>(i)].omega_B = 6.0 * math::random_rotation(gen).col(0);
    batch.set_state(static_cast<std::size_t>(i), single[static_cast<std::size_t>(i)]);
  }
  const control::GeometricController ctl(v);
  const model::Integrator integrator(v, 5e-4);
  for (int k = 0; k < 1000; ++k) {
    for (auto& s : single) {
      const model::RotorSpeedCommand cmd{
          model::rotor_speed_setpoints(v, ctl.compute(s, control::Reference::hover()))};
      for (int j = 0; j < 4; ++j) s = integrator.step(s, cmd);
    }
    batch.step();
  }
  double worst = 0.0;
  for (int i = 0; i < kMembers; ++i) {
    const double d = state_difference(batch.state(static_cast<std::size_t>(i)),
                                      single[static_cast<std::size_t>(i)]);
    worst = std::max(worst, d);
    EXPECT_LE(d, 1e-9) << "member " << i;
  }
  RecordProperty("worst_difference", (std::ostringstream() << worst).str());
}

void expect_same_bits(const BatchSimulator& a, std::size_t ia, const BatchSimulator& b,
                      std::size_t ib) {
  const model::State sa = a.state(ia), sb = b.state(ib);
  EXPECT_EQ(sa.position, sb.position);
  EXPECT_EQ(sa.velocity, sb.velocity);
  EXPECT_EQ(sa.R_WB, sb.R_WB);
  EXPECT_EQ(sa.omega_B, sb.omega_B);
  EXPECT_EQ(sa.rotor_speeds, sb.rotor_speeds);
}

TEST(Batch, ResultsDoNotDependOnThreadsBatchSizeOrPosition) {
  const Case c = random_case(70, 9);
  BatchOptions one;
  one.threads = 1;
  BatchOptions three = one;
  three.threads = 3;
  BatchSimulator a = make_batch(c, one);
  BatchSimulator b = make_batch(c, three);
  // Member 40 of the first batch alone in a batch of its own, at index 0.
  Case alone;
  alone.vehicles = {c.vehicles[40]};
  alone.states = {c.states[40]};
  alone.references = {c.references[40]};
  BatchSimulator d = make_batch(alone, one);
  a.step(60);
  b.step(60);
  d.step(60);
  for (std::size_t i = 0; i < c.vehicles.size(); ++i) expect_same_bits(a, i, b, i);
  expect_same_bits(a, 40, d, 0);
}

TEST(Batch, EveryKernelGivesTheSameBits) {
  const Case c = random_case(33, 21);
  std::vector<SimdLevel> levels = {SimdLevel::kPortable};
  if (detected_simd_level() == SimdLevel::kAvx2 || detected_simd_level() == SimdLevel::kAvx512) {
    levels.push_back(SimdLevel::kAvx2);
  }
  if (detected_simd_level() == SimdLevel::kAvx512) levels.push_back(SimdLevel::kAvx512);
  RecordProperty("kernels", std::to_string(levels.size()));
  std::vector<BatchSimulator> runs;
  for (const SimdLevel level : levels) {
    BatchOptions o;
    o.simd = level;
    runs.push_back(make_batch(c, o));
    EXPECT_EQ(runs.back().simd_level(), level);
    runs.back().step(100);
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    for (std::size_t i = 0; i < c.vehicles.size(); ++i) expect_same_bits(runs[0], i, runs[k], i);
  }
}

TEST(Batch, ArraysNeverStartAMultipleOf4KiBApartWithin64Arrays) {
  for (const std::size_t members : {1u, 16u, 100u, 512u, 1024u, 4096u}) {
    BatchSimulator b(BatchVehicle{model::preset("crazyflie"), {}, {}}, members);
    const auto offsets = b.array_offsets();
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      EXPECT_EQ(offsets[i] % 64, 0);
      for (std::size_t j = i + 1; j < offsets.size() && j < i + 64; ++j) {
        EXPECT_NE((offsets[j] - offsets[i]) % 4096, 0)
            << members << " members, arrays " << i << " and " << j;
      }
    }
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.position(0)) % 64, 0u);
    BatchOptions unstaggered;
    unstaggered.stagger_arrays = false;
    BatchSimulator u(BatchVehicle{model::preset("crazyflie"), {}, {}}, members, unstaggered);
    EXPECT_EQ(u.array_offsets()[1] % 4096, 0);
  }
}

TEST(Batch, PaddingMembersAreNotExposedAndRangesAreChecked) {
  BatchSimulator b(BatchVehicle{model::preset("crazyflie"), {}, {}}, 5);
  EXPECT_EQ(b.size(), 5u);
  EXPECT_EQ(b.padded_size(), BatchSimulator::kBlock);
  EXPECT_THROW(b.state(5), InputError);
  EXPECT_THROW(b.step_range(0, 8), InputError);
  EXPECT_THROW(b.control(16, 48), InputError);
  EXPECT_NO_THROW(b.step_range(0, 16));
}

TEST(Batch, RefusesWhatItCannotFly) {
  model::VehicleParams hexa = model::preset_params("crazyflie");
  const model::Rotor extra = hexa.rotors[0];
  hexa.rotors.push_back(extra);
  hexa.rotors.back().position_B = Eigen::Vector3d(0.0, 0.05, 0.0);
  hexa.rotors.push_back(extra);
  hexa.rotors.back().position_B = Eigen::Vector3d(0.0, -0.05, 0.0);
  hexa.rotors.back().spin = -1;
  try {
    BatchSimulator b(BatchVehicle{model::Vehicle(hexa), {}, {}}, 4);
    FAIL() << "a six-rotor vehicle was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vehicles[0]");
  }
  BatchVehicle rodrigues{model::preset("crazyflie"), {}, {}};
  rodrigues.options.error_form = control::AttitudeErrorForm::kRodrigues;
  EXPECT_THROW(BatchSimulator(rodrigues, 4), InputError);
  const BatchVehicle ok{model::preset("crazyflie"), {}, {}};
  EXPECT_THROW(BatchSimulator(std::vector<BatchVehicle>{ok}, std::vector<int>{0, 1}), InputError);
  BatchOptions bad;
  bad.substeps = 0;
  EXPECT_THROW(BatchSimulator(ok, 4, bad), InputError);
  bad = {};
  bad.physics_dt = -1.0;
  EXPECT_THROW(BatchSimulator(ok, 4, bad), InputError);
  BatchSimulator b(ok, 4);
  model::State s = model::hover_state(ok.vehicle);
  s.rotor_speeds.resize(3);
  EXPECT_THROW(b.set_state(0, s), InputError);
}

}  // namespace
}  // namespace flatflight::sim

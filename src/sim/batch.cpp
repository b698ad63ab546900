#include "flatflight/sim/batch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "batch_kernel.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::sim {

namespace {

using detail::kRotors;
using Eigen::Matrix3d;
using Eigen::Vector3d;

detail::Isa to_isa(SimdLevel level) {
  switch (level) {
    case SimdLevel::kAvx512:
      return detail::Isa::kAvx512;
    case SimdLevel::kAvx2:
      return detail::Isa::kAvx2;
    case SimdLevel::kPortable:
      return detail::Isa::kPortable;
    case SimdLevel::kAuto:
      break;
  }
  return detail::detect_isa();
}

SimdLevel to_level(detail::Isa isa) {
  switch (isa) {
    case detail::Isa::kAvx512:
      return SimdLevel::kAvx512;
    case detail::Isa::kAvx2:
      return SimdLevel::kAvx2;
    case detail::Isa::kPortable:
      break;
  }
  return SimdLevel::kPortable;
}

void validate_vehicle(const BatchVehicle& b, int k) {
  const std::string field = "vehicles[" + std::to_string(k) + "]";
  if (b.vehicle.rotor_count() != kRotors) {
    throw InputError(field, "the batch flies four-rotor vehicles; '" + b.vehicle.name() + "' has " +
                                std::to_string(b.vehicle.rotor_count()));
  }
  if (b.options.error_form != control::AttitudeErrorForm::kVee) {
    throw InputError(field + ".options.error_form", "the batch uses the vee form only");
  }
  for (int r = 0; r < kRotors; ++r) {
    // control::ThrustRange skips rotors that pure thrust does not move; the batch has no
    // such rotor to skip.
    if (!(b.vehicle.allocation_inverse()(r, 0) > 0.0)) {
      throw InputError(field, "rotor " + std::to_string(r) + " carries no collective thrust");
    }
  }
  const auto check_gains = [&](const Vector3d& g, const char* name) {
    for (int i = 0; i < 3; ++i) require_finite(g[i], field + ".gains." + name);
  };
  check_gains(b.gains.position, "position");
  check_gains(b.gains.velocity, "velocity");
  check_gains(b.gains.attitude, "attitude");
  check_gains(b.gains.rate, "rate");
  require_finite(b.options.min_thrust_ratio, field + ".options.min_thrust_ratio");
}

// A minimal pool: thread t of `count` runs job(t); the caller is thread 0. Waiting and
// waking use a mutex and condition variables only, so a step allocates nothing.
class Pool {
 public:
  explicit Pool(int threads) {
    workers_.reserve(static_cast<std::size_t>(std::max(0, threads - 1)));
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& w : workers_) w.join();
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  void run(void (*job)(void*, int), void* context) {
    if (workers_.empty()) {
      job(context, 0);
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      job_ = job;
      context_ = context;
      pending_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    start_.notify_all();
    job(context, 0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
  }

 private:
  void loop(int t) {
    long seen = 0;
    for (;;) {
      void (*job)(void*, int) = nullptr;
      void* context = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        job = job_;
        context = context_;
      }
      job(context, t);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        --pending_;
      }
      done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  void (*job_)(void*, int) = nullptr;
  void* context_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace

SimdLevel detected_simd_level() {
  return to_level(detail::detect_isa());
}

const char* simd_level_name(SimdLevel level) {
  return level == SimdLevel::kAuto ? "auto" : detail::isa_name(to_isa(level));
}

struct BatchSimulator::Impl {
  BatchOptions options;
  detail::Isa isa = detail::Isa::kPortable;
  std::vector<BatchVehicle> vehicles;
  std::vector<control::GeometricController> controllers;
  std::vector<int> member_vehicle;         // padded_size(); padding members fly vehicle 0
  std::vector<double> yaw;                 // the references' yaw, for the single-vehicle redo
  std::vector<std::uint8_t> lean_vehicle;  // diagonal J (and J^-1), no drag
  std::vector<std::uint8_t> lean_blocks;   // every member of the block flies a lean vehicle
  std::size_t size = 0, padded = 0, stride = 0;
  std::vector<double> storage;
  std::array<double*, detail::kFieldCount> lanes{};
  std::unique_ptr<Pool> pool;
  long step_count = 0;  // for the pool's job

  double* at(int field) const { return lanes[static_cast<std::size_t>(field)]; }

  void allocate() {
    padded = std::max<std::size_t>(1, (size + kBlock - 1) / kBlock) * kBlock;
    // In cache lines of 64 B: an odd number of lines between consecutive arrays puts array
    // j at 64 j mod 4096 bytes from array 0; without staggering, whole 4 KiB pages.
    std::size_t lines = padded * sizeof(double) / 64;
    if (options.stagger_arrays) {
      if (lines % 2 == 0) ++lines;
    } else {
      lines = (lines + 63) / 64 * 64;
    }
    stride = lines * 64 / sizeof(double);
    storage.assign(stride * detail::kFieldCount + 8, 0.0);
    // The first array on a 64 B boundary.
    const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
    const std::size_t shift = ((64 - address % 64) % 64) / sizeof(double);
    for (int f = 0; f < detail::kFieldCount; ++f) {
      lanes[static_cast<std::size_t>(f)] =
          storage.data() + shift + stride * static_cast<std::size_t>(f);
    }
  }

  static bool is_lean(const model::Vehicle& v) {
    const auto diagonal = [](const Matrix3d& m) {
      return m(0, 1) == 0.0 && m(0, 2) == 0.0 && m(1, 0) == 0.0 && m(1, 2) == 0.0 &&
             m(2, 0) == 0.0 && m(2, 1) == 0.0;
    };
    return diagonal(v.inertia()) && diagonal(v.inertia_inverse()) &&
           v.params().linear_drag.isZero(0.0) && v.params().quadratic_drag.isZero(0.0);
  }

  void update_lean_block(std::size_t block) {
    bool lean = true;
    for (std::size_t i = block * kBlock; i < (block + 1) * kBlock; ++i) {
      lean = lean && lean_vehicle[static_cast<std::size_t>(member_vehicle[i])] != 0;
    }
    lean_blocks[block] = lean ? 1 : 0;
  }

  void load_vehicle(std::size_t i, int k) {
    const BatchVehicle& b = vehicles[static_cast<std::size_t>(k)];
    const model::Vehicle& v = b.vehicle;
    member_vehicle[i] = k;
    const auto put = [&](int field, double value) { at(field)[i] = value; };
    put(detail::kMass, v.mass());
    put(detail::kGravity, v.gravity());
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        put(detail::kInertia + 3 * r + c, v.inertia()(r, c));
        put(detail::kInertiaInverse + 3 * r + c, v.inertia_inverse()(r, c));
      }
      put(detail::kLinearDrag + r, v.params().linear_drag[r]);
      put(detail::kQuadraticDrag + r, v.params().quadratic_drag[r]);
      put(detail::kGainPosition + r, b.gains.position[r]);
      put(detail::kGainVelocity + r, b.gains.velocity[r]);
      put(detail::kGainAttitude + r, b.gains.attitude[r]);
      put(detail::kGainRate + r, b.gains.rate[r]);
    }
    const double h = options.physics_dt;
    for (int r = 0; r < kRotors; ++r) {
      const model::Rotor& rotor = v.rotor(r);
      for (int row = 1; row < 4; ++row) {
        put(detail::kAllocation + kRotors * (row - 1) + r, v.allocation()(row, r));
      }
      put(detail::kThrustCoefficient + r, rotor.thrust_coefficient);
      // As model::Integrator: without lag the set-point acts at once.
      const double tau = rotor.motor_time_constant;
      put(detail::kDecayStart + r, tau > 0.0 ? 1.0 : 0.0);
      put(detail::kDecayHalf + r, tau > 0.0 ? std::exp(-0.5 * h / tau) : 0.0);
      put(detail::kDecayFull + r, tau > 0.0 ? std::exp(-h / tau) : 0.0);
      for (int c = 0; c < 4; ++c) {
        put(detail::kAllocationInverse + 4 * r + c, v.allocation_inverse()(r, c));
      }
      put(detail::kForceMin + r, v.force_min()[r]);
      put(detail::kForceMax + r, v.force_max()[r]);
      put(detail::kInversePerNewton + r, 1.0 / v.allocation_inverse()(r, 0));
    }
    put(detail::kInertiaScaled,
        b.gains.scaling == control::AttitudeGainScaling::kInertiaScaled ? 1.0 : 0.0);
    put(detail::kFeedForward, b.options.feed_forward ? 1.0 : 0.0);
    put(detail::kAttitudePriority, b.options.attitude_priority ? 1.0 : 0.0);
    put(detail::kMinThrust, b.options.min_thrust_ratio * v.mass() * v.gravity());
    // As GeometricController::evaluate scales the thrust tolerance to its force.
    put(detail::kThrustTolerance, b.options.singularity.thrust * v.mass());
    put(detail::kHeadingTolerance, b.options.singularity.heading);
    // Vehicle::mix's bound on requests, and its pure-thrust range (step 1).
    put(detail::kMixerReach, 1e6 * (1.0 + v.force_max().sum()) *
                                 (1.0 + v.allocation().bottomRows<3>().cwiseAbs().maxCoeff()));
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (int r = 0; r < kRotors; ++r) {
      const double per_newton = v.allocation_inverse()(r, 0);
      lo = std::max(lo, v.force_min()[r] / per_newton);
      hi = std::min(hi, v.force_max()[r] / per_newton);
    }
    put(detail::kThrustLow, lo);
    put(detail::kThrustHigh, std::max(lo, hi));
  }

  void write_state(std::size_t i, const model::State& s) {
    for (int r = 0; r < 3; ++r) {
      at(detail::kPosition + r)[i] = s.position[r];
      at(detail::kVelocity + r)[i] = s.velocity[r];
      at(detail::kOmega + r)[i] = s.omega_B[r];
      for (int c = 0; c < 3; ++c) at(detail::kAttitude + 3 * r + c)[i] = s.R_WB(r, c);
    }
    for (int r = 0; r < kRotors; ++r) at(detail::kRotorSpeed + r)[i] = s.rotor_speeds[r];
  }

  model::State read_state(std::size_t i) const {
    model::State s;
    for (int r = 0; r < 3; ++r) {
      s.position[r] = at(detail::kPosition + r)[i];
      s.velocity[r] = at(detail::kVelocity + r)[i];
      s.omega_B[r] = at(detail::kOmega + r)[i];
      for (int c = 0; c < 3; ++c) s.R_WB(r, c) = at(detail::kAttitude + 3 * r + c)[i];
    }
    s.rotor_speeds.resize(kRotors);
    for (int r = 0; r < kRotors; ++r) s.rotor_speeds[r] = at(detail::kRotorSpeed + r)[i];
    return s;
  }

  void write_reference(std::size_t i, const control::Reference& ref) {
    const BatchVehicle& b = vehicles[static_cast<std::size_t>(member_vehicle[i])];
    const flatness::FlatOutput& f = ref.flat;
    // The feed-forward rates GeometricController::evaluate takes: none with feed-forward off,
    // else the reference's own, else (the reference moving) those of its flat outputs.
    Vector3d omega = Vector3d::Zero(), omega_dot = Vector3d::Zero();
    if (b.options.feed_forward &&
        (ref.has_body_rates || !f.jerk.isZero(0.0) || !f.snap.isZero(0.0) || f.yaw_rate != 0.0 ||
         f.yaw_acceleration != 0.0)) {
      const control::FeedForwardRates ff =
          control::feed_forward_rates(ref, b.vehicle.gravity(), b.options.singularity);
      omega = ff.omega;
      omega_dot = ff.omega_dot;
    }
    const flatness::Heading heading(f.yaw);
    for (int r = 0; r < 3; ++r) {
      at(detail::kRefPosition + r)[i] = f.position[r];
      at(detail::kRefVelocity + r)[i] = f.velocity[r];
      at(detail::kRefAcceleration + r)[i] = f.acceleration[r];
      at(detail::kRefOmega + r)[i] = omega[r];
      at(detail::kRefOmegaDot + r)[i] = omega_dot[r];
    }
    at(detail::kRefCosYaw)[i] = heading.cos_yaw;
    at(detail::kRefSinYaw)[i] = heading.sin_yaw;
    yaw[i] = f.yaw;
  }

  // The reference as write_reference stored it, its feed-forward rates explicit: what the
  // single-vehicle controller needs to give the same command.
  control::Reference read_reference(std::size_t i) const {
    control::Reference ref;
    for (int r = 0; r < 3; ++r) {
      ref.flat.position[r] = at(detail::kRefPosition + r)[i];
      ref.flat.velocity[r] = at(detail::kRefVelocity + r)[i];
      ref.flat.acceleration[r] = at(detail::kRefAcceleration + r)[i];
      ref.omega_des[r] = at(detail::kRefOmega + r)[i];
      ref.omega_dot_des[r] = at(detail::kRefOmegaDot + r)[i];
    }
    ref.flat.yaw = yaw[i];
    ref.has_body_rates = true;
    return ref;
  }

  void control(std::size_t begin, std::size_t end) {
    if (!detail::control_kernel(isa, lanes.data(), lean_blocks.data(), begin, end)) return;
    const double* flag = at(detail::kControlFlag);
    for (std::size_t i = begin; i < end; ++i) {
      if (flag[i] == 0.0) continue;
      const auto k = static_cast<std::size_t>(member_vehicle[i]);
      const model::Command command = controllers[k].compute(read_state(i), read_reference(i));
      const model::RotorVector w = model::rotor_speed_setpoints(vehicles[k].vehicle, command);
      for (int r = 0; r < kRotors; ++r) at(detail::kRotorCommand + r)[i] = w[r];
    }
  }

  void physics(std::size_t begin, std::size_t end) {
    if (!detail::physics_kernel(isa, lanes.data(), lean_blocks.data(), begin, end,
                                options.physics_dt)) {
      return;
    }
    const double* flag = at(detail::kPhysicsFlag);
    for (std::size_t i = begin; i < end; ++i) {
      if (flag[i] == 0.0) continue;
      // The drift was too large for Newton-Schulz: the exact projection, as the integrator.
      Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = at(detail::kAttitude + 3 * r + c)[i];
      R = math::project_to_so3(R);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) at(detail::kAttitude + 3 * r + c)[i] = R(r, c);
    }
  }

  void step_range(std::size_t begin, std::size_t end, long count) {
    // Blocks small enough that their arrays stay in the core's caches over all `count`
    // steps; members are independent, so the order of blocks and steps does not matter.
    constexpr std::size_t kCacheBlock = 256;
    for (std::size_t b = begin; b < end; b += kCacheBlock) {
      const std::size_t e = std::min(end, b + kCacheBlock);
      for (long n = 0; n < count; ++n) {
        control(b, e);
        for (int s = 0; s < options.substeps; ++s) physics(b, e);
      }
    }
  }

  static void run_chunk(void* self, int t) {
    auto* impl = static_cast<Impl*>(self);
    const std::size_t blocks = impl->padded / kBlock;
    const auto threads = static_cast<std::size_t>(impl->pool->size());
    const std::size_t tt = static_cast<std::size_t>(t);
    const std::size_t b0 = blocks * tt / threads, b1 = blocks * (tt + 1) / threads;
    if (b1 > b0) impl->step_range(b0 * kBlock, b1 * kBlock, impl->step_count);
  }
};

BatchSimulator::BatchSimulator(std::vector<BatchVehicle> vehicles,
                               const std::vector<int>& member_vehicle, const BatchOptions& o)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!(o.physics_dt > 0.0) || !std::isfinite(o.physics_dt)) {
    throw InputError("physics_dt", "must be positive and finite");
  }
  if (o.substeps < 1) throw InputError("substeps", "must be at least 1");
  if (o.threads < 0) throw InputError("threads", "must be >= 0 (0: all cores)");
  if (vehicles.empty()) throw InputError("vehicles", "at least one vehicle is needed");
  if (member_vehicle.empty()) throw InputError("members", "at least one member is needed");
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    validate_vehicle(vehicles[k], static_cast<int>(k));
  }
  for (std::size_t i = 0; i < member_vehicle.size(); ++i) {
    const int k = member_vehicle[i];
    if (k < 0 || static_cast<std::size_t>(k) >= vehicles.size()) {
      throw InputError("members[" + std::to_string(i) + "]",
                       "vehicle index " + std::to_string(k) + " is not in [0, " +
                           std::to_string(vehicles.size()) + ")");
    }
  }
  m.options = o;
  m.isa = to_isa(o.simd);
  if (o.simd != SimdLevel::kAuto &&
      static_cast<int>(m.isa) > static_cast<int>(detail::detect_isa())) {
    throw InputError("simd", std::string("this processor does not run the ") +
                                 detail::isa_name(m.isa) + " kernel");
  }
  m.vehicles = std::move(vehicles);
  m.controllers.reserve(m.vehicles.size());
  for (const BatchVehicle& b : m.vehicles)
    m.controllers.emplace_back(b.vehicle, b.gains, b.options);
  m.size = member_vehicle.size();
  m.allocate();
  m.member_vehicle.assign(m.padded, 0);
  m.yaw.assign(m.padded, 0.0);
  for (const BatchVehicle& b : m.vehicles)
    m.lean_vehicle.push_back(Impl::is_lean(b.vehicle) ? 1 : 0);
  m.lean_blocks.assign(m.padded / kBlock, 0);
  const control::Reference hover = control::Reference::hover();
  for (std::size_t i = 0; i < m.padded; ++i) {
    const int k = i < m.size ? member_vehicle[i] : 0;
    m.load_vehicle(i, k);
    m.write_state(i, model::hover_state(m.vehicles[static_cast<std::size_t>(k)].vehicle));
    m.write_reference(i, hover);
    for (int r = 0; r < kRotors; ++r) {
      m.at(detail::kRotorCommand + r)[i] = m.at(detail::kRotorSpeed + r)[i];
    }
  }
  for (std::size_t b = 0; b < m.lean_blocks.size(); ++b) m.update_lean_block(b);
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, static_cast<int>(m.padded / kBlock));
  m.pool = std::make_unique<Pool>(threads);
}

BatchSimulator::BatchSimulator(BatchVehicle vehicle, std::size_t members, const BatchOptions& o)
    : BatchSimulator(std::vector<BatchVehicle>{std::move(vehicle)}, std::vector<int>(members, 0),
                     o) {}

BatchSimulator::~BatchSimulator() = default;
BatchSimulator::BatchSimulator(BatchSimulator&&) noexcept = default;
BatchSimulator& BatchSimulator::operator=(BatchSimulator&&) noexcept = default;

std::size_t BatchSimulator::size() const {
  return impl_->size;
}
std::size_t BatchSimulator::padded_size() const {
  return impl_->padded;
}
const BatchOptions& BatchSimulator::options() const {
  return impl_->options;
}
SimdLevel BatchSimulator::simd_level() const {
  return to_level(impl_->isa);
}
const BatchVehicle& BatchSimulator::vehicle(int k) const {
  return impl_->vehicles.at(static_cast<std::size_t>(k));
}
int BatchSimulator::vehicle_count() const {
  return static_cast<int>(impl_->vehicles.size());
}
int BatchSimulator::vehicle_of(std::size_t member) const {
  return impl_->member_vehicle.at(member);
}

namespace {
void check_member(std::size_t member, std::size_t size) {
  if (member >= size) {
    throw InputError(
        "member", std::to_string(member) + " is not below the batch size " + std::to_string(size));
  }
}
}  // namespace

void BatchSimulator::set_vehicle(std::size_t member, int k) {
  check_member(member, impl_->size);
  if (k < 0 || k >= vehicle_count()) {
    throw InputError("vehicle", "index " + std::to_string(k) + " is not in [0, " +
                                    std::to_string(vehicle_count()) + ")");
  }
  impl_->load_vehicle(member, k);
  impl_->update_lean_block(member / kBlock);
}

void BatchSimulator::set_state(std::size_t member, const model::State& state) {
  check_member(member, impl_->size);
  if (state.rotor_speeds.size() != kRotors) {
    throw InputError("state.rotor_speeds",
                     "needs 4 entries, got " + std::to_string(state.rotor_speeds.size()));
  }
  impl_->write_state(member, state);
}

model::State BatchSimulator::state(std::size_t member) const {
  check_member(member, impl_->size);
  return impl_->read_state(member);
}

void BatchSimulator::set_reference(std::size_t member, const control::Reference& reference) {
  check_member(member, impl_->size);
  impl_->write_reference(member, reference);
}

void BatchSimulator::set_reference(const control::Reference& reference) {
  for (std::size_t i = 0; i < impl_->size; ++i) impl_->write_reference(i, reference);
}

model::RotorVector BatchSimulator::rotor_command(std::size_t member) const {
  check_member(member, impl_->size);
  model::RotorVector w(kRotors);
  for (int r = 0; r < kRotors; ++r) w[r] = impl_->at(detail::kRotorCommand + r)[member];
  return w;
}

namespace {
void check_range(std::size_t begin, std::size_t end, std::size_t padded) {
  if (begin % BatchSimulator::kBlock != 0 || end % BatchSimulator::kBlock != 0 || begin > end ||
      end > padded) {
    throw InputError("range", "[" + std::to_string(begin) + ", " + std::to_string(end) +
                                  ") must be within [0, " + std::to_string(padded) +
                                  ") on multiples of " + std::to_string(BatchSimulator::kBlock));
  }
}
}  // namespace

void BatchSimulator::step(long count) {
  if (count <= 0) return;
  impl_->step_count = count;
  impl_->pool->run(&Impl::run_chunk, impl_.get());
}

void BatchSimulator::step_range(std::size_t begin, std::size_t end, long count) {
  check_range(begin, end, impl_->padded);
  impl_->step_range(begin, end, count);
}

void BatchSimulator::control(std::size_t begin, std::size_t end) {
  check_range(begin, end, impl_->padded);
  impl_->control(begin, end);
}

void BatchSimulator::physics(std::size_t begin, std::size_t end) {
  check_range(begin, end, impl_->padded);
  impl_->physics(begin, end);
}

const double* BatchSimulator::position_error() const {
  return impl_->at(detail::kCheckPositionError);
}
const double* BatchSimulator::speed() const {
  return impl_->at(detail::kCheckSpeed);
}
const double* BatchSimulator::body_rate() const {
  return impl_->at(detail::kCheckBodyRate);
}
const double* BatchSimulator::finite() const {
  return impl_->at(detail::kCheckFinite);
}
const double* BatchSimulator::position(int axis) const {
  return impl_->at(detail::kPosition + axis);
}
const double* BatchSimulator::velocity(int axis) const {
  return impl_->at(detail::kVelocity + axis);
}
const double* BatchSimulator::omega(int axis) const {
  return impl_->at(detail::kOmega + axis);
}
const double* BatchSimulator::attitude(int row, int col) const {
  return impl_->at(detail::kAttitude + 3 * row + col);
}

std::vector<std::ptrdiff_t> BatchSimulator::array_offsets() const {
  std::vector<std::ptrdiff_t> out;
  for (double* p : impl_->lanes) {
    out.push_back(reinterpret_cast<const char*>(p) -
                  reinterpret_cast<const char*>(impl_->lanes[0]));
  }
  return out;
}

}  // namespace flatflight::sim

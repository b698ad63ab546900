#pragma once
// Many vehicles flown at once: the geometric controller, the saturating mixer, the motor lag
// and the RK4 physics of the single-vehicle path (control::GeometricController,
// model::Vehicle::mix, model::Integrator), stepped for a whole batch in structure-of-arrays
// form, one contiguous array per component, so that the compiler vectorises the loop over
// the members (docs/performance.md).
//
// Members may differ in vehicle parameters, gains and controller options; each member flies
// one of the batch's BatchVehicles. Every member starts from its own state and tracks its own
// reference; a control step evaluates the controller and the mixer once and holds the
// rotor-speed set-points over `substeps` physics steps of `physics_dt` (a zero-order hold,
// as sim::simulate and the Monte Carlo study do).
//
// Results agree with the single-vehicle path step for step (to rounding, tested to 1e-12),
// and a member's results depend on its own vehicle, state and reference only: not on the
// batch's size, its other members, the thread count or the instruction set the kernel was
// dispatched to (the kernels are bit-identical across them). The rare cases the vector loop
// does not handle (free fall, a singular heading, a mixer request that is not finite, an
// attitude drift that needs the exact SVD projection) are redone with the single-vehicle
// code for the members concerned.
//
// No heap allocation in a step: the arrays, the per-vehicle controllers and the worker
// threads are set up by the constructor.
#include <cstddef>
#include <memory>
#include <vector>

#include "flatflight/control/geometric.hpp"
#include "flatflight/control/reference.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/sim/simulator.hpp"

namespace flatflight::sim {

// A vehicle with its geometric controller, as a batch flies it. Four-rotor vehicles, the vee
// attitude error (GeometricOptions::error_form kVee).
struct BatchVehicle {
  model::Vehicle vehicle;
  control::GeometricGains gains = {};
  control::GeometricOptions options = {};
};

// Which compiled kernel runs the batch. kAuto: the widest this processor supports.
enum class SimdLevel { kAuto, kPortable, kAvx2, kAvx512 };
// The level kAuto resolves to on this processor, and a level's name ("avx512", ...).
SimdLevel detected_simd_level();
const char* simd_level_name(SimdLevel level);

struct BatchOptions {
  double physics_dt = kDefaultPhysicsDt;  // s
  // Physics steps per control step (control at 1 / (substeps dt)): 4 gives the simulator's
  // default control rate, kDefaultControlRate, at its default step.
  int substeps = 4;
  int threads = 1;           // threads for step(); 0: std::thread::hardware_concurrency()
  SimdLevel simd = SimdLevel::kAuto;
  // Stagger the arrays so that they do not start a multiple of 4 KiB apart (see
  // docs/performance.md). Off only to measure what the padding buys.
  bool stagger_arrays = true;
};

class BatchSimulator {
 public:
  // Members are processed in blocks of this many; thread ranges and step_range bounds are
  // multiples of it.
  static constexpr std::size_t kBlock = 16;

  // Member i flies vehicles[member_vehicle[i]]. Every member starts at its vehicle's hover
  // state at the origin with the hover reference. Throws InputError naming the option, the
  // vehicle ("vehicles[k]...") or the member for what the batch cannot fly.
  BatchSimulator(std::vector<BatchVehicle> vehicles, const std::vector<int>& member_vehicle,
                 const BatchOptions& options = {});
  // `members` members, all flying `vehicle`.
  BatchSimulator(BatchVehicle vehicle, std::size_t members, const BatchOptions& options = {});
  ~BatchSimulator();
  BatchSimulator(BatchSimulator&&) noexcept;
  BatchSimulator& operator=(BatchSimulator&&) noexcept;

  std::size_t size() const;         // members
  std::size_t padded_size() const;  // size() rounded up to kBlock; the arrays' length
  const BatchOptions& options() const;
  SimdLevel simd_level() const;  // as resolved
  const BatchVehicle& vehicle(int k) const;
  int vehicle_count() const;
  int vehicle_of(std::size_t member) const;

  // Member i now flies vehicles[k]; its state and reference stay.
  void set_vehicle(std::size_t member, int k);
  // The state's rotor_speeds must hold four entries.
  void set_state(std::size_t member, const model::State& state);
  model::State state(std::size_t member) const;
  // The reference member i tracks from the next control step on. Its feed-forward rates are
  // taken as GeometricController::evaluate takes them: the reference's own when it has
  // them, else derived from jerk, snap and the yaw rates (control::reference_attitude).
  void set_reference(std::size_t member, const control::Reference& reference);
  void set_reference(const control::Reference& reference);  // every member
  // The set-points the last control step commanded (rad/s).
  model::RotorVector rotor_command(std::size_t member) const;

  // `count` control steps, each followed by `substeps` physics steps, for every member, on
  // options().threads threads.
  void step(long count = 1);
  // The same for members [begin, end) (multiples of kBlock, end <= padded_size()) on the
  // calling thread: for callers that run their own threads.
  void step_range(std::size_t begin, std::size_t end, long count = 1);
  // The two halves of a step, for members [begin, end): the controller and mixer (sets the
  // rotor commands), and one physics step under the held commands.
  void control(std::size_t begin, std::size_t end);
  void physics(std::size_t begin, std::size_t end);

  // What the last control step saw, per member: |p - p_T| (m), |v| (m/s) and |w| (rad/s) as
  // Eigen's norm() computes them, and 1 where p, v, R and w were all finite, else 0. For
  // divergence and convergence checks over many members at once; padded_size() long.
  const double* position_error() const;
  const double* speed() const;
  const double* body_rate() const;
  const double* finite() const;

  // The state arrays, padded_size() long, for checks over many members at once.
  const double* position(int axis) const;
  const double* velocity(int axis) const;
  const double* omega(int axis) const;
  const double* attitude(int row, int col) const;  // R_WB(row, col)

  // Byte offsets of every array from the first, for tests of the layout.
  std::vector<std::ptrdiff_t> array_offsets() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flatflight::sim

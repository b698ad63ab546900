#pragma once
// Piecewise polynomials in time: the one trajectory type of flatflight.
//
// Storage convention (stable; readers, writers and solvers rely on it):
//   - pieces i = 0 .. piece_count()-1 follow each other; piece i spans global time
//     [start_time(i), start_time(i) + duration(i)], and piece 0 starts at t = 0;
//   - on piece i, dimension d is p_{i,d}(tau) = sum_{j=0}^{degree} c_{i,d,j} tau^j with
//     PIECE-LOCAL time tau = t - start_time(i) in [0, duration(i)], coefficients in
//     ASCENDING powers (c_{i,d,0} is the value at the start of the piece);
//   - the flat array coefficients() is piece-major, then dimension, then power:
//     c_{i,d,j} = coefficients()[(i * dimension() + d) * (degree() + 1) + j].
//
// A full flight trajectory is a 4-dimensional PiecewisePolynomial (x, y, z, yaw) in metres
// and radians, the four dimensions sharing the same breakpoints. Position-only results
// (the minimum-derivative solver) are 3-dimensional; yaw alone is 1-dimensional; combine
// them with stack().
//
// Evaluation outside [0, total_duration()] is clamped: t < 0 evaluates piece 0 at tau = 0 and
// t > total_duration() evaluates the last piece at tau = duration(last), for every derivative.
#include <Eigen/Core>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace flatflight::trajectory {

namespace detail {
// Storage for large arrays: at 32 MiB and above, 2 MiB-aligned and advised as transparent huge
// pages (Linux), because first-touch page faults on fresh 4 KiB pages otherwise dominate a
// 10^6-piece solve. Below that, the ordinary heap, aligned to 64 bytes by hand (SIMD kernels
// rely on it): glibc keeps freed blocks under 32 MiB for reuse, where an aligned request of
// that size is mapped afresh (and its pages zeroed by the kernel) every time.
void* allocate_storage(std::size_t bytes);
void deallocate_storage(void* p, std::size_t bytes) noexcept;

// Leaves doubles uninitialised on resize (the solvers overwrite every coefficient; a
// 10^6-piece trajectory would otherwise be written twice) and allocates via allocate_storage.
template <class T>
struct DefaultInitAllocator {
  using value_type = T;
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_storage(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_storage(p, n * sizeof(T)); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const DefaultInitAllocator<U>&) const noexcept {
    return true;
  }
};
}  // namespace detail

class PiecewisePolynomial {
 public:
  // An empty trajectory (no pieces); every evaluation of it throws InputError.
  PiecewisePolynomial() = default;

  // Validating constructor. durations.size() pieces; coefficients in the layout above, so
  // coefficients.size() == durations.size() * dimension * (degree + 1). Throws InputError
  // ("durations", "coefficients", "dimension", "degree") on: dimension < 1, degree < 0, no
  // pieces, a non-positive or non-finite duration, a wrong coefficient count, a non-finite
  // coefficient.
  PiecewisePolynomial(int dimension, int degree, std::vector<double> durations,
                      std::vector<double> coefficients);

  int dimension() const { return dimension_; }
  int degree() const { return degree_; }
  int piece_count() const { return static_cast<int>(durations_.size()); }
  bool empty() const { return durations_.empty(); }

  double duration(int piece) const;    // T_i (s); InputError("piece") when out of range
  double start_time(int piece) const;  // sum_{j<i} T_j; piece_count() gives total_duration()
  double total_duration() const;       // sum of all T_i; 0 when empty

  // c_{piece,dim,power}; powers above degree() read as 0. InputError when out of range.
  double coefficient(int piece, int dim, int power) const;

  const std::vector<double>& durations() const { return durations_; }
  const std::vector<double>& breakpoints() const { return breakpoints_; }  // size N+1, from 0
  std::span<const double> coefficients() const { return coefficients_; }

  // The piece holding global time t: the i with start_time(i) <= t < start_time(i+1),
  // clamped to [0, piece_count()-1]; a breakpoint belongs to the piece that starts there
  // (the last breakpoint to the last piece). NaN t throws InputError("t").
  int piece_at(double t) const;

  // All dimensions of the derivative-th derivative (0 = value) at global time t (clamped as
  // above). Derivatives above degree() are zero. Throws InputError on negative derivative,
  // NaN t or an empty trajectory.
  Eigen::VectorXd evaluate(double t, int derivative = 0) const;
  // Allocation-free form: writes dimension() numbers to out.
  void evaluate(double t, int derivative, double* out) const;
  // Derivatives 0..max_derivative at once: out[r * dimension() + d], (max_derivative + 1) *
  // dimension() numbers. Allocation-free.
  void evaluate_derivatives(double t, int max_derivative, double* out) const;

  // Batch evaluation over times sorted in non-decreasing order (InputError("times")
  // otherwise): one linear walk over the pieces. Column k of the result is evaluate(times[k]).
  Eigen::MatrixXd evaluate_batch(std::span<const double> times, int derivative = 0) const;
  // Allocation-free form: out[k * dimension() + d], times.size() * dimension() numbers.
  void evaluate_batch(std::span<const double> times, int derivative, double* out) const;

  // The same curve, traversed alpha times slower: durations x alpha, coefficient of power j
  // divided by alpha^j, so the k-th derivative is divided by alpha^k. alpha > 0 and finite.
  PiecewisePolynomial time_scaled(double alpha) const;

  // The derivative-th derivative as a piecewise polynomial of degree max(degree - derivative, 0).
  PiecewisePolynomial derivative(int derivative) const;

  // The same curve written with a higher degree (zero-padded coefficients); new_degree >=
  // degree().
  PiecewisePolynomial with_degree(int new_degree) const;

  // b after a (b's piece-local times unchanged; its global times shifted by a's duration).
  // Dimensions must match; the result has the larger of the two degrees. Either may be empty.
  static PiecewisePolynomial concatenate(const PiecewisePolynomial& a,
                                         const PiecewisePolynomial& b);

  // Dimensions of a followed by those of b (e.g. position then yaw); the durations must be
  // equal to within 1e-12 relative; the result has the larger of the two degrees.
  static PiecewisePolynomial stack(const PiecewisePolynomial& a, const PiecewisePolynomial& b);

 private:
  friend struct PiecewisePolynomialAccess;  // the solvers' in-place access (src/trajectory)

  void evaluate_piece(int piece, double tau, int derivative, double* out) const;
  void require_nonempty() const;

  int dimension_ = 0;
  int degree_ = 0;
  std::vector<double> durations_;
  std::vector<double> breakpoints_;
  std::vector<double, detail::DefaultInitAllocator<double>> coefficients_;
};

}  // namespace flatflight::trajectory

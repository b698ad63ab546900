#include "flatflight/trajectory/piecewise_polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "flatflight/error.hpp"
#include "piecewise_polynomial_access.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace flatflight::trajectory {

namespace detail {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kLarge = std::size_t{32} << 20;  // glibc's largest heap-kept block
}  // namespace

void* allocate_storage(std::size_t bytes) {
#if defined(__linux__)
  if (bytes >= kLarge) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure is harmless
    return p;
  }
#endif
  // 64-byte lines by hand: glibc's aligned allocation (memalign) costs several times a plain
  // one, a fixed cost that dominates a solve of ten pieces. The block's own address sits in
  // the 8 bytes before the aligned start.
  char* raw = static_cast<char*>(::operator new(bytes + 64));
  char* aligned = raw + 64 - reinterpret_cast<std::uintptr_t>(raw) % 64;
  std::memcpy(aligned - sizeof(char*), &raw, sizeof(char*));
  return aligned;
}

void deallocate_storage(void* p, std::size_t bytes) noexcept {
#if defined(__linux__)
  if (bytes >= kLarge) {
    std::free(p);
    return;
  }
#endif
  char* raw;
  std::memcpy(&raw, static_cast<char*>(p) - sizeof(char*), sizeof(char*));
  ::operator delete(raw);  // unsized: clang declares the sized form only with -fsized-deallocation
}

}  // namespace detail
namespace {

// j! / (j - r)!, the factor the r-th derivative puts on tau^(j - r).
double falling_factorial(int j, int r) {
  double f = 1.0;
  for (int m = j - r + 1; m <= j; ++m) f *= m;
  return f;
}

std::string piece_field(int piece) {
  return "piece " + std::to_string(piece);
}

}  // namespace

PiecewisePolynomial::PiecewisePolynomial(int dimension, int degree, std::vector<double> durations,
                                         std::vector<double> coefficients)
    : dimension_(dimension), degree_(degree), durations_(std::move(durations)) {
  if (dimension < 1) throw InputError("dimension", "must be at least 1");
  if (degree < 0) throw InputError("degree", "must be non-negative");
  if (durations_.empty()) throw InputError("durations", "at least one piece is needed");
  breakpoints_.resize(durations_.size() + 1);
  breakpoints_[0] = 0.0;
  for (std::size_t i = 0; i < durations_.size(); ++i) {
    const double T = durations_[i];
    if (!std::isfinite(T) || T <= 0.0)
      throw InputError("durations",
                       piece_field(static_cast<int>(i)) + ": duration must be positive and finite");
    breakpoints_[i + 1] = breakpoints_[i] + T;
  }
  const std::size_t expected = durations_.size() * static_cast<std::size_t>(dimension) *
                               static_cast<std::size_t>(degree + 1);
  if (coefficients.size() != expected)
    throw InputError("coefficients", "expected " + std::to_string(expected) +
                                         " numbers (pieces x dimension x (degree + 1)), got " +
                                         std::to_string(coefficients.size()));
  for (std::size_t k = 0; k < coefficients.size(); ++k) {
    if (!std::isfinite(coefficients[k])) {
      const std::size_t per_piece = expected / durations_.size();
      throw InputError("coefficients", piece_field(static_cast<int>(k / per_piece)) +
                                           ": coefficients must be finite");
    }
  }
  coefficients_.assign(coefficients.begin(), coefficients.end());
}

PiecewisePolynomial PiecewisePolynomialAccess::make(int dimension, int degree,
                                                    std::span<const double> durations) {
  PiecewisePolynomial p;
  p.dimension_ = dimension;
  p.degree_ = degree;
  p.durations_.assign(durations.begin(), durations.end());
  p.breakpoints_.resize(durations.size() + 1);
  p.breakpoints_[0] = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i)
    p.breakpoints_[i + 1] = p.breakpoints_[i] + durations[i];
  p.coefficients_.resize(durations.size() * static_cast<std::size_t>(dimension) *
                         static_cast<std::size_t>(degree + 1));
  return p;
}

void PiecewisePolynomialAccess::set_durations(PiecewisePolynomial& p,
                                              std::span<const double> durations) {
  p.durations_.assign(durations.begin(), durations.end());
  p.breakpoints_.resize(durations.size() + 1);
  p.breakpoints_[0] = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i)
    p.breakpoints_[i + 1] = p.breakpoints_[i] + durations[i];
}

void PiecewisePolynomial::require_nonempty() const {
  if (durations_.empty()) throw InputError("trajectory", "is empty (no pieces)");
}

double PiecewisePolynomial::duration(int piece) const {
  if (piece < 0 || piece >= piece_count()) throw InputError("piece", "index out of range");
  return durations_[piece];
}

double PiecewisePolynomial::start_time(int piece) const {
  if (piece < 0 || piece > piece_count()) throw InputError("piece", "index out of range");
  return breakpoints_.empty() ? 0.0 : breakpoints_[piece];
}

double PiecewisePolynomial::total_duration() const {
  return breakpoints_.empty() ? 0.0 : breakpoints_.back();
}

double PiecewisePolynomial::coefficient(int piece, int dim, int power) const {
  if (piece < 0 || piece >= piece_count()) throw InputError("piece", "index out of range");
  if (dim < 0 || dim >= dimension_) throw InputError("dimension", "index out of range");
  if (power < 0) throw InputError("power", "must be non-negative");
  if (power > degree_) return 0.0;
  return coefficients_[(static_cast<std::size_t>(piece) * dimension_ + dim) * (degree_ + 1) +
                       power];
}

int PiecewisePolynomial::piece_at(double t) const {
  require_nonempty();
  if (std::isnan(t)) throw InputError("t", "must not be NaN");
  // First breakpoint strictly greater than t, among the interior ones.
  const auto begin = breakpoints_.begin() + 1;
  const auto end = breakpoints_.end() - 1;
  return static_cast<int>(std::upper_bound(begin, end, t) - begin);
}

void PiecewisePolynomial::evaluate_piece(int piece, double tau, int derivative, double* out) const {
  const int n = degree_ + 1;
  const double* c = coefficients_.data() + static_cast<std::size_t>(piece) * dimension_ * n;
  if (derivative > degree_) {
    std::fill(out, out + dimension_, 0.0);
    return;
  }
  for (int d = 0; d < dimension_; ++d) {
    const double* cd = c + d * n;
    // Horner on sum_{j>=r} c_j j!/(j-r)! tau^(j-r).
    double acc = 0.0;
    for (int j = degree_; j >= derivative; --j)
      acc = acc * tau + cd[j] * falling_factorial(j, derivative);
    out[d] = acc;
  }
}

void PiecewisePolynomial::evaluate(double t, int derivative, double* out) const {
  if (derivative < 0) throw InputError("derivative", "must be non-negative");
  const int i = piece_at(t);
  const double tau = std::clamp(t - breakpoints_[i], 0.0, durations_[i]);
  evaluate_piece(i, tau, derivative, out);
}

Eigen::VectorXd PiecewisePolynomial::evaluate(double t, int derivative) const {
  require_nonempty();
  Eigen::VectorXd out(dimension_);
  evaluate(t, derivative, out.data());
  return out;
}

void PiecewisePolynomial::evaluate_derivatives(double t, int max_derivative, double* out) const {
  if (max_derivative < 0) throw InputError("derivative", "must be non-negative");
  const int i = piece_at(t);
  const double tau = std::clamp(t - breakpoints_[i], 0.0, durations_[i]);
  for (int r = 0; r <= max_derivative; ++r) evaluate_piece(i, tau, r, out + r * dimension_);
}

void PiecewisePolynomial::evaluate_batch(std::span<const double> times, int derivative,
                                         double* out) const {
  require_nonempty();
  if (derivative < 0) throw InputError("derivative", "must be non-negative");
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (std::isnan(times[k])) throw InputError("times", "must not be NaN");
    if (k > 0 && times[k] < times[k - 1])
      throw InputError("times", "must be sorted in non-decreasing order");
  }
  const int last = piece_count() - 1;
  int i = times.empty() ? 0 : piece_at(times[0]);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    while (i < last && t >= breakpoints_[i + 1]) ++i;
    const double tau = std::clamp(t - breakpoints_[i], 0.0, durations_[i]);
    evaluate_piece(i, tau, derivative, out + k * dimension_);
  }
}

Eigen::MatrixXd PiecewisePolynomial::evaluate_batch(std::span<const double> times,
                                                    int derivative) const {
  require_nonempty();
  Eigen::MatrixXd out(dimension_, static_cast<Eigen::Index>(times.size()));
  evaluate_batch(times, derivative, out.data());
  return out;
}

PiecewisePolynomial PiecewisePolynomial::time_scaled(double alpha) const {
  require_nonempty();
  if (!std::isfinite(alpha) || alpha <= 0.0)
    throw InputError("alpha", "time scale must be positive and finite");
  std::vector<double> durations(durations_);
  for (double& T : durations) T *= alpha;
  PiecewisePolynomial p = PiecewisePolynomialAccess::make(dimension_, degree_, durations);
  const int n = degree_ + 1;
  std::vector<double> inverse_powers(n);
  for (int j = 0; j < n; ++j) inverse_powers[j] = std::pow(alpha, -j);
  for (std::size_t k = 0; k < coefficients_.size(); ++k)
    p.coefficients_[k] = coefficients_[k] * inverse_powers[k % n];
  for (double T : p.durations_)
    if (!std::isfinite(T) || T <= 0.0)
      throw InputError("alpha", "scaled durations must stay positive and finite");
  for (double c : p.coefficients_)
    if (!std::isfinite(c)) throw InputError("alpha", "scaled coefficients must stay finite");
  return p;
}

PiecewisePolynomial PiecewisePolynomial::derivative(int derivative) const {
  require_nonempty();
  if (derivative < 0) throw InputError("derivative", "must be non-negative");
  const int new_degree = std::max(degree_ - derivative, 0);
  PiecewisePolynomial p = PiecewisePolynomialAccess::make(dimension_, new_degree, durations_);
  const int n = degree_ + 1, m = new_degree + 1;
  const std::size_t rows = durations_.size() * dimension_;
  for (std::size_t row = 0; row < rows; ++row) {
    for (int j = 0; j < m; ++j) {
      const int source = j + derivative;
      p.coefficients_[row * m + j] = source <= degree_ ? coefficients_[row * n + source] *
                                                             falling_factorial(source, derivative)
                                                       : 0.0;
    }
  }
  return p;
}

PiecewisePolynomial PiecewisePolynomial::with_degree(int new_degree) const {
  require_nonempty();
  if (new_degree < degree_) throw InputError("degree", "can only be raised");
  PiecewisePolynomial p = PiecewisePolynomialAccess::make(dimension_, new_degree, durations_);
  const int n = degree_ + 1, m = new_degree + 1;
  const std::size_t rows = durations_.size() * dimension_;
  for (std::size_t row = 0; row < rows; ++row)
    for (int j = 0; j < m; ++j)
      p.coefficients_[row * m + j] = j < n ? coefficients_[row * n + j] : 0.0;
  return p;
}

PiecewisePolynomial PiecewisePolynomial::concatenate(const PiecewisePolynomial& a,
                                                     const PiecewisePolynomial& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  if (a.dimension_ != b.dimension_)
    throw InputError("dimension", "concatenated trajectories must have the same dimension");
  const int degree = std::max(a.degree_, b.degree_);
  const PiecewisePolynomial ra = a.with_degree(degree), rb = b.with_degree(degree);
  std::vector<double> durations(ra.durations_);
  durations.insert(durations.end(), rb.durations_.begin(), rb.durations_.end());
  PiecewisePolynomial p = PiecewisePolynomialAccess::make(a.dimension_, degree, durations);
  std::copy(ra.coefficients_.begin(), ra.coefficients_.end(), p.coefficients_.begin());
  std::copy(rb.coefficients_.begin(), rb.coefficients_.end(),
            p.coefficients_.begin() + static_cast<std::ptrdiff_t>(ra.coefficients_.size()));
  return p;
}

PiecewisePolynomial PiecewisePolynomial::stack(const PiecewisePolynomial& a,
                                               const PiecewisePolynomial& b) {
  a.require_nonempty();
  b.require_nonempty();
  if (a.piece_count() != b.piece_count())
    throw InputError("durations", "stacked trajectories must have the same pieces");
  for (int i = 0; i < a.piece_count(); ++i) {
    const double Ta = a.durations_[i], Tb = b.durations_[i];
    if (std::abs(Ta - Tb) > 1e-12 * std::max(Ta, Tb))
      throw InputError("durations", piece_field(i) + ": stacked durations differ");
  }
  const int degree = std::max(a.degree_, b.degree_);
  const PiecewisePolynomial ra = a.with_degree(degree), rb = b.with_degree(degree);
  const int dimension = a.dimension_ + b.dimension_;
  PiecewisePolynomial p = PiecewisePolynomialAccess::make(dimension, degree, a.durations_);
  const std::size_t n = static_cast<std::size_t>(degree + 1);
  const std::size_t block_a = a.dimension_ * n, block_b = b.dimension_ * n;
  for (std::size_t i = 0; i < a.durations_.size(); ++i) {
    std::copy_n(ra.coefficients_.data() + i * block_a, block_a,
                p.coefficients_.data() + i * (block_a + block_b));
    std::copy_n(rb.coefficients_.data() + i * block_b, block_b,
                p.coefficients_.data() + i * (block_a + block_b) + block_a);
  }
  return p;
}

}  // namespace flatflight::trajectory

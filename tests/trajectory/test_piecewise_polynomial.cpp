#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace ft = flatflight::trajectory;

namespace {

// p(t) on two pieces, 2-D, cubic: piece 0 (T = 2): x = 1 + 2 tau + 3 tau^2 + 4 tau^3,
// y = -tau^2; piece 1 (T = 0.5): x = 5 - tau^3, y = 7 tau.
ft::PiecewisePolynomial sample() {
  return ft::PiecewisePolynomial(2, 3, {2.0, 0.5},
                                 {1, 2, 3, 4, 0, 0, -1, 0, 5, 0, 0, -1, 0, 7, 0, 0});
}

TEST(PiecewisePolynomial, AccessorsFollowTheDocumentedLayout) {
  const auto p = sample();
  EXPECT_EQ(p.dimension(), 2);
  EXPECT_EQ(p.degree(), 3);
  EXPECT_EQ(p.piece_count(), 2);
  EXPECT_DOUBLE_EQ(p.duration(1), 0.5);
  EXPECT_DOUBLE_EQ(p.start_time(1), 2.0);
  EXPECT_DOUBLE_EQ(p.total_duration(), 2.5);
  EXPECT_EQ(p.coefficient(0, 0, 3), 4.0);
  EXPECT_EQ(p.coefficient(1, 1, 1), 7.0);
  EXPECT_EQ(p.coefficient(1, 1, 9), 0.0);
  EXPECT_THROW(p.coefficient(2, 0, 0), flatflight::InputError);
}

TEST(PiecewisePolynomial, EvaluatesDerivativesAgainstHandComputedValues) {
  const auto p = sample();
  const double tau = 1.5;
  auto v = p.evaluate(tau, 0);
  EXPECT_DOUBLE_EQ(v[0], 1 + 2 * tau + 3 * tau * tau + 4 * tau * tau * tau);
  EXPECT_DOUBLE_EQ(v[1], -tau * tau);
  v = p.evaluate(tau, 1);
  EXPECT_DOUBLE_EQ(v[0], 2 + 6 * tau + 12 * tau * tau);
  v = p.evaluate(tau, 3);
  EXPECT_DOUBLE_EQ(v[0], 24.0);
  v = p.evaluate(tau, 4);
  EXPECT_EQ(v[0], 0.0);
  v = p.evaluate(2.25, 0);  // piece 1, tau = 0.25
  EXPECT_DOUBLE_EQ(v[0], 5 - 0.25 * 0.25 * 0.25);
  EXPECT_DOUBLE_EQ(v[1], 7 * 0.25);
}

TEST(PiecewisePolynomial, ClampsOutsideAndAssignsBreakpointsToTheStartingPiece) {
  const auto p = sample();
  EXPECT_EQ(p.piece_at(-1.0), 0);
  EXPECT_EQ(p.piece_at(2.0), 1);
  EXPECT_EQ(p.piece_at(2.5), 1);
  EXPECT_EQ(p.piece_at(100.0), 1);
  EXPECT_DOUBLE_EQ(p.evaluate(-3.0, 0)[0], 1.0);
  EXPECT_DOUBLE_EQ(p.evaluate(-3.0, 1)[0], 2.0);
  EXPECT_DOUBLE_EQ(p.evaluate(9.0, 0)[0], 5 - 0.125);
  EXPECT_DOUBLE_EQ(p.evaluate(9.0, 1)[0], -3 * 0.25);
  EXPECT_THROW(p.evaluate(std::nan(""), 0), flatflight::InputError);
  EXPECT_THROW(p.evaluate(0.0, -1), flatflight::InputError);
}

TEST(PiecewisePolynomial, DerivativeMatchesFiniteDifferences) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(3 * 4 * 8);
  for (double& x : c) x = u(gen);
  const ft::PiecewisePolynomial p(4, 7, {0.7, 1.3, 0.4}, c);
  const double h = 1e-6;
  for (double t : {0.1, 0.9, 1.5, 2.2}) {
    for (int r = 0; r < 5; ++r) {
      const Eigen::VectorXd fd = (p.evaluate(t + h, r) - p.evaluate(t - h, r)) / (2 * h);
      const Eigen::VectorXd an = p.evaluate(t, r + 1);
      EXPECT_LT((fd - an).norm(), 1e-5 * (1 + an.norm())) << "t=" << t << " r=" << r;
      const ft::PiecewisePolynomial dp = p.derivative(r + 1);
      EXPECT_LT((dp.evaluate(t, 0) - an).norm(), 1e-12 * (1 + an.norm()));
    }
  }
}

TEST(PiecewisePolynomial, BatchEqualsPointwise) {
  const auto p = sample();
  const std::vector<double> times = {-1.0, 0.0, 0.3, 1.99, 2.0, 2.4, 2.5, 7.0};
  const Eigen::MatrixXd batch = p.evaluate_batch(times, 1);
  for (std::size_t k = 0; k < times.size(); ++k)
    EXPECT_EQ((batch.col(static_cast<Eigen::Index>(k)) - p.evaluate(times[k], 1)).norm(), 0.0);
  const std::vector<double> unsorted = {1.0, 0.5};
  EXPECT_THROW(p.evaluate_batch(unsorted, 0), flatflight::InputError);
}

TEST(PiecewisePolynomial, TimeScalingDividesDerivativesByPowersOfAlpha) {
  const auto p = sample();
  const double alpha = 1.7;
  const auto q = p.time_scaled(alpha);
  EXPECT_DOUBLE_EQ(q.total_duration(), alpha * p.total_duration());
  for (double t : {0.2, 1.1, 2.3})
    for (int r = 0; r < 4; ++r) {
      const Eigen::VectorXd a = q.evaluate(alpha * t, r), b = p.evaluate(t, r) / std::pow(alpha, r);
      EXPECT_LT((a - b).norm(), 1e-12 * (1 + b.norm()));
    }
  EXPECT_THROW(p.time_scaled(0.0), flatflight::InputError);
}

TEST(PiecewisePolynomial, ConcatenateAndStack) {
  const auto p = sample();
  const ft::PiecewisePolynomial line(2, 1, {1.0}, {1, 1, 2, -1});
  const auto c = ft::PiecewisePolynomial::concatenate(p, line);
  EXPECT_EQ(c.piece_count(), 3);
  EXPECT_EQ(c.degree(), 3);
  EXPECT_DOUBLE_EQ(c.evaluate(2.5 + 0.5, 0)[0], 1.5);
  EXPECT_DOUBLE_EQ(c.evaluate(1.0, 0)[0], p.evaluate(1.0, 0)[0]);
  const ft::PiecewisePolynomial yaw(1, 2, {2.0, 0.5}, {0, 1, 0, 3, 0, 1});
  const auto s = ft::PiecewisePolynomial::stack(p, yaw);
  EXPECT_EQ(s.dimension(), 3);
  EXPECT_DOUBLE_EQ(s.evaluate(2.25, 0)[2], 3.0 + 0.0625);
  EXPECT_DOUBLE_EQ(s.evaluate(2.25, 0)[1], p.evaluate(2.25, 0)[1]);
  const ft::PiecewisePolynomial other(2, 1, {1.0}, {0, 0, 0, 0});
  EXPECT_THROW(ft::PiecewisePolynomial::stack(p, other), flatflight::InputError);
}

TEST(PiecewisePolynomial, ConstructorRejectsBadInput) {
  using flatflight::InputError;
  EXPECT_THROW(ft::PiecewisePolynomial(2, 1, {1.0, 0.0}, std::vector<double>(8, 0.0)), InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(2, 1, {1.0, -1.0}, std::vector<double>(8, 0.0)), InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(2, 1, {1.0, INFINITY}, std::vector<double>(8, 0.0)),
               InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(2, 1, {1.0, 1.0}, std::vector<double>(7, 0.0)), InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(2, 1, {1.0}, {0, 0, NAN, 0}), InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(0, 1, {1.0}, {}), InputError);
  EXPECT_THROW(ft::PiecewisePolynomial(1, 1, {}, {}), InputError);
  const ft::PiecewisePolynomial empty;
  EXPECT_THROW(empty.evaluate(0.0, 0), InputError);
}

}  // namespace

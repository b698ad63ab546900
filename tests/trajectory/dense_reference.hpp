#pragma once
// An independent dense reference for the minimum-derivative problem: the KKT system of the
// equality-constrained QP over every piece's coefficients, in long double. Per piece the
// unknowns are normalised coefficients q(s) = sum_m c_m s^m, s = tau / T (better conditioned
// than raw powers of tau); the cost matrix is the exact monomial Gram matrix and the
// constraints are derivative values at the piece ends and continuity of derivatives 0..k-1.
// Time is first rescaled by the geometric mean duration tau (an exact change of variables:
// derivative r scales by tau^r, the cost by tau^(1-2k)); then each piece's unknowns are scaled
// by T_i^((2k-1)/2), which makes its cost block the unit-piece Gram matrix, and each constraint
// row by its largest entry. Durations two decades apart would otherwise spread the KKT matrix
// over more orders of magnitude than long double holds.
#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <vector>

#include "flatflight/trajectory/min_derivative.hpp"

namespace dense_reference {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

struct AxisSolution {
  long double cost = 0;
  std::vector<double> coefficients;  // piece-major, ascending powers of tau (unnormalised)
};

inline long double falling(int j, int r) {
  long double f = 1;
  for (int m = j - r + 1; m <= j; ++m) f *= m;
  return f;
}

// std::nullopt when the optimum is not unique (reduced Hessian singular).
inline std::optional<AxisSolution> solve_axis(
    const flatflight::trajectory::MinimumDerivativeProblem& p, int axis) {
  const int K = p.order(), N = p.piece_count(), n = 2 * K;
  const int vars = N * n;
  long double log_sum = 0;
  for (double T : p.durations()) log_sum += std::log(static_cast<long double>(T));
  const long double tau = std::exp(log_sum / N);
  std::vector<long double> durations(N);
  for (int i = 0; i < N; ++i) durations[i] = p.durations()[i] / tau;
  const auto scaled_value = [&](int j, int r) {
    return static_cast<long double>(p.value(j, r, axis)) *
           std::pow(tau, static_cast<long double>(r));
  };
  std::vector<long double> unit(N);  // piece i's unknowns are unit[i] * the normalised ones
  for (int i = 0; i < N; ++i) unit[i] = std::pow(durations[i], (2 * K - 1) / 2.0L);
  std::vector<Eigen::Matrix<long double, 1, Eigen::Dynamic>> rows;
  std::vector<long double> rhs;
  // Row for derivative r of piece i at normalised s (0 or 1), in tau units.
  const auto derivative_row = [&](int i, int r, int s) {
    Eigen::Matrix<long double, 1, Eigen::Dynamic> row =
        Eigen::Matrix<long double, 1, Eigen::Dynamic>::Zero(vars);
    const long double T = durations[i];
    for (int m = r; m < n; ++m)
      row(i * n + m) = (s == 0 ? (m == r ? falling(m, r) : 0.0L) : falling(m, r)) /
                       std::pow(T, static_cast<long double>(r)) * unit[i];
    return row;
  };
  for (int j = 0; j <= N; ++j)
    for (int r = 0; r < K; ++r) {
      if (p.is_fixed(j, r, axis)) {
        rows.push_back(j < N ? derivative_row(j, r, 0) : derivative_row(N - 1, r, 1));
        rhs.push_back(scaled_value(j, r));
      }
      if (j > 0 && j < N) {
        rows.push_back(derivative_row(j - 1, r, 1) - derivative_row(j, r, 0));
        rhs.push_back(0);
      }
    }
  const int c = static_cast<int>(rows.size());
  MatL A(c, vars);
  VecL b(c);
  for (int k = 0; k < c; ++k) {
    const long double size = rows[k].cwiseAbs().maxCoeff();
    A.row(k) = rows[k] / size;
    b(k) = rhs[k] / size;
  }
  MatL Q = MatL::Zero(vars, vars);
  for (int i = 0; i < N; ++i)
    for (int a = K; a < n; ++a)
      for (int bb = K; bb < n; ++bb)
        Q(i * n + a, i * n + bb) =
            falling(a, K) * falling(bb, K) / static_cast<long double>(a + bb - 2 * K + 1);
  // Uniqueness: Q positive definite on the null space of A.
  Eigen::FullPivLU<MatL> lu(A);
  const MatL Z = lu.kernel();
  if (lu.dimensionOfKernel() > 0 && Z.cols() > 0 && !(Z.cols() == 1 && Z.norm() == 0)) {
    const MatL Hr = Z.transpose() * Q * Z;
    Eigen::SelfAdjointEigenSolver<MatL> eig(Hr);
    const long double lo = eig.eigenvalues().minCoeff(),
                      hi = eig.eigenvalues().cwiseAbs().maxCoeff();
    if (!(lo > 1e-14L * hi)) return std::nullopt;
  }
  MatL KKT = MatL::Zero(vars + c, vars + c);
  KKT.topLeftCorner(vars, vars) = 2 * Q;
  KKT.topRightCorner(vars, c) = A.transpose();
  KKT.bottomLeftCorner(c, vars) = A;
  VecL r = VecL::Zero(vars + c);
  r.tail(c) = b;
  // Rank decisions are the uniqueness test's (above); the LU must not make its own.
  Eigen::FullPivLU<MatL> kkt(KKT);
  kkt.setThreshold(std::numeric_limits<long double>::min());
  const VecL x = kkt.solve(r);
  AxisSolution out;
  const VecL coef = x.head(vars);
  out.cost = coef.dot(Q * coef) * std::pow(tau, static_cast<long double>(1 - 2 * K));
  out.coefficients.resize(vars);
  for (int i = 0; i < N; ++i)
    for (int m = 0; m < n; ++m)
      out.coefficients[i * n + m] = static_cast<double>(
          coef(i * n + m) * unit[i] / std::pow(durations[i] * tau, static_cast<long double>(m)));
  return out;
}

}  // namespace dense_reference

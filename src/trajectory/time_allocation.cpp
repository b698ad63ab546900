#include "flatflight/trajectory/time_allocation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::trajectory {
namespace {

using Vec = Eigen::VectorXd;

struct Evaluation {
  double f = 0.0;
  Vec gradient;  // with respect to the optimisation variables s
};

// Limited-memory BFGS with Armijo backtracking. `evaluate` returns f and df/ds at s.
int minimise(Vec& s, const std::function<Evaluation(const Vec&)>& evaluate,
             const TimeAllocationOptions& options, bool& converged, Evaluation& current) {
  constexpr int kMemory = 12;
  std::deque<Vec> ss, ys;
  std::deque<double> rhos;
  current = evaluate(s);
  converged = false;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    if (current.gradient.lpNorm<Eigen::Infinity>() <=
        options.relative_tolerance * (1.0 + std::abs(current.f))) {
      converged = true;
      break;
    }
    // Two-loop recursion: d = -H g.
    Vec q = current.gradient;
    std::vector<double> alpha(ss.size());
    for (int k = static_cast<int>(ss.size()) - 1; k >= 0; --k) {
      alpha[k] = rhos[k] * ss[k].dot(q);
      q -= alpha[k] * ys[k];
    }
    if (!ys.empty()) q *= ss.back().dot(ys.back()) / ys.back().squaredNorm();
    for (std::size_t k = 0; k < ss.size(); ++k) {
      const double beta = rhos[k] * ys[k].dot(q);
      q += (alpha[k] - beta) * ss[k];
    }
    Vec d = -q;
    double slope = d.dot(current.gradient);
    if (!(slope < 0.0)) {
      d = -current.gradient;
      slope = d.dot(current.gradient);
      ss.clear();
      ys.clear();
      rhos.clear();
    }
    // Steps in log-duration: cap a step at a factor e^1 on any duration.
    double step = std::min(1.0, 1.0 / std::max(d.lpNorm<Eigen::Infinity>(), 1e-300));
    if (ss.empty()) step = std::min(step, 0.1);
    Evaluation trial;
    Vec s_trial;
    bool accepted = false;
    for (int backtrack = 0; backtrack < 40; ++backtrack) {
      s_trial = s + step * d;
      trial = evaluate(s_trial);
      if (std::isfinite(trial.f) && trial.f <= current.f + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    // No descent left at double precision (f changes in its last digits): stationary.
    if (!accepted || current.f - trial.f <= 4e-16 * std::abs(current.f)) {
      converged = true;
      if (accepted && trial.f < current.f) {
        s = s_trial;
        current = trial;
      }
      break;
    }
    const Vec sk = s_trial - s, yk = trial.gradient - current.gradient;
    const double sy = sk.dot(yk);
    if (sy > 1e-12 * sk.norm() * yk.norm()) {
      ss.push_back(sk);
      ys.push_back(yk);
      rhos.push_back(1.0 / sy);
      if (static_cast<int>(ss.size()) > kMemory) {
        ss.pop_front();
        ys.pop_front();
        rhos.pop_front();
      }
    }
    s = s_trial;
    current = trial;
  }
  return iteration;
}

}  // namespace

std::vector<double> trapezoidal_durations(const Eigen::MatrixXd& waypoints, double max_speed,
                                          double max_acceleration, double min_duration) {
  if (!std::isfinite(max_speed) || max_speed <= 0.0)
    throw InputError("max_speed", "must be positive and finite");
  if (!std::isfinite(max_acceleration) || max_acceleration <= 0.0)
    throw InputError("max_acceleration", "must be positive and finite");
  if (!std::isfinite(min_duration) || min_duration <= 0.0)
    throw InputError("min_duration", "must be positive and finite");
  if (waypoints.cols() < 2) throw InputError("waypoints", "need at least 2 waypoints");
  if (!waypoints.allFinite()) throw InputError("waypoints", "coordinates must be finite");
  std::vector<double> durations(waypoints.cols() - 1);
  for (Eigen::Index i = 0; i + 1 < waypoints.cols(); ++i) {
    const double distance = (waypoints.col(i + 1) - waypoints.col(i)).norm();
    // Rest to rest: triangular when the cruise speed is never reached (d <= v^2 / a).
    const double t = distance <= max_speed * max_speed / max_acceleration
                         ? 2.0 * std::sqrt(distance / max_acceleration)
                         : distance / max_speed + max_speed / max_acceleration;
    durations[i] = std::max(t, min_duration);
  }
  return durations;
}

// Both optimisers: minimise over s = log T from the problem's durations, then leave the
// optimum's durations, solution, objective and wall time in `result`.
template <class Evaluate>
TimeAllocationResult finish_minimisation(const MinimumDerivativeProblem& problem,
                                         Evaluate& evaluate, const TimeAllocationOptions& options,
                                         TimeAllocationResult& result, const std::vector<double>& T,
                                         const MinimumDerivativeSolution& solution,
                                         std::chrono::steady_clock::time_point start) {
  const int N = problem.piece_count();
  Vec s(N);
  for (int i = 0; i < N; ++i) s[i] = std::log(problem.durations()[i]);
  Evaluation final_eval;
  result.iterations = minimise(s, evaluate, options, result.converged, final_eval);
  evaluate(s);
  result.durations = T;
  result.solution = solution;
  result.objective = final_eval.f;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

TimeAllocationResult optimize_durations(const MinimumDerivativeProblem& problem, double time_weight,
                                        const TimeAllocationOptions& options) {
  if (!std::isfinite(time_weight) || time_weight <= 0.0)
    throw InputError("time_weight", "must be positive and finite");
  const auto start = std::chrono::steady_clock::now();
  const int N = problem.piece_count();
  const double log_min = std::log(options.min_duration);
  MinimumDerivativeProblem work = problem;
  TimeAllocationResult result;
  MinimumDerivativeSolution solution;
  const MinimumDerivativeOptions solve_options{.duration_gradient = true};
  std::vector<double> T(N);
  const auto evaluate = [&](const Vec& s) {
    for (int i = 0; i < N; ++i) T[i] = std::exp(std::max(s[i], log_min));
    work.set_durations(T);
    solve_minimum_derivative(work, solve_options, solution);
    ++result.solves;
    Evaluation e;
    e.f = solution.cost;
    e.gradient.resize(N);
    for (int i = 0; i < N; ++i) {
      e.f += time_weight * T[i];
      // d/ds_i of f(exp(s)); zero below the floor (the duration is held there).
      e.gradient[i] = s[i] < log_min ? 0.0 : (solution.duration_gradient[i] + time_weight) * T[i];
    }
    return e;
  };
  return finish_minimisation(problem, evaluate, options, result, T, solution, start);
}

TimeAllocationResult optimize_durations_fixed_total(const MinimumDerivativeProblem& problem,
                                                    double total_time,
                                                    const TimeAllocationOptions& options) {
  if (!std::isfinite(total_time) || total_time <= 0.0)
    throw InputError("total_time", "must be positive and finite");
  const int N = problem.piece_count();
  if (total_time < N * options.min_duration)
    throw InputError("total_time", "is shorter than pieces x min_duration");
  const auto start = std::chrono::steady_clock::now();
  MinimumDerivativeProblem work = problem;
  TimeAllocationResult result;
  MinimumDerivativeSolution solution;
  const MinimumDerivativeOptions solve_options{.duration_gradient = true};
  std::vector<double> T(N);
  // T = total * softmax(s): the sum holds exactly; dT_i/ds_j = T_i (delta_ij - T_j / total).
  const auto evaluate = [&](const Vec& s) {
    const double top = s.maxCoeff();
    double sum = 0.0;
    for (int i = 0; i < N; ++i) sum += std::exp(s[i] - top);
    for (int i = 0; i < N; ++i)
      T[i] = std::max(total_time * std::exp(s[i] - top) / sum, options.min_duration);
    work.set_durations(T);
    solve_minimum_derivative(work, solve_options, solution);
    ++result.solves;
    Evaluation e;
    e.f = solution.cost;
    double weighted = 0.0;
    for (int i = 0; i < N; ++i) weighted += solution.duration_gradient[i] * T[i];
    e.gradient.resize(N);
    for (int i = 0; i < N; ++i)
      e.gradient[i] = T[i] * (solution.duration_gradient[i] - weighted / total_time);
    return e;
  };
  return finish_minimisation(problem, evaluate, options, result, T, solution, start);
}

}  // namespace flatflight::trajectory

// trajectory/: the piecewise polynomial (evaluated at arrays of times), the
// minimum-derivative problem and solver, yaw, time allocation, refit and exact maxima.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"
#include "flatflight/trajectory/refit.hpp"
#include "flatflight/trajectory/time_allocation.hpp"
#include "flatflight/trajectory/yaw.hpp"

namespace flatflight::python {

using trajectory::MinimumDerivativeProblem;
using trajectory::PiecewisePolynomial;

int order_argument(const py::handle& order, const std::string& field) {
  if (py::isinstance<py::str>(order))
    return trajectory::order_from_name(order.cast<std::string>(), field);
  if (py::isinstance<py::int_>(order) && !py::isinstance<py::bool_>(order)) {
    const long k = order.cast<long>();
    if (k < 2 || k > 4) {
      throw InputError(field, "expected 2 (acc), 3 (jerk) or 4 (snap), got " + std::to_string(k));
    }
    return static_cast<int>(k);
  }
  throw InputError(field, "expected acc, jerk, snap or 2, 3, 4");
}

Eigen::MatrixXd columns_of_rows(const py::handle& rows, const std::string& field) {
  // One waypoint per row here, one per column in the library.
  const Array w = checked_array(rows, {-1, -1}, field);
  Eigen::MatrixXd points(w.shape(1), w.shape(0));
  for (py::ssize_t j = 0; j < w.shape(0); ++j)
    for (py::ssize_t d = 0; d < w.shape(1); ++d) points(d, j) = w.data()[j * w.shape(1) + d];
  return points;
}

namespace {

PiecewisePolynomial make_trajectory(const py::object& durations, const py::object& coefficients) {
  const std::vector<double> d = double_list(durations, "durations");
  const Array c = checked_array(coefficients, {-1, -1, -1}, "coefficients");
  if (static_cast<std::size_t>(c.shape(0)) != d.size()) {
    throw InputError("coefficients", "has " + std::to_string(c.shape(0)) + " pieces for " +
                                         std::to_string(d.size()) + " durations");
  }
  return PiecewisePolynomial(static_cast<int>(c.shape(1)), static_cast<int>(c.shape(2)) - 1, d,
                             std::vector<double>(c.data(), c.data() + c.size()));
}

Array coefficients_array(const PiecewisePolynomial& t) {
  Array out = new_array({t.piece_count(), t.dimension(), t.degree() + 1});
  const auto c = t.coefficients();
  std::copy(c.begin(), c.end(), out.mutable_data());
  return readonly(out);
}

void check_derivative(int derivative) {
  if (derivative < 0) throw InputError("derivative", "must be >= 0");
}

// (dimension,) for one time, (n, dimension) for n.
Array evaluate(const PiecewisePolynomial& t, const py::object& times, int derivative) {
  check_derivative(derivative);
  if (t.empty()) throw InputError("trajectory", "has no pieces");
  const Times ts = checked_times(times, "t");
  const py::ssize_t dim = t.dimension();
  Array out = ts.single ? new_array({dim}) : new_array({ts.size(), dim});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < ts.size(); ++k) t.evaluate(ts[k], derivative, o + k * dim);
  }
  return out;
}

// (max + 1, dimension) for one time, (n, max + 1, dimension) for n.
Array evaluate_derivatives(const PiecewisePolynomial& t, const py::object& times,
                           int max_derivative) {
  check_derivative(max_derivative);
  if (t.empty()) throw InputError("trajectory", "has no pieces");
  if (max_derivative > 64) throw InputError("max_derivative", "at most 64");
  const Times ts = checked_times(times, "t");
  const py::ssize_t dim = t.dimension(), r = max_derivative + 1;
  Array out = ts.single ? new_array({r, dim}) : new_array({ts.size(), r, dim});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < ts.size(); ++k) {
      t.evaluate_derivatives(ts[k], max_derivative, o + k * r * dim);
    }
  }
  return out;
}

std::string repr_trajectory(const PiecewisePolynomial& t) {
  if (t.empty()) return "<flatflight.Trajectory (empty)>";
  return "<flatflight.Trajectory " + std::to_string(t.dimension()) + "-D, degree " +
         std::to_string(t.degree()) + ", " + std::to_string(t.piece_count()) + " pieces, " +
         repr_number(t.total_duration()) + " s>";
}

MinimumDerivativeProblem make_problem(const py::object& order, const py::object& waypoints,
                                      const py::object& durations) {
  return MinimumDerivativeProblem(order_argument(order, "order"),
                                  columns_of_rows(waypoints, "waypoints"),
                                  double_list(durations, "durations"));
}

trajectory::TimeAllocationOptions allocation_options(int max_iterations, double tolerance,
                                                     double min_duration) {
  trajectory::TimeAllocationOptions o;
  o.max_iterations = max_iterations;
  o.relative_tolerance = tolerance;
  o.min_duration = min_duration;
  return o;
}

}  // namespace

void bind_trajectory(py::module_& m) {
  py::class_<PiecewisePolynomial>(
      m, "Trajectory",
      "A piecewise polynomial in time (the one trajectory type): coefficients (pieces, "
      "dimension, degree + 1) in ascending powers of piece-local time tau = t - start_time(i). "
      "Dimensions x, y, z (m) and optionally yaw (rad). Evaluation outside [0, T] is clamped.")
      .def(py::init(&make_trajectory), py::arg("durations"), py::arg("coefficients"))
      .def_property_readonly("dimension", &PiecewisePolynomial::dimension)
      .def_property_readonly("degree", &PiecewisePolynomial::degree)
      .def_property_readonly("piece_count", &PiecewisePolynomial::piece_count)
      .def_property_readonly(
          "durations",
          [](const PiecewisePolynomial& t) { return readonly(to_array(t.durations())); }, "T_i, s")
      .def_property_readonly(
          "breakpoints",
          [](const PiecewisePolynomial& t) { return readonly(to_array(t.breakpoints())); },
          "0, T_0, T_0 + T_1, ..., s")
      .def_property_readonly("total_duration", &PiecewisePolynomial::total_duration, "s")
      .def_property_readonly("coefficients", &coefficients_array,
                             "(pieces, dimension, degree + 1), ascending powers")
      .def("piece_at", &PiecewisePolynomial::piece_at, py::arg("t"),
           "The piece holding global time t (clamped)")
      .def("evaluate", &evaluate, py::arg("t"), py::arg("derivative") = 0,
           "The derivative-th derivative at t: (dimension,) for a number, (n, dimension) for an "
           "array of n times (any order)")
      .def("evaluate_derivatives", &evaluate_derivatives, py::arg("t"), py::arg("max_derivative"),
           "Derivatives 0..max_derivative: (max + 1, dimension) or (n, max + 1, dimension)")
      .def("time_scaled", &PiecewisePolynomial::time_scaled, py::arg("alpha"),
           "The same curve alpha times slower (durations x alpha)")
      .def("derivative", &PiecewisePolynomial::derivative, py::arg("derivative") = 1,
           "The derivative as a piecewise polynomial")
      .def("with_degree", &PiecewisePolynomial::with_degree, py::arg("degree"))
      .def_static("concatenate", &PiecewisePolynomial::concatenate, py::arg("a"), py::arg("b"),
                  "b after a")
      .def_static("stack", &PiecewisePolynomial::stack, py::arg("a"), py::arg("b"),
                  "The dimensions of a then those of b (equal durations), e.g. position and yaw")
      .def(
          "__eq__",
          [](const PiecewisePolynomial& a, const PiecewisePolynomial& b) {
            const auto ca = a.coefficients(), cb = b.coefficients();
            return a.dimension() == b.dimension() && a.degree() == b.degree() &&
                   a.durations() == b.durations() &&
                   std::equal(ca.begin(), ca.end(), cb.begin(), cb.end());
          },
          py::arg("other"), "Exactly equal (every duration and coefficient bit for bit)")
      .def("__repr__", &repr_trajectory)
      .def(py::pickle(
          [](const PiecewisePolynomial& t) {
            return py::make_tuple(to_array(t.durations()), coefficients_array(t));
          },
          [](const py::tuple& s) {
            if (s.size() != 2) throw InputError("state", "expected (durations, coefficients)");
            return make_trajectory(s[0], s[1]);
          }));

  py::class_<MinimumDerivativeProblem>(
      m, "MinimumDerivativeProblem",
      "Minimum-derivative trajectory through waypoints (one per row), order 2 (acc), 3 (jerk) "
      "or 4 (snap); rest to rest by default: every position fixed, derivatives 1..k-1 zero at "
      "both ends and free inside. fix() / set_free() change any (waypoint, derivative, axis).")
      .def(py::init(&make_problem), py::arg("order"), py::arg("waypoints"), py::arg("durations"))
      .def_property_readonly("order", &MinimumDerivativeProblem::order)
      .def_property_readonly("dimension", &MinimumDerivativeProblem::dimension)
      .def_property_readonly("piece_count", &MinimumDerivativeProblem::piece_count)
      .def_property_readonly("waypoint_count", &MinimumDerivativeProblem::waypoint_count)
      .def_property(
          "durations",
          [](const MinimumDerivativeProblem& p) { return readonly(to_array(p.durations())); },
          [](MinimumDerivativeProblem& p, const py::object& d) {
            p.set_durations(double_list(d, "durations"));
          },
          "T_i (s); assigning keeps the constraints")
      .def(
          "fix",
          [](MinimumDerivativeProblem& p, int waypoint, int derivative, const py::object& value,
             std::optional<int> axis) {
            if (axis) {
              p.fix(waypoint, derivative, *axis, finite_number(value, "value"));
              return;
            }
            const Eigen::VectorXd v = vector_any(value, "value");
            if (v.size() != p.dimension()) {
              throw InputError("value", "needs " + std::to_string(p.dimension()) +
                                            " values (one per axis), got " +
                                            std::to_string(v.size()));
            }
            p.fix(waypoint, derivative, v);
          },
          py::arg("waypoint"), py::arg("derivative"), py::arg("value"),
          py::arg("axis") = py::none(),
          "Fix derivative (0..k-1) at a waypoint: value (dimension,) for all axes, or a number "
          "with axis")
      .def(
          "set_free",
          [](MinimumDerivativeProblem& p, int waypoint, int derivative, std::optional<int> axis) {
            if (axis) {
              p.set_free(waypoint, derivative, *axis);
            } else {
              p.set_free(waypoint, derivative);
            }
          },
          py::arg("waypoint"), py::arg("derivative"), py::arg("axis") = py::none())
      .def("is_fixed", &MinimumDerivativeProblem::is_fixed, py::arg("waypoint"),
           py::arg("derivative"), py::arg("axis"))
      .def("value", &MinimumDerivativeProblem::value, py::arg("waypoint"), py::arg("derivative"),
           py::arg("axis"))
      .def("__repr__", [](const MinimumDerivativeProblem& p) {
        return "<flatflight.MinimumDerivativeProblem " + trajectory::order_words(p.order()) + ", " +
               std::to_string(p.waypoint_count()) + " waypoints, " + std::to_string(p.dimension()) +
               " axes>";
      });

  py::class_<trajectory::MinimumDerivativeSolution>(m, "MinimumDerivativeSolution")
      .def_readonly("trajectory", &trajectory::MinimumDerivativeSolution::trajectory)
      .def_readonly("cost", &trajectory::MinimumDerivativeSolution::cost,
                    "J = sum over axes and pieces of int |p^(k)|^2")
      .def_property_readonly(
          "cost_per_axis",
          [](const trajectory::MinimumDerivativeSolution& s) { return to_array(s.cost_per_axis); })
      .def_property_readonly(
          "duration_gradient",
          [](const trajectory::MinimumDerivativeSolution& s) {
            return to_array(s.duration_gradient);
          },
          "dJ/dT_i when asked for, else empty")
      .def("__repr__", [](const trajectory::MinimumDerivativeSolution& s) {
        return "<flatflight.MinimumDerivativeSolution cost " + repr_number(s.cost) + ", " +
               repr_trajectory(s.trajectory) + ">";
      });

  m.def(
      "solve_minimum_derivative",
      [](const MinimumDerivativeProblem& problem, bool duration_gradient) {
        trajectory::MinimumDerivativeOptions o;
        o.duration_gradient = duration_gradient;
        const MinimumDerivativeProblem copy = problem;  // not shared with Python while unlocked
        py::gil_scoped_release release;
        return trajectory::solve_minimum_derivative(copy, o);
      },
      py::arg("problem"), py::kw_only(), py::arg("duration_gradient") = false,
      "The unique optimum in O(N); ValueError('constraints: ...') when it is not unique");
  m.def("reference_problem", &trajectory::reference_problem, py::arg("pieces"),
        "The published reference problem: N pieces of 1 s, waypoints from std::mt19937(42)");
  m.def("trajectory_cost", &trajectory::trajectory_cost, py::arg("trajectory"), py::arg("order"),
        "J of any trajectory, exactly (Gauss-Legendre)");
  m.def("order_name", &trajectory::order_name, py::arg("order"),
        "2 -> 'acc', 3 -> 'jerk', 4 -> 'snap'");

  m.def(
      "unwrap_angles",
      [](const py::object& a) {
        return to_array(trajectory::unwrap_angles(double_list(a, "angles")));
      },
      py::arg("angles"), "Each angle moved by multiples of 2 pi to lie within pi of the previous");
  m.def(
      "plan_yaw",
      [](const py::object& durations, const std::vector<std::optional<double>>& yaw,
         const py::object& order, bool rest_at_ends) {
        trajectory::YawProblem p;
        p.order = order_argument(order, "order");
        p.durations = double_list(durations, "durations");
        p.yaw = yaw;
        p.rest_at_ends = rest_at_ends;
        return trajectory::plan_yaw(p);
      },
      py::arg("durations"), py::arg("yaw"), py::kw_only(), py::arg("order") = 3,
      py::arg("rest_at_ends") = true,
      "1-D minimum-acceleration (2) or -jerk (3) yaw through N + 1 angles (rad; None: free), "
      "unwrapped first");
  m.def(
      "plan_yaw_facing_travel",
      [](const PiecewisePolynomial& position, const py::object& order, double min_speed,
         double default_yaw) {
        trajectory::FaceTravelOptions o;
        o.order = order_argument(order, "order");
        o.min_speed = min_speed;
        o.default_yaw = default_yaw;
        return trajectory::plan_yaw_facing_travel(position, o);
      },
      py::arg("position"), py::kw_only(), py::arg("order") = 3, py::arg("min_speed") = 0.05,
      py::arg("default_yaw") = 0.0, "Yaw facing the direction of horizontal travel");

  m.def(
      "trapezoidal_durations",
      [](const py::object& waypoints, double max_speed, double max_acceleration,
         double min_duration) {
        return to_array(trajectory::trapezoidal_durations(
            columns_of_rows(waypoints, "waypoints"), max_speed, max_acceleration, min_duration));
      },
      py::arg("waypoints"), py::kw_only(), py::arg("max_speed"), py::arg("max_acceleration"),
      py::arg("min_duration") = 1e-3,
      "Rest-to-rest trapezoidal speed profile per piece (m/s, m/s^2): durations (s)");

  py::class_<trajectory::TimeAllocationResult>(m, "TimeAllocationResult")
      .def_property_readonly(
          "durations",
          [](const trajectory::TimeAllocationResult& r) { return to_array(r.durations); })
      .def_readonly("solution", &trajectory::TimeAllocationResult::solution)
      .def_readonly("objective", &trajectory::TimeAllocationResult::objective)
      .def_readonly("iterations", &trajectory::TimeAllocationResult::iterations)
      .def_readonly("solves", &trajectory::TimeAllocationResult::solves)
      .def_readonly("seconds", &trajectory::TimeAllocationResult::seconds)
      .def_readonly("converged", &trajectory::TimeAllocationResult::converged)
      .def("__repr__", [](const trajectory::TimeAllocationResult& r) {
        return "<flatflight.TimeAllocationResult objective " + repr_number(r.objective) + ", " +
               std::to_string(r.iterations) + " iterations, " +
               (r.converged ? "converged" : "not converged") + ">";
      });
  m.def(
      "optimize_durations",
      [](const MinimumDerivativeProblem& problem, double time_weight, int max_iterations,
         double relative_tolerance, double min_duration) {
        const MinimumDerivativeProblem copy = problem;
        const auto o = allocation_options(max_iterations, relative_tolerance, min_duration);
        py::gil_scoped_release release;
        return trajectory::optimize_durations(copy, time_weight, o);
      },
      py::arg("problem"), py::arg("time_weight"), py::kw_only(), py::arg("max_iterations") = 200,
      py::arg("relative_tolerance") = 1e-9, py::arg("min_duration") = 1e-4,
      "min over T of J(T) + time_weight sum T_i (L-BFGS in log T), from problem.durations");
  m.def(
      "optimize_durations_fixed_total",
      [](const MinimumDerivativeProblem& problem, double total_time, int max_iterations,
         double relative_tolerance, double min_duration) {
        const MinimumDerivativeProblem copy = problem;
        const auto o = allocation_options(max_iterations, relative_tolerance, min_duration);
        py::gil_scoped_release release;
        return trajectory::optimize_durations_fixed_total(copy, total_time, o);
      },
      py::arg("problem"), py::arg("total_time"), py::kw_only(), py::arg("max_iterations") = 200,
      py::arg("relative_tolerance") = 1e-9, py::arg("min_duration") = 1e-4,
      "min over T of J(T) with sum T_i = total_time");

  py::class_<trajectory::NormMaximum>(m, "NormMaximum")
      .def_readonly("value", &trajectory::NormMaximum::value, "attained at time")
      .def_readonly("time", &trajectory::NormMaximum::time, "s")
      .def_readonly("upper_bound", &trajectory::NormMaximum::upper_bound, "holds for every t")
      .def("__repr__", [](const trajectory::NormMaximum& n) {
        return "NormMaximum(value=" + repr_number(n.value) + ", time=" + repr_number(n.time) +
               ", upper_bound=" + repr_number(n.upper_bound) + ")";
      });
  m.def(
      "max_norm",
      [](const PiecewisePolynomial& t, int derivative, int first_axis, int axis_count,
         double relative_tolerance, double absolute_tolerance) {
        check_derivative(derivative);
        py::gil_scoped_release release;
        return trajectory::max_norm(t, derivative, first_axis, axis_count, relative_tolerance,
                                    absolute_tolerance);
      },
      py::arg("trajectory"), py::arg("derivative"), py::kw_only(), py::arg("first_axis") = 0,
      py::arg("axis_count") = 3, py::arg("relative_tolerance") = 1e-9,
      py::arg("absolute_tolerance") = 1e-14,
      "The exact maximum over t of |d^k/dt^k (axes)| (Bernstein branch and bound)");
  m.def("difference", &trajectory::difference, py::arg("a"), py::arg("b"),
        "a - b over the union of both breakpoint sets");

  py::class_<trajectory::RefitResult>(m, "RefitResult")
      .def_readonly("trajectory", &trajectory::RefitResult::trajectory)
      .def_readonly("max_position_error", &trajectory::RefitResult::max_position_error, "m")
      .def_readonly("max_position_error_time", &trajectory::RefitResult::max_position_error_time)
      .def_readonly("position_error_bound", &trajectory::RefitResult::position_error_bound,
                    "m, valid for every t")
      .def_readonly("max_yaw_error", &trajectory::RefitResult::max_yaw_error, "rad (bound)")
      .def_readonly("grid_points", &trajectory::RefitResult::grid_points)
      .def_readonly("exact", &trajectory::RefitResult::exact)
      .def("__repr__", [](const trajectory::RefitResult& r) {
        return "<flatflight.RefitResult " + std::to_string(r.trajectory.piece_count()) +
               " pieces, position error bound " + repr_number(r.position_error_bound) + " m>";
      });
  m.def(
      "refit",
      [](const PiecewisePolynomial& t, int max_pieces, double tolerance, int samples_per_piece,
         int knot_iterations) {
        trajectory::RefitOptions o;
        o.max_pieces = max_pieces;
        o.tolerance = tolerance;
        o.samples_per_piece = samples_per_piece;
        o.knot_iterations = knot_iterations;
        py::gil_scoped_release release;
        return trajectory::refit(t, o);
      },
      py::arg("trajectory"), py::kw_only(), py::arg("max_pieces") = 31, py::arg("tolerance") = 0.0,
      py::arg("samples_per_piece") = 48, py::arg("knot_iterations") = 60,
      "Re-fit into at most max_pieces degree-7 C^3 pieces (a Crazyflie holds 31), with the "
      "position error bounded");
}

}  // namespace flatflight::python

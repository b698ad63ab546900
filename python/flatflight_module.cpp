// The Python face of flatflight (thin: every computation is the C++ library's).
// Arrays are numpy float64; conventions as in C++: world z up, SI, radians, R_WB body to
// world, body rates in the body frame, quaternions (w, x, y, z). Bad input raises ValueError
// with the library's message (field, file, line).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "flatflight/error.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/sim/flight.hpp"
#include "flatflight/trajectory/min_derivative.hpp"

namespace py = pybind11;
using namespace flatflight;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array rotor_array(const model::RotorVector& v) {
  Array out(static_cast<py::ssize_t>(v.size()));
  auto a = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) a(i) = v[i];
  return out;
}

model::RotorVector rotor_vector(const std::vector<double>& v, const model::Vehicle& vehicle,
                                const std::string& field) {
  if (static_cast<int>(v.size()) != vehicle.rotor_count()) {
    throw InputError(field, "the " + vehicle.name() + " has " +
                                std::to_string(vehicle.rotor_count()) + " rotors, got " +
                                std::to_string(v.size()) + " values");
  }
  model::RotorVector w(vehicle.rotor_count());
  for (int i = 0; i < vehicle.rotor_count(); ++i) {
    require_finite(v[static_cast<std::size_t>(i)], field);
    w[i] = v[static_cast<std::size_t>(i)];
  }
  return w;
}

Array matrix_array(py::ssize_t rows, py::ssize_t cols) { return Array({rows, cols}); }

// Samples of a log as a dict of arrays.
py::dict log_dict(const sim::Log& log) {
  const auto n = static_cast<py::ssize_t>(log.samples.size());
  const py::ssize_t nr = log.rotor_count;
  Array t(n), p = matrix_array(n, 3), v = matrix_array(n, 3), q = matrix_array(n, 4),
              w = matrix_array(n, 3), wrench = matrix_array(n, 4), rotors = matrix_array(n, nr),
              setpoints = matrix_array(n, nr);
  auto T = t.mutable_unchecked<1>();
  auto P = p.mutable_unchecked<2>(), V = v.mutable_unchecked<2>(), Q = q.mutable_unchecked<2>(),
       W = w.mutable_unchecked<2>(), U = wrench.mutable_unchecked<2>(),
       Rs = rotors.mutable_unchecked<2>(), Sp = setpoints.mutable_unchecked<2>();
  Eigen::Vector4d previous(1, 0, 0, 0);
  for (py::ssize_t k = 0; k < n; ++k) {
    const sim::LogSample& s = log.samples[static_cast<std::size_t>(k)];
    T(k) = s.t;
    Eigen::Vector4d qk = math::quaternion_wxyz_from_rotation(s.state.R_WB);
    if (qk.dot(previous) < 0.0) qk = -qk;
    previous = qk;
    for (int i = 0; i < 3; ++i) {
      P(k, i) = s.state.position[i];
      V(k, i) = s.state.velocity[i];
      W(k, i) = s.state.omega_B[i];
    }
    for (int i = 0; i < 4; ++i) {
      Q(k, i) = qk[i];
      U(k, i) = s.wrench[i];
    }
    for (py::ssize_t i = 0; i < nr; ++i) {
      Rs(k, i) = s.state.rotor_speeds[i];
      Sp(k, i) = s.rotor_setpoints[i];
    }
  }
  py::dict d;
  d["t"] = t;
  d["position"] = p;
  d["velocity"] = v;
  d["quaternion_wxyz"] = q;
  d["omega"] = w;
  d["thrust_moment"] = wrench;
  d["rotor_speeds"] = rotors;
  d["rotor_setpoints"] = setpoints;
  const std::size_t nd = log.diagnostic_names.size();
  for (std::size_t j = 0; j < nd; ++j) {
    Array col(n);
    auto C = col.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < n; ++k) C(k) = log.diagnostics[static_cast<std::size_t>(k) * nd + j];
    d[py::str(log.diagnostic_names[j])] = col;
  }
  return d;
}

trajectory::PiecewisePolynomial make_trajectory(const std::vector<double>& durations,
                                                const Array& coefficients) {
  if (coefficients.ndim() != 3) {
    throw InputError("coefficients", "must be an array of shape (pieces, dimension, degree + 1)");
  }
  const auto pieces = coefficients.shape(0), dim = coefficients.shape(1),
             terms = coefficients.shape(2);
  if (static_cast<std::size_t>(pieces) != durations.size()) {
    throw InputError("coefficients", "has " + std::to_string(pieces) + " pieces for " +
                                         std::to_string(durations.size()) + " durations");
  }
  std::vector<double> c(coefficients.data(), coefficients.data() + coefficients.size());
  return trajectory::PiecewisePolynomial(static_cast<int>(dim), static_cast<int>(terms) - 1,
                                         durations, std::move(c));
}

Array coefficients_array(const trajectory::PiecewisePolynomial& t) {
  Array out({static_cast<py::ssize_t>(t.piece_count()), static_cast<py::ssize_t>(t.dimension()),
             static_cast<py::ssize_t>(t.degree() + 1)});
  const auto c = t.coefficients();
  std::copy(c.begin(), c.end(), out.mutable_data());
  return out;
}

// One time -> (dimension,), many -> (n, dimension).
py::object evaluate(const trajectory::PiecewisePolynomial& t, const py::object& times,
                    int derivative) {
  if (py::isinstance<py::float_>(times) || py::isinstance<py::int_>(times)) {
    const Eigen::VectorXd v = t.evaluate(times.cast<double>(), derivative);
    Array out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.data(), v.data() + v.size(), out.mutable_data());
    return py::object(std::move(out));
  }
  const Array ts = times.cast<Array>();
  const auto n = ts.size();
  Array out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(t.dimension())});
  double* o = out.mutable_data();
  for (py::ssize_t k = 0; k < n; ++k) t.evaluate(ts.data()[k], derivative, o + k * t.dimension());
  return py::object(std::move(out));
}

py::dict flat_state_dict(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& t,
                         double time) {
  const flatness::FlatState s = flatness::flat_state(flatness::sample_flat_output(t, time), vehicle);
  py::dict d;
  d["R"] = Eigen::Matrix3d(s.R_WB);
  d["quaternion_wxyz"] = Eigen::Vector4d(s.quaternion_wxyz);
  d["euler_zxy"] = py::make_tuple(s.euler.roll, s.euler.pitch, s.euler.yaw);
  d["omega"] = Eigen::Vector3d(s.omega_B);
  d["omega_dot"] = Eigen::Vector3d(s.omega_dot_B);
  d["thrust"] = s.thrust;
  d["thrust_rate"] = s.thrust_rate;
  d["thrust_acceleration"] = s.thrust_acceleration;
  d["moment"] = Eigen::Vector3d(s.moment_B);
  d["rotor_forces"] = rotor_array(s.rotor_forces);
  d["rotor_speeds"] = rotor_array(s.rotor_speeds);
  d["rotor_speed_rates"] = rotor_array(s.rotor_speed_rates);
  return d;
}

}  // namespace

PYBIND11_MODULE(flatflight, m) {
  m.doc() = "flatflight: plan and fly aggressive quadrotor trajectories (C++ library bindings)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<flatness::SingularityError>(m, "SingularityError", PyExc_ValueError);

  py::class_<model::Vehicle>(m, "Vehicle", "A validated vehicle: mass, inertia, rotors, limits.")
      .def_property_readonly("name", &model::Vehicle::name)
      .def_property_readonly("mass", &model::Vehicle::mass)
      .def_property_readonly("gravity", &model::Vehicle::gravity)
      .def_property_readonly("inertia", [](const model::Vehicle& v) { return Eigen::Matrix3d(v.inertia()); })
      .def_property_readonly("rotor_count", &model::Vehicle::rotor_count)
      .def_property_readonly("allocation",
                             [](const model::Vehicle& v) { return Eigen::MatrixXd(v.allocation()); },
                             "A, with [u1; u2] = A F for rotor forces F")
      .def_property_readonly("force_min", [](const model::Vehicle& v) { return rotor_array(v.force_min()); })
      .def_property_readonly("force_max", [](const model::Vehicle& v) { return rotor_array(v.force_max()); })
      .def("hover_rotor_speeds", [](const model::Vehicle& v) { return rotor_array(v.hover_rotor_speeds()); })
      .def(
          "mix",
          [](const model::Vehicle& v, double u1, const Eigen::Vector3d& u2) {
            const model::MixResult r = v.mix(u1, u2);
            return py::make_tuple(rotor_array(r.forces), Eigen::Vector4d(r.achieved), r.saturated);
          },
          py::arg("thrust"), py::arg("moment"),
          "Saturating inverse allocation: (rotor forces, achieved [u1, u2], saturated)")
      .def("__repr__", [](const model::Vehicle& v) {
        return "<flatflight.Vehicle " + v.name() + ", " + std::to_string(v.mass()) + " kg>";
      });

  m.def("preset_names", &model::preset_names);
  m.def("preset", [](const std::string& name) { return model::preset(name); }, py::arg("name"),
        "A vehicle preset: crazyflie, hummingbird, plus, pico");

  m.def(
      "simulate_open_loop",
      [](const model::Vehicle& v, const std::vector<double>& rotor_speeds, double duration,
         double physics_dt, double log_rate, const Eigen::Vector3d& initial_velocity,
         const Eigen::Vector3d& initial_omega) {
        model::State s;
        s.rotor_speeds = rotor_vector(rotor_speeds, v, "rotor_speeds");
        s.velocity = initial_velocity;
        s.omega_B = initial_omega;
        const std::vector<sim::Agent> agents{
            sim::open_loop_agent(v, s, s.rotor_speeds, 1.0 / physics_dt)};
        sim::Options o;
        o.duration = duration;
        o.physics_dt = physics_dt;
        o.log_rate = log_rate;
        sim::Result r;
        {
          py::gil_scoped_release release;
          r = sim::simulate(agents, o);
        }
        py::dict d = log_dict(r.logs[0]);
        d["diverged"] = r.diverged;
        d["message"] = r.message;
        return d;
      },
      py::arg("vehicle"), py::arg("rotor_speeds"), py::arg("duration"),
      py::arg("physics_dt") = 1e-4, py::arg("log_rate") = sim::kDefaultLogRate,
      py::arg("initial_velocity") = Eigen::Vector3d::Zero().eval(),
      py::arg("initial_omega") = Eigen::Vector3d::Zero().eval(),
      "Rotor speeds held from t = 0, the vehicle level at the origin: a dict of arrays.");

  py::class_<trajectory::PiecewisePolynomial>(
      m, "Trajectory",
      "Piecewise polynomial; coefficients (pieces, dimension, degree+1) in ascending powers of "
      "piece-local time.")
      .def(py::init(&make_trajectory), py::arg("durations"), py::arg("coefficients"))
      .def_property_readonly("dimension", &trajectory::PiecewisePolynomial::dimension)
      .def_property_readonly("degree", &trajectory::PiecewisePolynomial::degree)
      .def_property_readonly("piece_count", &trajectory::PiecewisePolynomial::piece_count)
      .def_property_readonly("durations", &trajectory::PiecewisePolynomial::durations)
      .def_property_readonly("total_duration", &trajectory::PiecewisePolynomial::total_duration)
      .def_property_readonly("coefficients", &coefficients_array)
      .def("evaluate", &evaluate, py::arg("t"), py::arg("derivative") = 0,
           "Value (or derivative) at t: shape (dimension,) for a scalar t, (n, dimension) for n times")
      .def("time_scaled", &trajectory::PiecewisePolynomial::time_scaled, py::arg("alpha"));

  m.def(
      "plan",
      [](const Eigen::MatrixXd& waypoints, const std::vector<double>& durations, int order) {
        // One waypoint per row, as numpy users write them.
        const trajectory::MinimumDerivativeProblem problem(order, waypoints.transpose(), durations);
        trajectory::MinimumDerivativeSolution s;
        {
          py::gil_scoped_release release;
          s = trajectory::solve_minimum_derivative(problem);
        }
        return py::make_tuple(s.trajectory, s.cost);
      },
      py::arg("waypoints"), py::arg("durations"), py::arg("order") = planning::kDefaultOrder,
      "Rest-to-rest minimum-derivative trajectory (order 2 acc, 3 jerk, 4 snap) through "
      "waypoints (one per row): (Trajectory, cost J = sum of int |d^k p|^2).");

  m.def("read_trajectory", [](const std::string& path) { return io::read_trajectory(path); },
        py::arg("path"), "A JSON trajectory or a Crazyflie piecewise-polynomial CSV");
  m.def(
      "write_trajectory",
      [](const std::string& path, const trajectory::PiecewisePolynomial& t, const std::string& format) {
        return io::write_trajectory(path, t, io::parse_trajectory_format(format));
      },
      py::arg("path"), py::arg("trajectory"), py::arg("format") = "json",
      "Writes json | crazyflie | samples atomically; returns warnings");

  m.def("flat_state", &flat_state_dict, py::arg("vehicle"), py::arg("trajectory"), py::arg("t"),
        "The flatness map at time t: attitude, body rates and accelerations, thrust and its "
        "rates, moments, rotor forces, speeds and speed rates");

  m.def(
      "check_feasibility",
      [](const model::Vehicle& v, const trajectory::PiecewisePolynomial& t) {
        flatness::FeasibilityReport r;
        {
          py::gil_scoped_release release;
          r = flatness::check_feasibility(t, v);
        }
        py::dict d;
        d["feasible"] = r.feasible;
        d["description"] = r.describe();
        if (r.first) {
          d["time"] = r.first->time;
          d["limit"] = std::string(flatness::to_string(r.first->limit));
          d["rotor"] = r.first->rotor;
          d["excess"] = r.first->excess;
        }
        return d;
      },
      py::arg("vehicle"), py::arg("trajectory"));

  const sim::FlightSettings defaults;
  m.def(
      "track",
      [](const model::Vehicle& v, const trajectory::PiecewisePolynomial& t,
         const std::string& controller, bool feed_forward, bool motor_lag_compensation,
         double control_rate, double physics_dt, double log_rate, double settle) {
        sim::FlightSettings o;
        o.controller = sim::controller_kind_from_name(controller);
        o.geometric_options.feed_forward = feed_forward;
        o.motor_lag_compensation = motor_lag_compensation;
        o.control_rate = control_rate;
        o.physics_dt = physics_dt;
        o.log_rate = log_rate;
        o.settle = settle;
        sim::FlightResult r;
        {
          py::gil_scoped_release release;
          r = sim::fly(v, t, o);
        }
        py::dict d = log_dict(r.log());
        d["rms_position_error"] = r.metrics.rms_position_error;
        d["max_position_error"] = r.metrics.max_position_error;
        d["final_position_error"] = r.metrics.final_position_error;
        d["max_tilt"] = r.metrics.max_tilt;
        d["feasible"] = r.feasibility.feasible;
        d["diverged"] = r.simulation.diverged;
        d["message"] = r.simulation.message;
        return d;
      },
      py::arg("vehicle"), py::arg("trajectory"),
      py::arg("controller") = std::string(sim::to_string(defaults.controller)),
      py::arg("feed_forward") = defaults.geometric_options.feed_forward,
      py::arg("motor_lag_compensation") = defaults.motor_lag_compensation,
      py::arg("control_rate") = defaults.control_rate, py::arg("physics_dt") = defaults.physics_dt,
      py::arg("log_rate") = defaults.log_rate, py::arg("settle") = defaults.settle,
      "Fly a trajectory in the simulator under the geometric (or hover) controller with the "
      "flatness feed-forward: the log as a dict of arrays plus error statistics.");
}

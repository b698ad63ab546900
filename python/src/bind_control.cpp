// control/: gains and options, the Reference, the controllers one step at a time (geometric,
// hover, attitude, motor-lag compensation), the sequencer, the basin inequalities.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/basin.hpp"
#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/error.hpp"

namespace flatflight::python {

namespace {

using control::GeometricController;
using control::Reference;

struct GeometricHandle : ControllerHandle {
  GeometricHandle(const model::Vehicle& v, const control::GeometricGains& g,
                  const control::GeometricOptions& o)
      : ControllerHandle(GeometricController(v, g, o), v, "GeometricController"),
        geometric(v, g, o) {}
  GeometricController geometric;
};

struct HoverHandle : ControllerHandle {
  HoverHandle(const model::Vehicle& v, const control::HoverGains& g)
      : ControllerHandle(control::HoverController(v, g), v, "HoverController"), gains(g) {}
  control::HoverGains gains;
};

struct AttitudeHandle : ControllerHandle {
  AttitudeHandle(const model::Vehicle& v, const control::GeometricGains& g,
                 const control::GeometricOptions& o)
      : ControllerHandle(control::AttitudeController(v, g, o), v, "AttitudeController") {}
};

struct MotorLagHandle : ControllerHandle {
  MotorLagHandle(const model::Vehicle& v, const ControllerHandle& inner)
      : ControllerHandle(control::MotorLagCompensated<control::AnyController>(v, inner.controller),
                         v, "MotorLagCompensated(" + inner.name + ")") {}
};

struct RotorSpeedHoldHandle : ControllerHandle {
  RotorSpeedHoldHandle(const model::Vehicle& v, const model::RotorVector& w)
      : ControllerHandle(control::RotorSpeedHold(w), v, "RotorSpeedHold") {}
};

control::GeometricGains geometric_gains(const std::optional<control::GeometricGains>& g) {
  return g.value_or(control::GeometricGains{});
}

// One rotation (3, 3) or n, (n, 3, 3), as rows of 9.
struct Rotations {
  Array array;
  py::ssize_t count = 1;
  bool single = true;
};
Rotations checked_rotations(const py::handle& value, const std::string& field) {
  Rotations r;
  r.array = float_array(value, field);
  const py::ssize_t nd = r.array.ndim();
  if (!((nd == 2 || nd == 3) && r.array.shape(nd - 1) == 3 && r.array.shape(nd - 2) == 3)) {
    throw InputError(field, "must have shape (3, 3) or (n, 3, 3), got " + shape_text(r.array));
  }
  r.single = nd == 2;
  r.count = r.single ? 1 : r.array.shape(0);
  return r;
}

// The k-th of a batch argument that may also be given once for all samples.
const double* item(const Array& a, bool single, py::ssize_t k, py::ssize_t width) {
  return single ? a.data() : a.data() + k * width;
}

py::dict basin_margins_batch(const py::object& R, const py::object& R_des,
                             const py::object& e_omega, const py::object& inertia,
                             const std::optional<control::GeometricGains>& gains) {
  const Rotations Rs = checked_rotations(R, "R");
  const Rotations Rd = checked_rotations(R_des, "R_des");
  const Rows w = checked_rows(e_omega, 3, -1, "e_omega");
  const Eigen::Matrix3d J = matrix3(inertia, "inertia");
  const control::GeometricGains g = geometric_gains(gains);
  py::ssize_t n = 1;
  bool single = true;
  const std::pair<py::ssize_t, bool> sizes[3] = {
      {Rs.count, Rs.single}, {Rd.count, Rd.single}, {w.count, w.single}};
  const char* names[3] = {"R", "R_des", "e_omega"};
  for (int i = 0; i < 3; ++i) {
    if (sizes[i].second) continue;
    if (!single && sizes[i].first != n) {
      throw InputError(names[i], "has " + std::to_string(sizes[i].first) + " samples, expected " +
                                     std::to_string(n));
    }
    n = sizes[i].first;
    single = false;
  }
  // Bad gains or inertia raise before any output is made.
  (void)control::basin_margins(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                               Eigen::Vector3d::Zero(), J, g);
  Columns c(n, single);
  const char* number_names[13] = {"psi",
                                  "e_omega_squared",
                                  "lambda_min",
                                  "k_R",
                                  "tracking_angle_margin",
                                  "tracking_rate_bound",
                                  "tracking_rate_margin",
                                  "attitude_angle_margin",
                                  "attitude_rate_bound",
                                  "attitude_rate_margin",
                                  "tracking_energy_margin",
                                  "attitude_energy_margin",
                                  nullptr};
  std::array<double*, 12> col{};
  for (std::size_t i = 0; i < 12; ++i) c.add(number_names[i], col[i]);
  bool* tracking = nullptr;
  c.add("tracking_guaranteed", tracking);
  bool* attitude = nullptr;
  c.add("attitude_guaranteed", attitude);
  c.allocate();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const control::BasinMargins b = control::basin_margins(
          get_matrix(item(Rs.array, Rs.single, k, 9)), get_matrix(item(Rd.array, Rd.single, k, 9)),
          Eigen::Vector3d(item(w.array, w.single, k, 3)), J, g);
      const double v[12] = {b.psi,
                            b.e_omega_squared,
                            b.lambda_min,
                            b.k_R,
                            b.tracking_angle_margin,
                            b.tracking_rate_bound,
                            b.tracking_rate_margin,
                            b.attitude_angle_margin,
                            b.attitude_rate_bound,
                            b.attitude_rate_margin,
                            b.tracking_energy_margin,
                            b.attitude_energy_margin};
      for (std::size_t i = 0; i < 12; ++i) col[i][k] = v[i];
      tracking[k] = b.tracking_guaranteed;
      attitude[k] = b.attitude_guaranteed;
    }
  }
  return c.finish();
}

}  // namespace

control::ReferenceFunction reference_function(const py::object& reference,
                                              const model::Vehicle& vehicle,
                                              const std::string& field) {
  if (reference.is_none()) return {};
  if (py::isinstance<Reference>(reference)) {
    return [r = reference.cast<Reference>()](double t) {
      Reference out = r;
      out.flat.time = t;
      return out;
    };
  }
  if (py::isinstance<trajectory::PiecewisePolynomial>(reference)) {
    auto traj = std::make_shared<const trajectory::PiecewisePolynomial>(
        reference.cast<const trajectory::PiecewisePolynomial&>());
    const int dim = traj->dimension();
    if (traj->empty() || (dim != 3 && dim != 4)) {
      throw InputError(field, "a trajectory reference must have 3 or 4 dimensions");
    }
    return [traj, vehicle](double t) { return control::reference_at(*traj, t, vehicle); };
  }
  if (PyCallable_Check(reference.ptr())) {
    return [fn = PyObjectRef(reference), field](double t) {
      py::gil_scoped_acquire gil;
      py::object r = (*fn.object)(t);
      if (!py::isinstance<Reference>(r)) {
        throw InputError(field, "the callable must return a flatflight.Reference, got " +
                                    std::string(py::str(py::type::of(r).attr("__name__"))));
      }
      return r.cast<Reference>();
    };
  }
  throw InputError(field, "must be None, a Reference, a Trajectory or a callable t -> Reference");
}

void bind_control(py::module_& m) {
  py::enum_<control::AttitudeErrorForm>(m, "AttitudeErrorForm")
      .value("vee", control::AttitudeErrorForm::kVee,
             "[Lee10]: e_R = 1/2 (R_des^T R - R^T R_des)^vee")
      .value("rodrigues", control::AttitudeErrorForm::kRodrigues,
             "the lecture: R^T R_des = exp(theta hat(a)), e_R = -theta a");
  py::enum_<control::AttitudeGainScaling>(m, "AttitudeGainScaling")
      .value("inertia_scaled", control::AttitudeGainScaling::kInertiaScaled,
             "moment -J (K_R e_R + K_w e_w); K_R in 1/s^2, K_w in 1/s")
      .value("unscaled", control::AttitudeGainScaling::kUnscaled,
             "[Lee10] moment -(K_R e_R + K_w e_w); K_R in N m, K_w in N m s");

  py::class_<control::GeometricGains> gains(m, "GeometricGains",
                                            "Diagonal gains of the geometric controller");
  gains
      .def(
          py::init([](const py::object& position, const py::object& velocity,
                      const py::object& attitude, const py::object& rate,
                      control::AttitudeGainScaling scaling) {
            control::GeometricGains g;
            if (!position.is_none()) g.position = vector3(position, "position");
            if (!velocity.is_none()) g.velocity = vector3(velocity, "velocity");
            if (!attitude.is_none()) g.attitude = vector3(attitude, "attitude");
            if (!rate.is_none()) g.rate = vector3(rate, "rate");
            g.scaling = scaling;
            return g;
          }),
          py::kw_only(), py::arg("position") = py::none(), py::arg("velocity") = py::none(),
          py::arg("attitude") = py::none(), py::arg("rate") = py::none(),
          py::arg("scaling") = control::AttitudeGainScaling::kInertiaScaled,
          "Defaults: K_p 16, K_v 5.6 (1/s^2, 1/s), K_R (400, 400, 150), K_w (40, 40, 25), J-scaled")
      .def_readwrite("scaling", &control::GeometricGains::scaling)
      .def("__repr__", [](const control::GeometricGains& g) {
        return "GeometricGains(position=" + repr_vector(g.position) +
               ", velocity=" + repr_vector(g.velocity) + ", attitude=" + repr_vector(g.attitude) +
               ", rate=" + repr_vector(g.rate) + ")";
      });
  array_member(gains, "position", &control::GeometricGains::position, "K_p, 1/s^2");
  array_member(gains, "velocity", &control::GeometricGains::velocity, "K_v, 1/s");
  array_member(gains, "attitude", &control::GeometricGains::attitude, "K_R");
  array_member(gains, "rate", &control::GeometricGains::rate, "K_w");

  py::class_<control::GeometricOptions>(m, "GeometricOptions")
      .def(py::init([](control::AttitudeErrorForm form, bool feed_forward, double min_thrust_ratio,
                       bool attitude_priority) {
             control::GeometricOptions o;
             o.error_form = form;
             o.feed_forward = feed_forward;
             o.min_thrust_ratio = min_thrust_ratio;
             o.attitude_priority = attitude_priority;
             return o;
           }),
           py::kw_only(), py::arg("error_form") = control::AttitudeErrorForm::kVee,
           py::arg("feed_forward") = true, py::arg("min_thrust_ratio") = 0.0,
           py::arg("attitude_priority") = true)
      .def_readwrite("error_form", &control::GeometricOptions::error_form)
      .def_readwrite("feed_forward", &control::GeometricOptions::feed_forward,
                     "Lee's omega_des, omega_dot_des terms")
      .def_readwrite("min_thrust_ratio", &control::GeometricOptions::min_thrust_ratio,
                     "floor on u1 as a fraction of m g")
      .def_readwrite("attitude_priority", &control::GeometricOptions::attitude_priority,
                     "shape u1 so that the whole moment fits the rotor limits")
      .def("__repr__", [](const control::GeometricOptions& o) {
        return std::string("GeometricOptions(error_form=") +
               (o.error_form == control::AttitudeErrorForm::kVee ? "vee" : "rodrigues") +
               ", feed_forward=" + (o.feed_forward ? "True" : "False") +
               ", min_thrust_ratio=" + repr_number(o.min_thrust_ratio) +
               ", attitude_priority=" + (o.attitude_priority ? "True" : "False") + ")";
      });

  py::class_<control::HoverGains> hover_gains(
      m, "HoverGains", "Gains of the linearised hover controller (J-scaled)");
  hover_gains
      .def(py::init([](const py::object& position, const py::object& velocity,
                       const py::object& angle, const py::object& rate, bool attitude_priority) {
             control::HoverGains g;
             if (!position.is_none()) g.position = vector3(position, "position");
             if (!velocity.is_none()) g.velocity = vector3(velocity, "velocity");
             if (!angle.is_none()) g.angle = vector3(angle, "angle");
             if (!rate.is_none()) g.rate = vector3(rate, "rate");
             g.attitude_priority = attitude_priority;
             return g;
           }),
           py::kw_only(), py::arg("position") = py::none(), py::arg("velocity") = py::none(),
           py::arg("angle") = py::none(), py::arg("rate") = py::none(),
           py::arg("attitude_priority") = false)
      .def_readwrite("attitude_priority", &control::HoverGains::attitude_priority)
      .def("__repr__", [](const control::HoverGains& g) {
        return "HoverGains(position=" + repr_vector(g.position) +
               ", velocity=" + repr_vector(g.velocity) + ", angle=" + repr_vector(g.angle) +
               ", rate=" + repr_vector(g.rate) + ")";
      });
  array_member(hover_gains, "position", &control::HoverGains::position, "K_p, 1/s^2");
  array_member(hover_gains, "velocity", &control::HoverGains::velocity, "K_v, 1/s");
  array_member(hover_gains, "angle", &control::HoverGains::angle, "k_p (phi, theta, psi), 1/s^2");
  array_member(hover_gains, "rate", &control::HoverGains::rate, "k_d (p, q, r), 1/s");

  py::class_<Reference> reference(
      m, "Reference",
      "What a controller tracks: the flat outputs and, optionally, the flatness map's body "
      "rates (desired body frame), an attitude target with a thrust (the attitude controller), "
      "rotor speeds and their rates (motor-lag compensation). Build with Reference.hover(), "
      "Reference.from_flat() or reference_at().");
  reference.def(py::init<>())
      .def_static(
          "hover",
          [](const py::object& position, double yaw) {
            return Reference::hover(vector3(position, "position"), yaw);
          },
          py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("yaw") = 0.0,
          "Hold still at position (m) with heading yaw (rad)")
      .def_static("from_flat", &Reference::from_flat, py::arg("flat"))
      .def_readwrite("flat", &Reference::flat, "The flat outputs (FlatOutput)")
      .def_readwrite("has_body_rates", &Reference::has_body_rates)
      .def_readwrite("has_attitude", &Reference::has_attitude)
      .def_readwrite("thrust", &Reference::thrust, "N, held by the attitude controller")
      .def_readwrite("has_rotor_rates", &Reference::has_rotor_rates)
      .def("__repr__", [](const Reference& r) {
        return "Reference(position=" + repr_vector(r.flat.position) +
               ", yaw=" + repr_number(r.flat.yaw) + (r.has_body_rates ? ", body rates" : "") +
               (r.has_attitude ? ", attitude" : "") + (r.has_rotor_rates ? ", rotor rates" : "") +
               ")";
      });
  array_member(reference, "omega_des", &Reference::omega_des, "rad/s, desired body frame");
  array_member(reference, "omega_dot_des", &Reference::omega_dot_des, "rad/s^2");
  array_member(reference, "attitude", &Reference::attitude, "R_des (body to world)");
  array_member(reference, "rotor_speeds", &Reference::rotor_speeds, "w_des, rad/s");
  array_member(reference, "rotor_speed_rates", &Reference::rotor_speed_rates, "dw_des/dt, rad/s^2");
  m.def(
      "reference_at",
      [](const model::Vehicle& v, const trajectory::PiecewisePolynomial& t, double time) {
        return control::reference_at(t, time, v);
      },
      py::arg("vehicle"), py::arg("trajectory"), py::arg("t"),
      "The Reference of a trajectory at time t: flat outputs with the flatness map's body rates "
      "and rotor-speed rates (flat outputs alone at a singular point)");

  py::class_<ControllerHandle>(
      m, "Controller",
      "A controller (no hidden state): compute(state, reference) -> Command. Pass any to "
      "simulate(), Phase() or run_trials().")
      .def(
          "compute",
          [](const ControllerHandle& c, const model::State& s, const Reference& r) {
            check_state(c.vehicle, s, "state");
            return c.controller.compute(s, r);
          },
          py::arg("state"), py::arg("reference"), "One control step: the Command for this state")
      .def_property_readonly("vehicle", [](const ControllerHandle& c) { return c.vehicle; })
      .def("__repr__", [](const ControllerHandle& c) {
        return "<flatflight." + c.name + " for '" + c.vehicle.name() + "'>";
      });

  py::class_<control::GeometricOutput>(m, "GeometricOutput",
                                       "Everything one geometric-controller evaluation computes")
      .def_readonly("command", &control::GeometricOutput::command)
      .def_property_readonly(
          "force_des", [](const control::GeometricOutput& o) { return vector_array(o.force_des); },
          "t, N")
      .def_property_readonly(
          "R_des", [](const control::GeometricOutput& o) { return matrix_array(o.R_des); })
      .def_property_readonly(
          "omega_des", [](const control::GeometricOutput& o) { return vector_array(o.omega_des); })
      .def_property_readonly(
          "omega_dot_des",
          [](const control::GeometricOutput& o) { return vector_array(o.omega_dot_des); })
      .def_property_readonly("e_R",
                             [](const control::GeometricOutput& o) { return vector_array(o.e_R); })
      .def_property_readonly(
          "e_omega", [](const control::GeometricOutput& o) { return vector_array(o.e_omega); })
      .def_readonly("free_fall", &control::GeometricOutput::free_fall)
      .def_readonly("heading_singular", &control::GeometricOutput::heading_singular);

  py::class_<GeometricHandle, ControllerHandle>(
      m, "GeometricController", "The geometric tracking controller on SE(3) [Lee10, MK11]")
      .def(py::init([](const model::Vehicle& v, const std::optional<control::GeometricGains>& g,
                       const std::optional<control::GeometricOptions>& o) {
             return std::make_unique<GeometricHandle>(v, geometric_gains(g),
                                                      o.value_or(control::GeometricOptions{}));
           }),
           py::arg("vehicle"), py::arg("gains") = py::none(), py::arg("options") = py::none())
      .def(
          "evaluate",
          [](const GeometricHandle& c, const model::State& s, const Reference& r) {
            check_state(c.vehicle, s, "state");
            return c.geometric.evaluate(s, r);
          },
          py::arg("state"), py::arg("reference"),
          "compute() with its intermediate values: force_des, R_des, omega_des, e_R, e_omega, ...")
      .def_property_readonly("gains", [](const GeometricHandle& c) { return c.geometric.gains(); })
      .def_property_readonly("options",
                             [](const GeometricHandle& c) { return c.geometric.options(); });
  py::class_<HoverHandle, ControllerHandle>(m, "HoverController",
                                            "The linearised hover controller (Z-X-Y small angles)")
      .def(py::init([](const model::Vehicle& v, const std::optional<control::HoverGains>& g) {
             return std::make_unique<HoverHandle>(v, g.value_or(control::HoverGains{}));
           }),
           py::arg("vehicle"), py::arg("gains") = py::none())
      .def_property_readonly("gains", [](const HoverHandle& c) { return c.gains; });
  py::class_<AttitudeHandle, ControllerHandle>(
      m, "AttitudeController",
      "Tracks Reference.attitude (and its rates when given) holding Reference.thrust")
      .def(py::init([](const model::Vehicle& v, const std::optional<control::GeometricGains>& g,
                       const std::optional<control::GeometricOptions>& o) {
             return std::make_unique<AttitudeHandle>(v, geometric_gains(g),
                                                     o.value_or(control::GeometricOptions{}));
           }),
           py::arg("vehicle"), py::arg("gains") = py::none(), py::arg("options") = py::none());
  py::class_<MotorLagHandle, ControllerHandle>(
      m, "MotorLagCompensated",
      "Wraps a controller: w_cmd = w_des + tau dw_des/dt with the reference's rotor-speed rates")
      .def(py::init([](const model::Vehicle& v, const ControllerHandle& inner) {
             return std::make_unique<MotorLagHandle>(v, inner);
           }),
           py::arg("vehicle"), py::arg("controller"));

  py::class_<RotorSpeedHoldHandle, ControllerHandle>(
      m, "RotorSpeedHold", "Open loop: the same rotor speeds (rad/s) whatever the state")
      .def(py::init([](const model::Vehicle& v, const py::object& speeds) {
             return std::make_unique<RotorSpeedHoldHandle>(
                 v, rotor_vector(speeds, v.rotor_count(), "rotor_speeds"));
           }),
           py::arg("vehicle"), py::arg("rotor_speeds"));

  m.def(
      "compensate_motor_lag",
      [](const model::Vehicle& v, const model::Command& c, const Reference& r) {
        check_command(v, c, "command");
        return control::compensate_motor_lag(v, c, r);
      },
      py::arg("vehicle"), py::arg("command"), py::arg("reference"));
  m.def(
      "feedforward_rotor_speeds",
      [](const model::Vehicle& v, const Reference& r) {
        return vector_array(Eigen::VectorXd(control::feedforward_rotor_speeds(v, r)));
      },
      py::arg("vehicle"), py::arg("reference"),
      "The rotor speeds (rad/s) of the reference alone, no feedback");
  m.def(
      "attitude_error",
      [](const py::object& R, const py::object& R_des, control::AttitudeErrorForm form) {
        return vector_array(
            control::attitude_error(matrix3(R, "R"), matrix3(R_des, "R_des"), form));
      },
      py::arg("R"), py::arg("R_des"), py::arg("form") = control::AttitudeErrorForm::kVee);
  m.def(
      "angular_velocity_error",
      [](const py::object& R, const py::object& omega, const py::object& R_des,
         const py::object& omega_des) {
        return vector_array(control::angular_velocity_error(
            matrix3(R, "R"), vector3(omega, "omega"), matrix3(R_des, "R_des"),
            vector3(omega_des, "omega_des")));
      },
      py::arg("R"), py::arg("omega"), py::arg("R_des"), py::arg("omega_des"),
      "e_w = w - R^T R_des w_des [Lee10]");

  // The basin inequalities of [Lee10].
  m.def(
      "attitude_error_function",
      [](const py::object& R, const py::object& R_des) -> py::object {
        const Rotations a = checked_rotations(R, "R");
        const Rotations b = checked_rotations(R_des, "R_des");
        if (!a.single && !b.single && a.count != b.count) {
          throw InputError(
              "R_des", "has " + std::to_string(b.count) + " samples, R " + std::to_string(a.count));
        }
        const py::ssize_t n = a.single ? b.count : a.count;
        Array out(n);
        for (py::ssize_t k = 0; k < n; ++k) {
          out.mutable_data()[k] = control::attitude_error_function(
              get_matrix(item(a.array, a.single, k, 9)), get_matrix(item(b.array, b.single, k, 9)));
        }
        if (a.single && b.single) return py::float_(out.data()[0]);
        return out;
      },
      py::arg("R"), py::arg("R_des"), "Psi = 1/2 tr(I - R_des^T R), in [0, 2]");
  m.def("basin_margins", &basin_margins_batch, py::arg("R"), py::arg("R_des"), py::arg("e_omega"),
        py::arg("inertia"), py::arg("gains") = py::none(),
        "The basin inequalities of [Lee10] as the lecture quotes them, with the energy forms: "
        "for R, R_des (3, 3) or (n, 3, 3) and e_omega (3,) or (n, 3), a dict of psi, "
        "e_omega_squared, the tracking and attitude-only margins and bounds, "
        "tracking_guaranteed, attitude_guaranteed, and the energy margins");
  m.def(
      "guaranteed_rate_at_zero_attitude_error",
      [](const py::object& inertia, const std::optional<control::GeometricGains>& g) {
        return control::guaranteed_rate_at_zero_attitude_error(matrix3(inertia, "inertia"),
                                                               geometric_gains(g));
      },
      py::arg("inertia"), py::arg("gains") = py::none(), "sqrt(2 k_R / lambda_min), rad/s");

  // The sequencer.
  py::enum_<control::SwitchCondition::Kind>(m, "SwitchKind")
      .value("never", control::SwitchCondition::Kind::kNever)
      .value("duration", control::SwitchCondition::Kind::kDuration)
      .value("position_reached", control::SwitchCondition::Kind::kPositionReached)
      .value("attitude_reached", control::SwitchCondition::Kind::kAttitudeReached)
      .value("speed_above", control::SwitchCondition::Kind::kSpeedAbove)
      .value("speed_below", control::SwitchCondition::Kind::kSpeedBelow);
  py::class_<control::SwitchCondition>(m, "SwitchCondition",
                                       "When a sequencer phase ends (plus an optional timeout, s)")
      .def(py::init<>(), "Never (the last phase)")
      .def_readonly("kind", &control::SwitchCondition::kind)
      .def_readwrite("timeout", &control::SwitchCondition::timeout, "s; inf: none")
      .def_static("after", &control::SwitchCondition::after, py::arg("seconds"))
      .def_static(
          "position_reached",
          [](const py::object& p, double tol) {
            return control::SwitchCondition::position_reached(vector3(p, "position"), tol);
          },
          py::arg("position"), py::arg("tolerance"))
      .def_static(
          "attitude_reached",
          [](const py::object& R, double tol) {
            return control::SwitchCondition::attitude_reached(matrix3(R, "attitude"), tol);
          },
          py::arg("attitude"), py::arg("tolerance"))
      .def_static("speed_above", &control::SwitchCondition::speed_above, py::arg("speed"))
      .def_static("speed_below", &control::SwitchCondition::speed_below, py::arg("speed"));

  py::class_<control::Phase>(m, "Phase", "One sequencer phase: a controller, a reference, an end")
      .def(py::init([](const std::string& name, const ControllerHandle& controller,
                       const py::object& reference, const control::SwitchCondition& until) {
             control::Phase p;
             p.name = name;
             p.controller = controller.controller;
             p.reference = reference_function(reference, controller.vehicle, "reference");
             if (!p.reference) throw InputError("reference", "a phase needs a reference");
             p.until = until;
             return p;
           }),
           py::arg("name"), py::arg("controller"), py::arg("reference"),
           py::arg("until") = control::SwitchCondition{},
           "reference: a Reference, a Trajectory (phase-local time) or a callable t_phase -> "
           "Reference")
      .def_readonly("name", &control::Phase::name);

  py::class_<control::Sequencer, std::shared_ptr<control::Sequencer>>(
      m, "Sequencer",
      "Runs phases in turn, switching when a phase's condition holds; one Sequencer flies one "
      "vehicle (it keeps its phase and a switch log)")
      .def(py::init<std::vector<control::Phase>>(), py::arg("phases"))
      .def("compute", &control::Sequencer::compute, py::arg("t"), py::arg("state"))
      .def_property_readonly("current_phase", &control::Sequencer::current_phase)
      .def_property_readonly("phase_start_time", &control::Sequencer::phase_start_time)
      .def_property_readonly(
          "switches",
          [](const control::Sequencer& s) {
            py::list out;
            for (const control::SwitchEvent& e : s.switches()) {
              py::dict d;
              d["time"] = e.time;
              d["from"] = e.from;
              d["to"] = e.to;
              d["reason"] = std::string(e.reason);
              out.append(d);
            }
            return out;
          },
          "Each switch: dict of time (s), from, to (phase indices), reason");
}

}  // namespace flatflight::python

// model/: vehicle parameters (read and override), the validated Vehicle and its allocation,
// presets and scaling, State and Command, the RK4 integrator, the planar model.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/model/state.hpp"

namespace flatflight::python {

namespace {

using model::Rotor;
using model::RotorVector;
using model::Vehicle;
using model::VehicleParams;

// f(const double* row_in, double* row_out) over (width,) or (n, width) rows.
template <class F>
Array map_rows(const py::handle& value, py::ssize_t width, py::ssize_t out_width,
               const std::string& field, F f) {
  const Rows rows = checked_rows(value, width, -1, field);
  Array out = rows.single ? new_array({out_width}) : new_array({rows.count, out_width});
  double* o = out.mutable_data();
  for (py::ssize_t k = 0; k < rows.count; ++k) f(rows.row(k), o + k * out_width);
  return out;
}

RotorVector rotors_of(const double* p, int n) {
  RotorVector v(n);
  for (int i = 0; i < n; ++i) v[i] = p[i];
  return v;
}

void put_rotors(const RotorVector& v, double* o) {
  for (Eigen::Index i = 0; i < v.size(); ++i) o[i] = v[i];
}

Array rotor_array(const RotorVector& v) {
  return vector_array(Eigen::VectorXd(v));
}

std::string repr_rotor(const Rotor& r) {
  return "Rotor(position_B=" + repr_vector(r.position_B) + ", spin=" + std::to_string(r.spin) +
         ", thrust_coefficient=" + repr_number(r.thrust_coefficient) +
         ", moment_coefficient=" + repr_number(r.moment_coefficient) +
         ", min_speed=" + repr_number(r.min_speed) + ", max_speed=" + repr_number(r.max_speed) +
         ", motor_time_constant=" + repr_number(r.motor_time_constant) + ")";
}

}  // namespace

void check_state(const Vehicle& vehicle, const model::State& s, const std::string& field) {
  if (s.rotor_speeds.size() != vehicle.rotor_count()) {
    throw InputError(field + ".rotor_speeds", "has " + std::to_string(s.rotor_speeds.size()) +
                                                  " values; the " + vehicle.name() + " has " +
                                                  std::to_string(vehicle.rotor_count()) +
                                                  " rotors");
  }
}

void check_command(const Vehicle& vehicle, const model::Command& c, const std::string& field) {
  if (c.kind == model::Command::Kind::kRotorSpeeds &&
      c.rotor_speeds.size() != vehicle.rotor_count()) {
    throw InputError(field + ".rotor_speeds", "has " + std::to_string(c.rotor_speeds.size()) +
                                                  " values; the " + vehicle.name() + " has " +
                                                  std::to_string(vehicle.rotor_count()) +
                                                  " rotors");
  }
}

void bind_model(py::module_& m) {
  py::class_<Rotor> rotor(m, "Rotor",
                          "One rotor: force F = kF w^2 along b3 at position_B, drag moment "
                          "spin kM w^2 about b3; speeds in rad/s, first-order motor lag tau (s).");
  rotor
      .def(py::init([](const py::object& position_B, int spin, double kF, double kM,
                       double min_speed, double max_speed, double tau) {
             Rotor r;
             r.position_B = vector3(position_B, "position_B");
             r.spin = spin;
             r.thrust_coefficient = kF;
             r.moment_coefficient = kM;
             r.min_speed = min_speed;
             r.max_speed = max_speed;
             r.motor_time_constant = tau;
             return r;
           }),
           py::kw_only(), py::arg("position_B") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("spin") = 1, py::arg("thrust_coefficient") = 0.0,
           py::arg("moment_coefficient") = 0.0, py::arg("min_speed") = 0.0,
           py::arg("max_speed") = 0.0, py::arg("motor_time_constant") = 0.0)
      .def_readwrite("spin", &Rotor::spin, "+1 or -1: the sign of the drag moment about b3")
      .def_readwrite("thrust_coefficient", &Rotor::thrust_coefficient, "kF, N/(rad/s)^2")
      .def_readwrite("moment_coefficient", &Rotor::moment_coefficient, "kM, N m/(rad/s)^2")
      .def_readwrite("min_speed", &Rotor::min_speed, "rad/s")
      .def_readwrite("max_speed", &Rotor::max_speed, "rad/s")
      .def_readwrite("motor_time_constant", &Rotor::motor_time_constant,
                     "tau (s) of w' = (w_cmd - w) / tau; 0: no lag")
      .def("__repr__", &repr_rotor);
  array_member(rotor, "position_B", &Rotor::position_B, "hub position in the body frame, m");

  py::class_<model::Limits>(m, "Limits",
                            "Flight-envelope limits checked by feasibility; 1e300 = unlimited.")
      .def(py::init([](double max_speed, double max_body_rate, double max_tilt) {
             return model::Limits{max_speed, max_body_rate, max_tilt};
           }),
           py::kw_only(), py::arg("max_speed") = 1e300, py::arg("max_body_rate") = 1e300,
           py::arg("max_tilt") = 1e300)
      .def_readwrite("max_speed", &model::Limits::max_speed, "m/s")
      .def_readwrite("max_body_rate", &model::Limits::max_body_rate, "rad/s, |omega|")
      .def_readwrite("max_tilt", &model::Limits::max_tilt, "rad, angle between b3 and e3")
      .def("__repr__", [](const model::Limits& l) {
        return "Limits(max_speed=" + repr_number(l.max_speed) +
               ", max_body_rate=" + repr_number(l.max_body_rate) +
               ", max_tilt=" + repr_number(l.max_tilt) + ")";
      });

  py::class_<VehicleParams> params(
      m, "VehicleParams",
      "Vehicle parameters before validation (SI units, body frame). Read a preset's with "
      "preset_params(name), change any field, and build a Vehicle(params) (validated).");
  params.def(py::init<>())
      .def_readwrite("name", &VehicleParams::name)
      .def_readwrite("mass", &VehicleParams::mass, "kg")
      .def_readwrite("gravity", &VehicleParams::gravity, "m/s^2, along -e3")
      .def_property(
          "rotors", [](const VehicleParams& p) { return p.rotors; },
          [](VehicleParams& p, const std::vector<Rotor>& r) { p.rotors = r; },
          "The rotors (a copy: assign a changed list back, e.g. p.rotors = rotors)")
      .def_readwrite("radius", &VehicleParams::radius, "m, a sphere enclosing the airframe")
      .def_readwrite("tip_to_tip", &VehicleParams::tip_to_tip,
                     "m, characteristic length of the scaling laws")
      .def_readwrite("body_height", &VehicleParams::body_height, "m, along b3")
      .def_readwrite("rotor_radius", &VehicleParams::rotor_radius, "m, propeller radius")
      .def_readwrite("limits", &VehicleParams::limits)
      .def("__repr__", [](const VehicleParams& p) {
        return "VehicleParams(name='" + p.name + "', mass=" + repr_number(p.mass) +
               ", rotors=" + std::to_string(p.rotors.size()) + ", ...)";
      });
  array_member(params, "inertia", &VehicleParams::inertia, "J, kg m^2, body frame, (3, 3)");
  array_member(params, "linear_drag", &VehicleParams::linear_drag,
               "N/(m/s) per body axis: F_B = -D v_B");
  array_member(params, "quadratic_drag", &VehicleParams::quadratic_drag,
               "N/(m/s)^2 per body axis: -C |v_B| v_B");

  py::class_<Vehicle>(m, "Vehicle",
                      "A validated vehicle (immutable): mass, inertia, rotors, allocation, "
                      "limits. Build one from VehicleParams; bad parameters raise ValueError "
                      "naming the field (e.g. 'rotors[2].max_speed').")
      .def(py::init<VehicleParams>(), py::arg("params"))
      .def_property_readonly("params", &Vehicle::params, "A copy of the parameters")
      .def_property_readonly("name", &Vehicle::name)
      .def_property_readonly("mass", &Vehicle::mass, "kg")
      .def_property_readonly("gravity", &Vehicle::gravity, "m/s^2")
      .def_property_readonly(
          "inertia",
          [](const Vehicle& v) { return readonly(matrix_array(Eigen::MatrixXd(v.inertia()))); },
          "J, kg m^2 (3, 3)")
      .def_property_readonly("inertia_inverse",
                             [](const Vehicle& v) {
                               return readonly(matrix_array(Eigen::MatrixXd(v.inertia_inverse())));
                             })
      .def_property_readonly("rotor_count", &Vehicle::rotor_count)
      .def_property_readonly("rotors", [](const Vehicle& v) { return v.params().rotors; })
      .def_property_readonly("limits", [](const Vehicle& v) { return v.params().limits; })
      .def_property_readonly(
          "allocation",
          [](const Vehicle& v) { return readonly(matrix_array(Eigen::MatrixXd(v.allocation()))); },
          "A (4, rotors): [u1, u2] = A F for rotor forces F (N)")
      .def_property_readonly(
          "allocation_inverse",
          [](const Vehicle& v) {
            return readonly(matrix_array(Eigen::MatrixXd(v.allocation_inverse())));
          },
          "Minimum-norm inverse of A (rotors, 4)")
      .def_property_readonly(
          "force_min", [](const Vehicle& v) { return readonly(rotor_array(v.force_min())); }, "N")
      .def_property_readonly(
          "force_max", [](const Vehicle& v) { return readonly(rotor_array(v.force_max())); }, "N")
      .def_property_readonly("hover_thrust", &Vehicle::hover_thrust, "m g, N")
      .def(
          "hover_rotor_speeds",
          [](const Vehicle& v) { return rotor_array(v.hover_rotor_speeds()); },
          "Rotor speeds (rad/s) that hold hover")
      .def(
          "wrench_from_forces",
          [](const Vehicle& v, const py::object& forces) {
            const int n = v.rotor_count();
            return map_rows(forces, n, 4, "forces", [&](const double* in, double* o) {
              const Eigen::Vector4d u = v.wrench_from_forces(rotors_of(in, n));
              for (int i = 0; i < 4; ++i) o[i] = u[i];
            });
          },
          py::arg("forces"),
          "[u1, u2] (N, N m) of rotor forces: (rotors,) or (n, rotors) -> (4,) or (n, 4)")
      .def(
          "wrench_from_speeds",
          [](const Vehicle& v, const py::object& speeds) {
            const int n = v.rotor_count();
            return map_rows(speeds, n, 4, "speeds", [&](const double* in, double* o) {
              const Eigen::Vector4d u = v.wrench_from_speeds(rotors_of(in, n));
              for (int i = 0; i < 4; ++i) o[i] = u[i];
            });
          },
          py::arg("speeds"), "[u1, u2] of rotor speeds (rad/s)")
      .def(
          "forces_from_speeds",
          [](const Vehicle& v, const py::object& speeds) {
            const int n = v.rotor_count();
            return map_rows(speeds, n, n, "speeds", [&](const double* in, double* o) {
              put_rotors(v.forces_from_speeds(rotors_of(in, n)), o);
            });
          },
          py::arg("speeds"), "kF w^2 (N)")
      .def(
          "speeds_from_forces",
          [](const Vehicle& v, const py::object& forces) {
            const int n = v.rotor_count();
            return map_rows(forces, n, n, "forces", [&](const double* in, double* o) {
              put_rotors(v.speeds_from_forces(rotors_of(in, n)), o);
            });
          },
          py::arg("forces"), "sqrt(F / kF) (rad/s); 0 for F <= 0")
      .def(
          "forces_from_wrench",
          [](const Vehicle& v, const py::object& wrench) {
            const int n = v.rotor_count();
            return map_rows(wrench, 4, n, "wrench", [&](const double* in, double* o) {
              put_rotors(v.forces_from_wrench(in[0], Eigen::Vector3d(in[1], in[2], in[3])), o);
            });
          },
          py::arg("wrench"),
          "The exact inverse allocation of [u1, u2] ((4,) or (n, 4)), unsaturated")
      .def(
          "mix",
          [](const Vehicle& v, double thrust, const py::object& moment) {
            const model::MixResult r =
                v.mix(finite_number(py::float_(thrust), "thrust"), vector3(moment, "moment"));
            return py::make_tuple(rotor_array(r.forces), vector_array(Eigen::VectorXd(r.achieved)),
                                  r.saturated);
          },
          py::arg("thrust"), py::arg("moment"),
          "The saturating inverse allocation (thrust first, then roll/pitch, then yaw): "
          "(rotor forces (N), achieved [u1, u2], saturated)")
      .def("__repr__", [](const Vehicle& v) {
        return "<flatflight.Vehicle '" + v.name() + "', " + repr_number(v.mass()) + " kg, " +
               std::to_string(v.rotor_count()) + " rotors>";
      });

  m.def("preset_names", &model::preset_names,
        "The vehicle presets: crazyflie, hummingbird, plus, pico (docs/vehicles.md)");
  m.def(
      "preset_params", [](const std::string& name) { return model::preset_params(name); },
      py::arg("name"), "A preset's parameters, to read or change before Vehicle(params)");
  m.def(
      "scale_geometrically",
      [](const VehicleParams& p, double s) { return model::scale_geometrically(p, s); },
      py::arg("params"), py::arg("s"),
      "Froude scaling by the length factor s: lengths x s, mass x s^3, inertia x s^5, kF x s^4, "
      "kM x s^5, speeds x s^-1/2, motor time constant x s^1/2");

  py::class_<model::PlusLayout>(m, "PlusLayout", "The lecture's plus layout of four rotors")
      .def(py::init([](double L, double gamma, double kF, double min_speed, double max_speed,
                       double tau) {
             return model::PlusLayout{L, gamma, kF, min_speed, max_speed, tau};
           }),
           py::kw_only(), py::arg("arm_length") = 0.17, py::arg("gamma") = 0.02455,
           py::arg("thrust_coefficient") = 5.572e-6, py::arg("min_speed") = 0.0,
           py::arg("max_speed") = 1e3, py::arg("motor_time_constant") = 0.0)
      .def_readwrite("arm_length", &model::PlusLayout::arm_length, "L, m")
      .def_readwrite("gamma", &model::PlusLayout::gamma, "kM / kF, m")
      .def_readwrite("thrust_coefficient", &model::PlusLayout::thrust_coefficient)
      .def_readwrite("min_speed", &model::PlusLayout::min_speed)
      .def_readwrite("max_speed", &model::PlusLayout::max_speed)
      .def_readwrite("motor_time_constant", &model::PlusLayout::motor_time_constant);
  m.def("plus_rotors", &model::plus_rotors, py::arg("layout"),
        "Rotors 1 on +x, 2 on +y, 3 on -x, 4 on -y; spins +1, -1, +1, -1");
  m.def("x_rotors", &model::x_rotors, py::kw_only(), py::arg("arm_length"),
        py::arg("thrust_coefficient"), py::arg("moment_coefficient"), py::arg("min_speed"),
        py::arg("max_speed"), py::arg("motor_time_constant"),
        "An X layout in rotorpy's order: (+x,+y), (+x,-y), (-x,-y), (-x,+y), spins +1, -1, +1, -1");

  py::class_<model::State> state(
      m, "State",
      "Rigid-body state: position and velocity (world, m, m/s), R_WB (body to world), omega_B "
      "(body rates, rad/s), rotor speeds (rad/s). Array attributes are writable views.");
  state
      .def(py::init([](const py::object& position, const py::object& velocity,
                       const py::object& R_WB, const py::object& omega_B,
                       const py::object& rotor_speeds) {
             model::State s;
             s.position = vector3(position, "position");
             s.velocity = vector3(velocity, "velocity");
             s.R_WB = matrix3(R_WB, "R_WB");
             s.omega_B = vector3(omega_B, "omega_B");
             if (!rotor_speeds.is_none())
               s.rotor_speeds = rotor_vector(rotor_speeds, -1, "rotor_speeds");
             return s;
           }),
           py::kw_only(), py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("velocity") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("R_WB") =
               py::make_tuple(py::make_tuple(1.0, 0.0, 0.0), py::make_tuple(0.0, 1.0, 0.0),
                              py::make_tuple(0.0, 0.0, 1.0)),
           py::arg("omega_B") = py::make_tuple(0.0, 0.0, 0.0), py::arg("rotor_speeds") = py::none())
      .def_property_readonly(
          "quaternion_wxyz",
          [](const model::State& s) {
            return vector_array(Eigen::VectorXd(math::quaternion_wxyz_from_rotation(s.R_WB)));
          },
          "(w, x, y, z) of R_WB, w >= 0")
      .def("copy", [](const model::State& s) { return s; })
      .def("__copy__", [](const model::State& s) { return s; })
      .def("__deepcopy__", [](const model::State& s, const py::dict&) { return s; })
      .def("__repr__", [](const model::State& s) {
        return "State(position=" + repr_vector(s.position) +
               ", velocity=" + repr_vector(s.velocity) +
               ", quaternion_wxyz=" + repr_vector(math::quaternion_wxyz_from_rotation(s.R_WB)) +
               ", omega_B=" + repr_vector(s.omega_B) +
               ", rotor_speeds=" + repr_vector(Eigen::VectorXd(s.rotor_speeds)) + ")";
      });
  array_member(state, "position", &model::State::position, "m, world frame, z up");
  array_member(state, "velocity", &model::State::velocity, "m/s, world frame");
  array_member(state, "R_WB", &model::State::R_WB, "body to world, (3, 3)");
  array_member(state, "omega_B", &model::State::omega_B, "rad/s, body frame");
  array_member(state, "rotor_speeds", &model::State::rotor_speeds, "rad/s, one per rotor");
  m.def(
      "hover_state",
      [](const Vehicle& v, const py::object& position) {
        return model::hover_state(v, vector3(position, "position"));
      },
      py::arg("vehicle"), py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
      "At rest at position, level, rotors at hover speed");

  py::enum_<model::Command::Kind>(m, "CommandKind")
      .value("thrust_moment", model::Command::Kind::kThrustMoment)
      .value("rotor_speeds", model::Command::Kind::kRotorSpeeds);
  py::class_<model::Command> command(
      m, "Command",
      "What a controller sends: a collective thrust (N) and body moment (N m), or rotor speeds "
      "(rad/s). Build with Command.thrust_moment(...) or Command.speeds(...).");
  command.def_readonly("kind", &model::Command::kind)
      .def_readwrite("thrust", &model::Command::thrust, "N, along b3 (thrust_moment)")
      .def_static(
          "thrust_moment",
          [](double thrust, const py::object& moment_B) {
            return model::Command::thrust_moment(thrust, vector3(moment_B, "moment_B"));
          },
          py::arg("thrust"), py::arg("moment_B"))
      .def_static(
          "speeds",
          [](const py::object& w) {
            return model::Command::speeds(rotor_vector(w, -1, "rotor_speeds"));
          },
          py::arg("rotor_speeds"))
      .def("__repr__", [](const model::Command& c) {
        if (c.kind == model::Command::Kind::kRotorSpeeds) {
          return "Command.speeds(" + repr_vector(Eigen::VectorXd(c.rotor_speeds)) + ")";
        }
        return "Command.thrust_moment(" + repr_number(c.thrust) + ", " + repr_vector(c.moment_B) +
               ")";
      });
  array_member(command, "moment_B", &model::Command::moment_B, "N m, body frame (thrust_moment)");
  array_member(command, "rotor_speeds", &model::Command::rotor_speeds, "rad/s (rotor_speeds)");
  m.def(
      "rotor_speed_setpoints",
      [](const Vehicle& v, const model::Command& c) {
        check_command(v, c, "command");
        return rotor_array(model::rotor_speed_setpoints(v, c));
      },
      py::arg("vehicle"), py::arg("command"),
      "Rotor speed set-points (rad/s): a thrust/moment command through the saturating mixer, "
      "rotor speeds clamped to each rotor's range");

  py::class_<model::Disturbance> disturbance(
      m, "Disturbance", "External force (world frame, N) and torque (body frame, N m)");
  disturbance.def(py::init([](const py::object& f, const py::object& t) {
                    return model::Disturbance{vector3(f, "force_W"), vector3(t, "torque_B")};
                  }),
                  py::kw_only(), py::arg("force_W") = py::make_tuple(0.0, 0.0, 0.0),
                  py::arg("torque_B") = py::make_tuple(0.0, 0.0, 0.0));
  array_member(disturbance, "force_W", &model::Disturbance::force_W, "N, world frame");
  array_member(disturbance, "torque_B", &model::Disturbance::torque_B, "N m, body frame");

  py::class_<model::Integrator>(
      m, "Integrator",
      "Fixed-step RK4 for one vehicle (R kept on SO(3), motor lag integrated exactly).")
      .def(py::init([](Vehicle v, double dt) {
             if (!(dt > 0.0) || !std::isfinite(dt))
               throw InputError("dt", "must be positive and finite");
             return model::Integrator(std::move(v), dt);
           }),
           py::arg("vehicle"), py::arg("dt"))
      .def_property_readonly("dt", &model::Integrator::dt, "s")
      .def_property_readonly("vehicle", &model::Integrator::vehicle)
      .def(
          "step",
          [](const model::Integrator& in, const model::State& s, const model::Command& c,
             const std::optional<model::Disturbance>& d) {
            check_state(in.vehicle(), s, "state");
            check_command(in.vehicle(), c, "command");
            const model::RotorSpeedCommand w{model::rotor_speed_setpoints(in.vehicle(), c)};
            return in.step(s, w, d.value_or(model::Disturbance{}));
          },
          py::arg("state"), py::arg("command"), py::arg("disturbance") = py::none(),
          "The state one step dt later, the command's rotor speed set-points (saturated as "
          "rotor_speed_setpoints does) held over the step")
      .def("__repr__", [](const model::Integrator& in) {
        return "<flatflight.Integrator '" + in.vehicle().name() + "', dt=" + repr_number(in.dt()) +
               " s>";
      });

  m.def(
      "rigid_body_derivative",
      [](const Vehicle& v, const model::State& s, const std::optional<model::Disturbance>& d) {
        check_state(v, s, "state");
        const model::RigidBodyDerivative r =
            model::rigid_body_derivative(v, s, s.rotor_speeds, d.value_or(model::Disturbance{}));
        py::dict out;
        out["velocity"] = vector_array(Eigen::VectorXd(r.velocity));
        out["acceleration"] = vector_array(Eigen::VectorXd(r.acceleration));
        out["R_dot"] = matrix_array(Eigen::MatrixXd(r.R_dot));
        out["omega_dot"] = vector_array(Eigen::VectorXd(r.omega_dot));
        return out;
      },
      py::arg("vehicle"), py::arg("state"), py::arg("disturbance") = py::none(),
      "Newton-Euler derivative at a state whose rotors spin at state.rotor_speeds: dict of "
      "velocity, acceleration (world), R_dot, omega_dot (body)");
  m.def(
      "apply_impulse",
      [](const Vehicle& v, model::State& s, const py::object& linear, const py::object& angular) {
        check_state(v, s, "state");
        model::apply_impulse(v, s, vector3(linear, "linear_impulse_W"),
                             vector3(angular, "angular_impulse_B"));
      },
      py::arg("vehicle"), py::arg("state"), py::arg("linear_impulse_W"),
      py::arg("angular_impulse_B"),
      "Changes state in place: v += J_lin / m, omega += J^-1 L (N s world, N m s body)");
  m.def(
      "angular_momentum_W",
      [](const Vehicle& v, const model::State& s) {
        return vector_array(Eigen::VectorXd(model::angular_momentum_W(v, s)));
      },
      py::arg("vehicle"), py::arg("state"), "R J omega, N m s, world frame");
  m.def("rotational_kinetic_energy", &model::rotational_kinetic_energy, py::arg("vehicle"),
        py::arg("state"), "1/2 omega^T J omega, J");

  py::class_<model::PlanarParams>(m, "PlanarParams", "The planar (y-z) quadrotor")
      .def(py::init([](double mass, double inertia_xx, double gravity) {
             model::PlanarParams p{mass, inertia_xx, gravity};
             model::validate(p);
             return p;
           }),
           py::kw_only(), py::arg("mass"), py::arg("inertia_xx"), py::arg("gravity") = 9.81)
      .def_readonly("mass", &model::PlanarParams::mass, "kg")
      .def_readonly("inertia_xx", &model::PlanarParams::inertia_xx, "kg m^2")
      .def_readonly("gravity", &model::PlanarParams::gravity, "m/s^2")
      .def("__repr__", [](const model::PlanarParams& p) {
        return "PlanarParams(mass=" + repr_number(p.mass) +
               ", inertia_xx=" + repr_number(p.inertia_xx) + ", gravity=" + repr_number(p.gravity) +
               ")";
      });
  py::class_<model::PlanarState>(m, "PlanarState", "y, z (m), phi (rad) and their rates")
      .def(py::init([](double y, double z, double phi, double y_dot, double z_dot, double phi_dot) {
             return model::PlanarState{y, z, phi, y_dot, z_dot, phi_dot};
           }),
           py::kw_only(), py::arg("y") = 0.0, py::arg("z") = 0.0, py::arg("phi") = 0.0,
           py::arg("y_dot") = 0.0, py::arg("z_dot") = 0.0, py::arg("phi_dot") = 0.0)
      .def_readwrite("y", &model::PlanarState::y)
      .def_readwrite("z", &model::PlanarState::z)
      .def_readwrite("phi", &model::PlanarState::phi)
      .def_readwrite("y_dot", &model::PlanarState::y_dot)
      .def_readwrite("z_dot", &model::PlanarState::z_dot)
      .def_readwrite("phi_dot", &model::PlanarState::phi_dot)
      .def("__repr__", [](const model::PlanarState& s) {
        return "PlanarState(y=" + repr_number(s.y) + ", z=" + repr_number(s.z) +
               ", phi=" + repr_number(s.phi) + ", y_dot=" + repr_number(s.y_dot) +
               ", z_dot=" + repr_number(s.z_dot) + ", phi_dot=" + repr_number(s.phi_dot) + ")";
      });
  m.def(
      "planar_step_rk4",
      [](const model::PlanarParams& p, const model::PlanarState& s, double u1, double u2,
         double dt) {
        if (!(dt > 0.0) || !std::isfinite(dt))
          throw InputError("dt", "must be positive and finite");
        return model::planar_step_rk4(p, s, {u1, u2}, dt);
      },
      py::arg("params"), py::arg("state"), py::arg("u1"), py::arg("u2"), py::arg("dt"),
      "One RK4 step of y'' = -(u1/m) sin phi, z'' = (u1/m) cos phi - g, Ixx phi'' = u2");
}

}  // namespace flatflight::python

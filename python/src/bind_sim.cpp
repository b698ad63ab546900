// sim/: flying a trajectory (fly, FlightSettings, FlightResult), the general simulator
// (agents, impulses, collisions), logs as numpy structured arrays or dicts of columns, and the
// Monte Carlo basin study.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/flight_files.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/sim/flight.hpp"
#include "flatflight/sim/monte_carlo.hpp"
#include "flatflight/sim/simulator.hpp"

namespace flatflight::python {

namespace {

// ---- logs ---------------------------------------------------------------------------------

std::vector<std::string> log_columns(const sim::Log& log) {
  std::vector<std::string> names;
  const std::string header = io::log_csv_header(log);
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    names.push_back(header.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

// The log as an (n, columns) table in log.csv's column order and values: the quaternion kept
// in one hemisphere from sample to sample, as io::log_to_csv writes it (a test compares the
// two bit for bit).
Array log_table(const sim::Log& log) {
  const auto n = static_cast<py::ssize_t>(log.samples.size());
  const py::ssize_t nr = log.rotor_count;
  const auto nd = static_cast<py::ssize_t>(log.diagnostic_names.size());
  const py::ssize_t width = 18 + 2 * nr + nd;
  Array out = new_array({n, width});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    Eigen::Vector4d previous(1.0, 0.0, 0.0, 0.0);
    for (py::ssize_t k = 0; k < n; ++k) {
      const sim::LogSample& s = log.samples[static_cast<std::size_t>(k)];
      Eigen::Vector4d q = math::quaternion_wxyz_from_rotation(s.state.R_WB);
      if (k > 0 && q.dot(previous) < 0.0) q = -q;
      previous = q;
      double* row = o + k * width;
      *row++ = s.t;
      for (int i = 0; i < 3; ++i) *row++ = s.state.position[i];
      for (int i = 0; i < 3; ++i) *row++ = s.state.velocity[i];
      for (int i = 0; i < 4; ++i) *row++ = q[i];
      for (int i = 0; i < 3; ++i) *row++ = s.state.omega_B[i];
      for (int i = 0; i < 4; ++i) *row++ = s.wrench[i];
      for (py::ssize_t i = 0; i < nr; ++i) *row++ = s.state.rotor_speeds[i];
      for (py::ssize_t i = 0; i < nr; ++i) *row++ = s.rotor_setpoints[i];
      for (py::ssize_t i = 0; i < nd; ++i) {
        *row++ = log.diagnostics[static_cast<std::size_t>(k * nd + i)];
      }
    }
  }
  return out;
}

py::object log_numpy(const sim::Log& log) {
  const Array table = log_table(log);
  py::list fields;
  for (const std::string& name : log_columns(log)) fields.append(py::make_tuple(name, "<f8"));
  const py::object dtype = py::module_::import("numpy").attr("dtype")(fields);
  return table.attr("view")(dtype).attr("reshape")(table.shape(0));
}

// Columns [a, b) of the table as their own contiguous array: (n,) for one, (n, b - a) else.
py::object table_columns(const Array& table, py::ssize_t a, py::ssize_t b, bool squeeze) {
  const py::ssize_t n = table.shape(0), w = table.shape(1);
  Array out = squeeze ? new_array({n}) : new_array({n, b - a});
  double* o = out.mutable_data();
  const double* t = table.data();
  for (py::ssize_t k = 0; k < n; ++k)
    for (py::ssize_t j = a; j < b; ++j) *o++ = t[k * w + j];
  return out;
}

py::dict log_dict(const sim::Log& log) {
  const Array table = log_table(log);
  const py::ssize_t nr = log.rotor_count;
  py::dict d;
  d["t"] = table_columns(table, 0, 1, true);
  d["position"] = table_columns(table, 1, 4, false);
  d["velocity"] = table_columns(table, 4, 7, false);
  d["quaternion_wxyz"] = table_columns(table, 7, 11, false);
  d["omega_B"] = table_columns(table, 11, 14, false);
  d["thrust"] = table_columns(table, 14, 15, true);
  d["moment_B"] = table_columns(table, 15, 18, false);
  d["rotor_speeds"] = table_columns(table, 18, 18 + nr, false);
  d["rotor_setpoints"] = table_columns(table, 18 + nr, 18 + 2 * nr, false);
  Array R = new_array({static_cast<py::ssize_t>(log.samples.size()), 3, 3});
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    put_matrix(log.samples[k].state.R_WB, R.mutable_data() + 9 * k);
  }
  d["R_WB"] = R;
  for (std::size_t j = 0; j < log.diagnostic_names.size(); ++j) {
    const auto c = 18 + 2 * nr + static_cast<py::ssize_t>(j);
    d[py::str(log.diagnostic_names[j])] = table_columns(table, c, c + 1, true);
  }
  return d;
}

// ---- flights ------------------------------------------------------------------------------

py::dict metrics_dict(const sim::FlightMetrics& m) {
  py::dict d;
  d["duration"] = m.duration;
  d["max_speed"] = m.max_speed;
  d["max_acceleration"] = m.max_acceleration;
  d["rms_position_error"] = m.rms_position_error;
  d["max_position_error"] = m.max_position_error;
  d["max_position_error_time"] = m.max_position_error_time;
  d["final_position_error"] = m.final_position_error;
  d["max_tilt"] = m.max_tilt;
  return d;
}

sim::FlightResult fly(const model::Vehicle& vehicle, const trajectory::PiecewisePolynomial& traj,
                      const std::optional<sim::FlightSettings>& settings,
                      const std::optional<std::string>& controller,
                      std::optional<bool> feed_forward, std::optional<bool> motor_lag_compensation,
                      std::optional<double> control_rate, std::optional<double> physics_dt,
                      std::optional<double> log_rate, std::optional<double> settle,
                      const std::optional<model::State>& initial) {
  sim::FlightSettings s = settings.value_or(sim::FlightSettings{});
  if (controller) s.controller = sim::controller_kind_from_name(*controller);
  if (feed_forward) s.geometric_options.feed_forward = *feed_forward;
  if (motor_lag_compensation) s.motor_lag_compensation = *motor_lag_compensation;
  if (control_rate) s.control_rate = *control_rate;
  if (physics_dt) s.physics_dt = *physics_dt;
  if (log_rate) s.log_rate = *log_rate;
  if (settle) s.settle = *settle;
  if (initial) s.initial = *initial;
  if (s.initial) check_state(vehicle, *s.initial, "initial");
  py::gil_scoped_release release;
  return sim::fly(vehicle, traj, s);
}

// ---- agents -------------------------------------------------------------------------------

sim::Agent make_agent(const model::Vehicle& vehicle, const ControllerHandle* controller,
                      const py::object& reference, const std::optional<model::State>& initial,
                      double control_rate, const py::object& disturbance,
                      const std::shared_ptr<control::Sequencer>& sequencer) {
  if (!controller && !sequencer) {
    throw InputError("controller", "an agent needs a controller or a sequencer");
  }
  // With a sequencer the agent's own controller is unused; it still needs one.
  sim::Agent a{vehicle,
               model::State{},
               controller
                   ? controller->controller
                   : control::AnyController(control::RotorSpeedHold(vehicle.hover_rotor_speeds())),
               reference_function(reference, vehicle, "reference"),
               control_rate,
               {},
               {},
               {},
               sequencer};
  if (initial) {
    check_state(vehicle, *initial, "initial");
    a.initial = *initial;
  } else {
    // At rest, level, rotors at hover, where the reference starts.
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    if (a.reference) start = a.reference(0.0).flat.position;
    a.initial = model::hover_state(vehicle, start);
  }
  if (py::isinstance<model::Disturbance>(disturbance)) {
    a.disturbance = [d = disturbance.cast<model::Disturbance>()](double, const model::State&) {
      return d;
    };
  } else if (!disturbance.is_none()) {
    if (!PyCallable_Check(disturbance.ptr())) {
      throw InputError("disturbance",
                       "must be None, a Disturbance or a callable (t, state) -> Disturbance");
    }
    a.disturbance = [fn = PyObjectRef(disturbance)](double t, const model::State& s) {
      py::gil_scoped_acquire gil;
      py::object r = (*fn.object)(t, s);
      if (!py::isinstance<model::Disturbance>(r)) {
        throw InputError("disturbance", "the callable must return a flatflight.Disturbance");
      }
      return r.cast<model::Disturbance>();
    };
  }
  return a;
}

py::list logs_of(const sim::Result& r, const py::object& owner) {
  py::list out;
  for (const sim::Log& log : r.logs) {
    out.append(py::cast(&log, py::return_value_policy::reference_internal, owner));
  }
  return out;
}

// ---- Monte Carlo --------------------------------------------------------------------------

struct TrialOutcomes {
  std::vector<sim::TrialOutcome> outcomes;
  double max_body_rate = 0.0;
};

py::dict outcomes_dict(const TrialOutcomes& t) {
  const auto n = static_cast<py::ssize_t>(t.outcomes.size());
  Columns c(n, false);
  double* angle = nullptr;
  c.add("angle", angle);
  double* omega = nullptr;
  c.add("omega_norm", omega);
  bool* converged = nullptr;
  c.add("converged", converged);
  bool* diverged = nullptr;
  c.add("diverged", diverged);
  double* final_attitude = nullptr;
  c.add("final_attitude_error", final_attitude);
  double* final_position = nullptr;
  c.add("final_position_error", final_position);
  double* psi = nullptr;
  c.add("psi", psi);
  double* e_omega = nullptr;
  c.add("e_omega_squared", e_omega);
  bool* tracking = nullptr;
  c.add("tracking_guaranteed", tracking);
  bool* attitude = nullptr;
  c.add("attitude_guaranteed", attitude);
  double* tracking_rate = nullptr;
  c.add("tracking_rate_margin", tracking_rate);
  double* attitude_rate = nullptr;
  c.add("attitude_rate_margin", attitude_rate);
  double* tracking_energy = nullptr;
  c.add("tracking_energy_margin", tracking_energy);
  double* attitude_energy = nullptr;
  c.add("attitude_energy_margin", attitude_energy);
  c.allocate();
  for (py::ssize_t k = 0; k < n; ++k) {
    const sim::TrialOutcome& o = t.outcomes[static_cast<std::size_t>(k)];
    angle[k] = o.angle;
    omega[k] = o.omega_norm;
    converged[k] = o.converged;
    diverged[k] = o.diverged;
    final_attitude[k] = o.final_attitude_error;
    final_position[k] = o.final_position_error;
    psi[k] = o.margins.psi;
    e_omega[k] = o.margins.e_omega_squared;
    tracking[k] = o.margins.tracking_guaranteed;
    attitude[k] = o.margins.attitude_guaranteed;
    tracking_rate[k] = o.margins.tracking_rate_margin;
    attitude_rate[k] = o.margins.attitude_rate_margin;
    tracking_energy[k] = o.margins.tracking_energy_margin;
    attitude_energy[k] = o.margins.attitude_energy_margin;
  }
  return c.finish();
}

py::dict bins_dict(const std::vector<sim::BinnedFraction>& bins) {
  Columns c(static_cast<py::ssize_t>(bins.size()), false);
  double* lower = nullptr;
  c.add("lower", lower);
  double* upper = nullptr;
  c.add("upper", upper);
  double* trials = nullptr;
  c.add("trials", trials);
  double* converged = nullptr;
  c.add("converged", converged);
  double* fraction = nullptr;
  c.add("fraction", fraction);
  c.allocate();
  for (std::size_t i = 0; i < bins.size(); ++i) {
    lower[i] = bins[i].lower;
    upper[i] = bins[i].upper;
    trials[i] = static_cast<double>(bins[i].trials);
    converged[i] = static_cast<double>(bins[i].converged);
    fraction[i] = bins[i].fraction();
  }
  return c.finish();
}

std::vector<sim::TrialInitial> initial_conditions(const py::dict& d, long trials) {
  if (!d.contains("R_WB") || !d.contains("omega_B")) {
    throw InputError("initial", "needs R_WB (n, 3, 3) and omega_B (n, 3)");
  }
  const Array R = checked_array(d["R_WB"], {-1, 3, 3}, "initial.R_WB");
  const Array w = checked_array(d["omega_B"], {R.shape(0), 3}, "initial.omega_B");
  if (R.shape(0) < 1) throw InputError("initial", "holds no trials");
  (void)trials;
  std::vector<sim::TrialInitial> out(static_cast<std::size_t>(R.shape(0)));
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].R_WB = get_matrix(R.data() + 9 * k);
    out[k].omega_B = Eigen::Vector3d(w.data() + 3 * k);
  }
  return out;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<sim::Log>(m, "Log",
                       "One vehicle's simulation log: samples at the log rate, SI units, "
                       "quaternions (w, x, y, z). to_numpy(): a structured array with log.csv's "
                       "columns; to_dict(): a dict of arrays.")
      .def_readonly("vehicle_name", &sim::Log::vehicle_name)
      .def_readonly("rotor_count", &sim::Log::rotor_count)
      .def_readonly("diagnostic_names", &sim::Log::diagnostic_names)
      .def("__len__", [](const sim::Log& l) { return l.samples.size(); })
      .def_property_readonly("columns", &log_columns, "log.csv's column names")
      .def("to_numpy", &log_numpy,
           "Structured array (n,) with fields t, x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, "
           "thrust, mx, my, mz, w1..wN, w1_cmd..wN_cmd, then the diagnostics (all float64), "
           "equal to the numbers of log.csv")
      .def("to_dict", &log_dict,
           "Dict of t (n,), position, velocity (n, 3), R_WB (n, 3, 3), quaternion_wxyz (n, 4), "
           "omega_B (n, 3), thrust (n,), moment_B (n, 3), rotor_speeds, rotor_setpoints (n, "
           "rotors), and each diagnostic (n,)")
      .def("to_csv", &io::log_to_csv, "log.csv's text")
      .def(
          "write_csv",
          [](const sim::Log& l, const std::filesystem::path& path) { io::write_log_csv(path, l); },
          py::arg("path"), "Writes log.csv atomically")
      .def("__repr__", [](const sim::Log& l) {
        return "<flatflight.Log '" + l.vehicle_name + "', " + std::to_string(l.samples.size()) +
               " samples>";
      });

  py::class_<sim::Contact>(m, "Contact",
                           "One contact event: a pair exchanging impulses over consecutive "
                           "physics steps (docs/simulation.md)")
      .def_readonly("time", &sim::Contact::time, "s, the first step with an impulse")
      .def_readonly("end_time", &sim::Contact::end_time, "s, the last step with an impulse")
      .def_readonly("a", &sim::Contact::a, "agent index, or -1 for the ground")
      .def_readonly("b", &sim::Contact::b, "agent index (a < b)")
      .def_readonly("point_W", &sim::Contact::point_W, "m, world frame, first step")
      .def_readonly("normal_W", &sim::Contact::normal_W, "from a to b, first step")
      .def_readonly("impulse_W", &sim::Contact::impulse_W, "N s on b over the event")
      .def_readonly("relative_speed", &sim::Contact::relative_speed,
                    "m/s, normal closing speed before the first impulse")
      .def_readonly("steps", &sim::Contact::steps)
      .def_readonly("points", &sim::Contact::points)
      .def("__repr__", [](const sim::Contact& c) {
        return "<flatflight.Contact " + std::to_string(c.a) + "-" + std::to_string(c.b) +
               " at t=" + std::to_string(c.time) + " s>";
      });
  py::class_<sim::Result>(m, "SimulationResult")
      .def_property_readonly(
          "logs", [](py::object self) { return logs_of(self.cast<const sim::Result&>(), self); },
          "One Log per agent")
      .def_readonly("contacts", &sim::Result::contacts, "contact events in the order they began")
      .def_readonly("final_states", &sim::Result::final_states)
      .def_readonly("diverged", &sim::Result::diverged)
      .def_readonly("divergence_time", &sim::Result::divergence_time)
      .def_readonly("message", &sim::Result::message, "why it stopped early, or empty")
      .def("__repr__", [](const sim::Result& r) {
        return "<flatflight.SimulationResult " + std::to_string(r.logs.size()) + " vehicles" +
               (r.diverged ? ", diverged: " + r.message : std::string()) + ">";
      });

  py::class_<flatness::FeasibilityOptions>(m, "FeasibilityOptions")
      .def(py::init([](double time_resolution, double tolerance, bool stop_at_first,
                       long max_enclosures) {
             flatness::FeasibilityOptions o;
             o.time_resolution = time_resolution;
             o.tolerance = tolerance;
             o.stop_at_first = stop_at_first;
             o.max_enclosures = max_enclosures;
             return o;
           }),
           py::kw_only(), py::arg("time_resolution") = 1e-3, py::arg("tolerance") = 1e-9,
           py::arg("stop_at_first") = true, py::arg("max_enclosures") = 20'000'000)
      .def_readwrite("time_resolution", &flatness::FeasibilityOptions::time_resolution, "s")
      .def_readwrite("tolerance", &flatness::FeasibilityOptions::tolerance)
      .def_readwrite("stop_at_first", &flatness::FeasibilityOptions::stop_at_first)
      .def_readwrite("max_enclosures", &flatness::FeasibilityOptions::max_enclosures);

  py::class_<sim::FlightSettings>(
      m, "FlightSettings",
      "How a trajectory is flown (the defaults `flatflight fly` uses): controller 'geometric' "
      "or 'hover', gains and options, motor-lag compensation, control rate (Hz), physics step "
      "(s), log rate (Hz), settle time (s), initial state (None: at rest at the start)")
      .def(py::init<>())
      .def_property(
          "controller",
          [](const sim::FlightSettings& s) { return std::string(sim::to_string(s.controller)); },
          [](sim::FlightSettings& s, const std::string& name) {
            s.controller = sim::controller_kind_from_name(name);
          },
          "'geometric' or 'hover'")
      .def_readwrite("geometric_gains", &sim::FlightSettings::geometric_gains)
      .def_readwrite("geometric_options", &sim::FlightSettings::geometric_options)
      .def_readwrite("hover_gains", &sim::FlightSettings::hover_gains)
      .def_readwrite("motor_lag_compensation", &sim::FlightSettings::motor_lag_compensation)
      .def_readwrite("control_rate", &sim::FlightSettings::control_rate, "Hz")
      .def_readwrite("physics_dt", &sim::FlightSettings::physics_dt, "s")
      .def_readwrite("log_rate", &sim::FlightSettings::log_rate, "Hz")
      .def_readwrite("settle", &sim::FlightSettings::settle, "s flown after the end")
      .def_readwrite("initial", &sim::FlightSettings::initial, "State or None")
      .def_readwrite("feasibility", &sim::FlightSettings::feasibility)
      .def("validate", [](const sim::FlightSettings& s) { sim::validate(s); })
      .def("__repr__", [](const sim::FlightSettings& s) {
        return std::string("FlightSettings(controller='") + sim::to_string(s.controller) +
               "', feed_forward=" + (s.geometric_options.feed_forward ? "True" : "False") +
               ", motor_lag_compensation=" + (s.motor_lag_compensation ? "True" : "False") +
               ", control_rate=" + repr_number(s.control_rate) +
               ", physics_dt=" + repr_number(s.physics_dt) +
               ", log_rate=" + repr_number(s.log_rate) + ", settle=" + repr_number(s.settle) + ")";
      });

  py::class_<sim::FlightMetrics>(m, "FlightMetrics", "What a flight measured (m, m/s, rad)")
      .def_readonly("duration", &sim::FlightMetrics::duration)
      .def_readonly("max_speed", &sim::FlightMetrics::max_speed)
      .def_readonly("max_acceleration", &sim::FlightMetrics::max_acceleration)
      .def_readonly("rms_position_error", &sim::FlightMetrics::rms_position_error)
      .def_readonly("max_position_error", &sim::FlightMetrics::max_position_error)
      .def_readonly("max_position_error_time", &sim::FlightMetrics::max_position_error_time)
      .def_readonly("final_position_error", &sim::FlightMetrics::final_position_error)
      .def_readonly("max_tilt", &sim::FlightMetrics::max_tilt)
      .def("to_dict", &metrics_dict)
      .def("__repr__", [](const sim::FlightMetrics& f) {
        return "FlightMetrics(rms_position_error=" + repr_number(f.rms_position_error) +
               ", max_position_error=" + repr_number(f.max_position_error) +
               ", final_position_error=" + repr_number(f.final_position_error) +
               ", max_tilt=" + repr_number(f.max_tilt) + ")";
      });

  py::class_<sim::FlightResult>(
      m, "FlightResult", "A flown trajectory: feasibility, the simulation and its log, metrics")
      .def_readonly("vehicle", &sim::FlightResult::vehicle, "the vehicle's name")
      .def_readonly("settings", &sim::FlightResult::settings)
      .def_readonly("trajectory", &sim::FlightResult::trajectory)
      .def_readonly("feasibility", &sim::FlightResult::feasibility)
      .def_readonly("simulation", &sim::FlightResult::simulation)
      .def_readonly("metrics", &sim::FlightResult::metrics)
      .def_property_readonly(
          "log", [](const sim::FlightResult& r) -> const sim::Log& { return r.log(); },
          py::return_value_policy::reference_internal,
          "Diagnostics x_ref, y_ref, z_ref, yaw_ref, position_error (m), attitude_error (rad)")
      .def_property_readonly("diverged", &sim::FlightResult::diverged)
      .def(
          "summary",
          [](const sim::FlightResult& r, const std::string& source) {
            return py::module_::import("json").attr("loads")(io::flight_summary_json(r, source));
          },
          py::arg("source") = "", "summary.json as a dict")
      .def(
          "summary_json",
          [](const sim::FlightResult& r, const std::string& source) {
            return io::flight_summary_json(r, source);
          },
          py::arg("source") = "", "summary.json's text")
      .def(
          "write",
          [](const sim::FlightResult& r, const std::filesystem::path& dir,
             const std::string& source) {
            const io::FlightFiles f = io::write_flight(dir, r, source);
            py::dict d;
            d["trajectory"] = f.trajectory;
            d["log"] = f.log;
            d["summary"] = f.summary;
            return d;
          },
          py::arg("dir"), py::arg("source") = "",
          "Writes dir/trajectory.json, log.csv, summary.json as `flatflight fly` does (each "
          "atomically); returns their paths")
      .def("__repr__", [](const sim::FlightResult& r) {
        return "<flatflight.FlightResult '" + r.vehicle + "', " +
               (r.feasibility.feasible ? "feasible" : "infeasible") + ", RMS position error " +
               repr_number(r.metrics.rms_position_error) + " m" +
               (r.diverged() ? ", diverged" : "") + ">";
      });

  m.def("fly", &fly, py::arg("vehicle"), py::arg("trajectory"), py::arg("settings") = py::none(),
        py::kw_only(), py::arg("controller") = py::none(), py::arg("feed_forward") = py::none(),
        py::arg("motor_lag_compensation") = py::none(), py::arg("control_rate") = py::none(),
        py::arg("physics_dt") = py::none(), py::arg("log_rate") = py::none(),
        py::arg("settle") = py::none(), py::arg("initial") = py::none(),
        "The main job's last stage, as `flatflight fly`: check the trajectory (3-D or 4-D) "
        "against the vehicle's limits, fly it under the geometric (or hover) controller with the "
        "flatness feed-forward, hold the end for `settle` s. Keywords override `settings` "
        "(default FlightSettings()). An infeasible trajectory is flown anyway; divergence is "
        "reported, not raised.");

  py::class_<sim::Agent>(m, "Agent", "One simulated vehicle")
      .def(py::init([](const model::Vehicle& v, const ControllerHandle* controller,
                       const py::object& reference, const std::optional<model::State>& initial,
                       double control_rate, const py::object& disturbance,
                       const std::shared_ptr<control::Sequencer>& sequencer) {
             return make_agent(v, controller, reference, initial, control_rate, disturbance,
                               sequencer);
           }),
           py::arg("vehicle"), py::kw_only(), py::arg("controller") = py::none(),
           py::arg("reference") = py::none(), py::arg("initial") = py::none(),
           py::arg("control_rate") = sim::kDefaultControlRate, py::arg("disturbance") = py::none(),
           py::arg("sequencer") = py::none(),
           "controller: any Controller (or a Sequencer instead); reference: None (hold the "
           "start), a Reference, a Trajectory or a callable t -> Reference; initial: a State "
           "(default at rest, level, rotors at hover, where the reference starts); "
           "disturbance: a Disturbance or a callable (t, state) -> Disturbance")
      .def_readonly("vehicle", &sim::Agent::vehicle)
      .def_readonly("initial", &sim::Agent::initial)
      .def_readonly("control_rate", &sim::Agent::control_rate);

  py::class_<sim::Impulse>(m, "Impulse", "A collision-like impulse on one agent")
      .def(
          py::init([](double time, int agent, const py::object& linear, const py::object& angular) {
            return sim::Impulse{time, agent, vector3(linear, "linear_W"),
                                vector3(angular, "angular_B")};
          }),
          py::kw_only(), py::arg("time"), py::arg("agent") = 0,
          py::arg("linear_W") = py::make_tuple(0.0, 0.0, 0.0),
          py::arg("angular_B") = py::make_tuple(0.0, 0.0, 0.0), "N s (world), N m s (body)")
      .def_readonly("time", &sim::Impulse::time)
      .def_readonly("agent", &sim::Impulse::agent);

  m.def(
      "simulate",
      [](const std::vector<sim::Agent>& agents, double duration, double physics_dt, double log_rate,
         const std::vector<sim::Impulse>& impulses, bool collisions, double restitution,
         double max_position, double max_speed, double max_body_rate) {
        sim::Options o;
        o.duration = duration;
        o.physics_dt = physics_dt;
        o.log_rate = log_rate;
        o.impulses = impulses;
        o.collisions = collisions;
        o.restitution = restitution;
        o.max_position = max_position;
        o.max_speed = max_speed;
        o.max_body_rate = max_body_rate;
        for (const double v : {duration, physics_dt, log_rate, restitution})
          require_finite(v, "options");
        py::gil_scoped_release release;
        return sim::simulate(agents, o);
      },
      py::arg("agents"), py::kw_only(), py::arg("duration") = 1.0,
      py::arg("physics_dt") = sim::kDefaultPhysicsDt, py::arg("log_rate") = sim::kDefaultLogRate,
      py::arg("impulses") = std::vector<sim::Impulse>{}, py::arg("collisions") = true,
      py::arg("restitution") = 0.5, py::arg("max_position") = 1e4, py::arg("max_speed") = 1e3,
      py::arg("max_body_rate") = 1e4,
      "Simulate agents together (physics at physics_dt, each controller at its rate with a "
      "zero-order hold, rigid-body contact between the airframes and with the ground, impulses); "
      "divergence stops the run and is reported");

  // Monte Carlo.
  py::class_<sim::ConvergenceCriterion>(
      m, "ConvergenceCriterion",
      "Converged: in the last `window` s every control step is within attitude (rad), "
      "body_rate (rad/s), speed (m/s), position (m) of hover")
      .def(py::init(
               [](double attitude, double body_rate, double speed, double position, double window) {
                 return sim::ConvergenceCriterion{attitude, body_rate, speed, position, window};
               }),
           py::kw_only(), py::arg("attitude") = 0.05, py::arg("body_rate") = 0.1,
           py::arg("speed") = 0.1, py::arg("position") = 0.1, py::arg("window") = 0.5)
      .def_readwrite("attitude", &sim::ConvergenceCriterion::attitude)
      .def_readwrite("body_rate", &sim::ConvergenceCriterion::body_rate)
      .def_readwrite("speed", &sim::ConvergenceCriterion::speed)
      .def_readwrite("position", &sim::ConvergenceCriterion::position)
      .def_readwrite("window", &sim::ConvergenceCriterion::window);
  py::class_<sim::MonteCarloOptions>(
      m, "MonteCarloOptions",
      "A basin study: trials from hover with uniform attitudes on SO(3) and |omega(0)| ~ U[0, "
      "max_body_rate]; deterministic for options.seed, whatever the thread count")
      .def(py::init([](long trials, std::uint64_t seed, int threads, double max_body_rate,
                       double duration, double control_rate, double physics_dt,
                       const std::optional<sim::ConvergenceCriterion>& criterion) {
             sim::MonteCarloOptions o;
             o.trials = trials;
             o.seed = seed;
             o.threads = threads;
             o.max_body_rate = max_body_rate;
             o.duration = duration;
             o.control_rate = control_rate;
             o.physics_dt = physics_dt;
             if (criterion) o.criterion = *criterion;
             sim::validate(o);
             return o;
           }),
           py::kw_only(), py::arg("trials") = 1000, py::arg("seed") = 1, py::arg("threads") = 0,
           py::arg("max_body_rate") = 20.0, py::arg("duration") = 5.0,
           py::arg("control_rate") = 500.0, py::arg("physics_dt") = 5e-4,
           py::arg("criterion") = py::none())
      .def_readwrite("trials", &sim::MonteCarloOptions::trials)
      .def_readwrite("seed", &sim::MonteCarloOptions::seed)
      .def_readwrite("threads", &sim::MonteCarloOptions::threads, "0: all cores")
      .def_readwrite("max_body_rate", &sim::MonteCarloOptions::max_body_rate, "rad/s")
      .def_readwrite("duration", &sim::MonteCarloOptions::duration, "s per trial")
      .def_readwrite("control_rate", &sim::MonteCarloOptions::control_rate, "Hz")
      .def_readwrite("physics_dt", &sim::MonteCarloOptions::physics_dt, "s")
      .def_readwrite("criterion", &sim::MonteCarloOptions::criterion)
      .def_readwrite("max_position_error", &sim::MonteCarloOptions::max_position_error)
      .def_readwrite("max_body_rate_bound", &sim::MonteCarloOptions::max_body_rate_bound);
  m.def(
      "sample_initial_conditions",
      [](const sim::MonteCarloOptions& o) {
        sim::validate(o);
        const auto initial = sim::sample_initial_conditions(o);
        Array R = new_array({static_cast<py::ssize_t>(initial.size()), 3, 3});
        Array w = new_array({static_cast<py::ssize_t>(initial.size()), 3});
        for (std::size_t k = 0; k < initial.size(); ++k) {
          put_matrix(initial[k].R_WB, R.mutable_data() + 9 * k);
          for (int i = 0; i < 3; ++i)
            w.mutable_data()[3 * k + static_cast<std::size_t>(i)] = initial[k].omega_B[i];
        }
        py::dict d;
        d["R_WB"] = R;
        d["omega_B"] = w;
        return d;
      },
      py::arg("options"),
      "The trials' initial R_WB (n, 3, 3) and omega_B (n, 3), drawn from options.seed");

  py::class_<TrialOutcomes>(m, "TrialOutcomes", "The outcomes of a basin study, one per trial")
      .def("__len__", [](const TrialOutcomes& t) { return t.outcomes.size(); })
      .def("to_dict", &outcomes_dict,
           "Columns (n,): angle (rad), omega_norm (rad/s), converged, diverged, "
           "final_attitude_error, final_position_error, psi, e_omega_squared, "
           "tracking_guaranteed, attitude_guaranteed, tracking_rate_margin, "
           "attitude_rate_margin, tracking_energy_margin, attitude_energy_margin")
      .def("counts",
           [](const TrialOutcomes& t) {
             const sim::BasinCounts c = sim::count(t.outcomes);
             py::dict d;
             d["trials"] = c.trials;
             d["converged"] = c.converged;
             d["diverged"] = c.diverged;
             d["tracking_guaranteed"] = c.tracking_guaranteed;
             d["attitude_guaranteed"] = c.attitude_guaranteed;
             d["tracking_counterexamples"] = c.tracking_counterexamples;
             d["attitude_counterexamples"] = c.attitude_counterexamples;
             d["energy_tracking_guaranteed"] = c.energy_tracking_guaranteed;
             d["energy_tracking_counterexamples"] = c.energy_tracking_counterexamples;
             d["smallest_failed_angle"] = c.smallest_failed_angle;
             return d;
           })
      .def(
          "fraction_by_angle",
          [](const TrialOutcomes& t, int bins) {
            return bins_dict(sim::fraction_by_angle(t.outcomes, bins));
          },
          py::arg("bins"),
          "Converged fraction per bin of the initial angle on [0, pi]: dict of lower, upper, "
          "trials, converged, fraction")
      .def(
          "fraction_by_rate",
          [](const TrialOutcomes& t, int bins, std::optional<double> max_rate) {
            return bins_dict(
                sim::fraction_by_rate(t.outcomes, bins, max_rate.value_or(t.max_body_rate)));
          },
          py::arg("bins"), py::arg("max_rate") = py::none(),
          "The same per bin of |omega(0)| on [0, max_rate]")
      .def(
          "rate_at_fraction",
          [](const TrialOutcomes& t, int bins, double fraction, std::optional<double> max_rate) {
            return sim::rate_at_fraction(t.outcomes, bins, max_rate.value_or(t.max_body_rate),
                                         fraction);
          },
          py::arg("bins"), py::arg("fraction"), py::arg("max_rate") = py::none(),
          "|omega(0)| (rad/s) at which the converged fraction first falls below `fraction`")
      .def("__repr__", [](const TrialOutcomes& t) {
        const sim::BasinCounts c = sim::count(t.outcomes);
        return "<flatflight.TrialOutcomes " + std::to_string(c.trials) + " trials, " +
               std::to_string(c.converged) + " converged>";
      });
  m.def(
      "run_trials",
      [](const model::Vehicle& v, const ControllerHandle& controller,
         const std::optional<sim::MonteCarloOptions>& options,
         const std::optional<py::dict>& initial,
         const std::optional<control::GeometricGains>& basin_gains) {
        const sim::MonteCarloOptions o = options.value_or(sim::MonteCarloOptions{});
        sim::validate(o);
        const std::vector<sim::TrialInitial> init =
            initial ? initial_conditions(*initial, o.trials) : sim::sample_initial_conditions(o);
        const control::GeometricGains g = basin_gains.value_or(control::GeometricGains{});
        TrialOutcomes out;
        out.max_body_rate = o.max_body_rate;
        py::gil_scoped_release release;
        out.outcomes = sim::run_trials(v, controller.controller, init, g, o);
        return out;
      },
      py::arg("vehicle"), py::arg("controller"), py::arg("options") = py::none(), py::kw_only(),
      py::arg("initial") = py::none(), py::arg("basin_gains") = py::none(),
      "The Monte Carlo basin study (as `flatflight basin`): each trial flies from hover with "
      "its initial attitude and body rate on options.threads threads; initial: a dict of R_WB "
      "(n, 3, 3) and omega_B (n, 3), else sample_initial_conditions(options); basin_gains feed "
      "the [Lee10] margins (default GeometricGains())");
}

}  // namespace flatflight::python

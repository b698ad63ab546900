// planning/: waypoints -> minimum-derivative problem -> planned trajectory (what
// `flatflight plan` and `flatflight fly` do), from a waypoint file or from numpy arrays.
// Also registers io::WaypointFile, the value type planning reads (its file readers are in
// bind_io.cpp).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/planning/example_worlds.hpp"
#include "flatflight/planning/planner.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/trajectory/derivative_order.hpp"

namespace flatflight::python {

namespace {

const char* boundary_name(io::BoundaryKind k) {
  return k == io::BoundaryKind::kRest ? "rest" : "free";
}

io::Boundary boundary_argument(const std::optional<std::string>& s, const std::string& field) {
  io::Boundary b;
  if (!s) return b;
  b.given = true;
  if (*s == "rest") {
    b.kind = io::BoundaryKind::kRest;
  } else if (*s == "free") {
    b.kind = io::BoundaryKind::kFree;
  } else {
    throw InputError(field, "expected rest or free, got '" + *s + "'");
  }
  return b;
}

const char* yaw_mode_name(io::YawMode m) {
  switch (m) {
    case io::YawMode::kNone:
      return "none";
    case io::YawMode::kWaypoints:
      return "waypoints";
    case io::YawMode::kFaceTravel:
      return "face_travel";
  }
  return "none";
}

io::YawMode yaw_mode_argument(const std::string& s) {
  if (s == "none") return io::YawMode::kNone;
  if (s == "waypoints") return io::YawMode::kWaypoints;
  if (s == "face_travel") return io::YawMode::kFaceTravel;
  throw InputError("yaw_mode", "expected none, waypoints or face_travel, got '" + s + "'");
}

// A number or None/NaN (not given); anything infinite is an error.
std::optional<double> optional_number(const py::handle& v, const std::string& field) {
  if (v.is_none()) return std::nullopt;
  double x = 0.0;
  try {
    x = py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(v)));
  } catch (const py::error_already_set&) {
    throw InputError(field, "must be a number (NaN or None: not given)");
  }
  if (std::isnan(x)) return std::nullopt;
  if (!std::isfinite(x))
    throw InputError(field, "must be a finite number (NaN or None: not given)");
  return x;
}

// Fixed derivatives of every waypoint: an (n, 3) array with NaN where not given, or a dict
// {waypoint index: (x, y, z)} with None or NaN for an axis not given.
void set_derivative(io::WaypointFile& file, int r, const py::object& value) {
  if (value.is_none()) return;
  const std::string key = io::derivative_key(r);
  const auto n = static_cast<py::ssize_t>(file.waypoints.size());
  auto put = [&](py::ssize_t j, const py::handle& row, const std::string& field) {
    const py::sequence axes = py::reinterpret_borrow<py::sequence>(row);
    if (!py::isinstance<py::sequence>(row) || py::len(axes) != 3) {
      throw InputError(field, "needs three values (x, y, z; None or NaN: not given)");
    }
    io::FixedDerivative d;
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      d.axes[static_cast<std::size_t>(a)] =
          optional_number(axes[static_cast<std::size_t>(a)], field);
      any = any || d.axes[static_cast<std::size_t>(a)].has_value();
    }
    if (any)
      file.waypoints[static_cast<std::size_t>(j)].derivatives[static_cast<std::size_t>(r - 1)] = d;
  };
  if (py::isinstance<py::dict>(value)) {
    for (const auto& [index, row] : value.cast<py::dict>()) {
      const long j = py::cast<long>(index);
      if (j < 0 || j >= n) {
        throw InputError(key, "waypoint index " + std::to_string(j) + " out of range (" +
                                  std::to_string(n) + " waypoints)");
      }
      put(j, row, "waypoints[" + std::to_string(j) + "]." + key);
    }
    return;
  }
  const py::array a = py::array::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3) {
    throw InputError(key, "must be an (n, 3) array (NaN: not given) or a dict {index: (x, y, z)}");
  }
  const py::list rows = a.attr("tolist")();
  for (py::ssize_t j = 0; j < n; ++j)
    put(j, rows[static_cast<std::size_t>(j)], "waypoints[" + std::to_string(j) + "]." + key);
}

io::WaypointFile make_waypoint_file(
    const py::object& positions, const py::object& times, const py::object& velocity,
    const py::object& acceleration, const py::object& jerk, const py::object& yaw,
    const py::object& order, const std::optional<std::string>& start,
    const std::optional<std::string>& end, std::optional<double> max_speed,
    std::optional<double> max_acceleration, const std::optional<std::string>& yaw_mode,
    const py::object& yaw_order, const std::string& source) {
  io::WaypointFile f;
  f.source = source;
  const Array p = checked_array(positions, {-1, 3}, "positions");
  for (py::ssize_t j = 0; j < p.shape(0); ++j) {
    io::Waypoint w;
    w.position = Eigen::Vector3d(p.data() + 3 * j);
    f.waypoints.push_back(w);
  }
  if (!times.is_none()) {
    const Array t = checked_array(times, {p.shape(0)}, "times");
    for (py::ssize_t j = 0; j < p.shape(0); ++j)
      f.waypoints[static_cast<std::size_t>(j)].time = t.data()[j];
  }
  set_derivative(f, 1, velocity);
  set_derivative(f, 2, acceleration);
  set_derivative(f, 3, jerk);
  if (!yaw.is_none()) {
    const py::sequence y = py::reinterpret_borrow<py::sequence>(yaw);
    if (!py::isinstance<py::sequence>(yaw) && !py::isinstance<py::array>(yaw)) {
      throw InputError("yaw", "must be a sequence of one angle (rad, or None) per waypoint");
    }
    const py::list values =
        py::isinstance<py::array>(yaw) ? py::list(yaw.attr("tolist")()) : py::list(y);
    if (static_cast<py::ssize_t>(values.size()) != p.shape(0)) {
      throw InputError("yaw", "needs one angle per waypoint: " + std::to_string(p.shape(0)) +
                                  ", got " + std::to_string(values.size()));
    }
    for (std::size_t j = 0; j < values.size(); ++j) {
      f.waypoints[j].yaw = optional_number(values[j], "waypoints[" + std::to_string(j) + "].yaw");
    }
  }
  if (!order.is_none()) f.order = order_argument(order, "order");
  f.start = boundary_argument(start, "start");
  f.end = boundary_argument(end, "end");
  if (max_speed) f.max_speed = finite_number(py::float_(*max_speed), "max_speed");
  if (max_acceleration) {
    f.max_acceleration = finite_number(py::float_(*max_acceleration), "max_acceleration");
  }
  bool any_yaw = false;
  for (const auto& w : f.waypoints) any_yaw = any_yaw || w.yaw.has_value();
  f.yaw_mode = yaw_mode ? yaw_mode_argument(*yaw_mode)
                        : (any_yaw ? io::YawMode::kWaypoints : io::YawMode::kNone);
  if (!yaw_order.is_none()) {
    f.yaw_order = order_argument(yaw_order, "yaw_order");
    if (*f.yaw_order > 3) throw InputError("yaw_order", "expected acc or jerk (2 or 3)");
  }
  io::validate(f);
  return f;
}

io::WaypointFile waypoint_file_of(const py::object& waypoints) {
  if (py::isinstance<io::WaypointFile>(waypoints)) return waypoints.cast<io::WaypointFile>();
  if (py::isinstance<py::str>(waypoints) || py::hasattr(waypoints, "__fspath__")) {
    return io::read_waypoints(waypoints.cast<std::filesystem::path>());
  }
  throw InputError("waypoints",
                   "must be a WaypointFile (waypoint_file(), read_waypoints()) or a path");
}

py::object fixed_derivatives(const io::WaypointFile& f, int r) {
  if (r < 1 || r > 3)
    throw InputError("derivative", "must be 1 (velocity), 2 (acceleration) or 3 (jerk)");
  py::dict out;
  for (std::size_t j = 0; j < f.waypoints.size(); ++j) {
    const auto& d = f.waypoints[j].derivatives[static_cast<std::size_t>(r - 1)];
    if (!d) continue;
    py::list axes;
    for (const auto& a : d->axes)
      axes.append(a ? py::object(py::float_(*a)) : py::object(py::none()));
    out[py::int_(j)] = py::tuple(axes);
  }
  return out;
}

// ---- the obstacle planner ----------------------------------------------------------------

planning::Obstacle obstacle_of(const py::handle& o, const std::string& field) {
  if (py::isinstance<planning::AlignedBox>(o)) return o.cast<planning::AlignedBox>();
  if (py::isinstance<planning::Polytope>(o)) return o.cast<planning::Polytope>();
  throw InputError(field, "must be an AlignedBox or a Polytope");
}

py::list obstacles_list(const planning::World& w) {
  py::list out;
  for (const auto& o : w.obstacles) {
    std::visit([&out](const auto& shape) { out.append(py::cast(shape)); }, o);
  }
  return out;
}

planning::World make_world(const planning::AlignedBox& bounds, const py::object& obstacles) {
  planning::World w{bounds, {}};
  if (!obstacles.is_none()) {
    std::size_t k = 0;
    for (const py::handle o : obstacles) {
      w.obstacles.push_back(obstacle_of(o, "obstacles[" + std::to_string(k++) + "]"));
    }
  }
  planning::validate(w);
  return w;
}

planning::Polytope make_polytope(const py::object& normals, const py::object& offsets) {
  const Rows n = checked_rows(normals, 3, -1, "normals");
  const std::vector<double> b = double_list(offsets, "offsets");
  if (static_cast<py::ssize_t>(b.size()) != n.count) {
    throw InputError("offsets", "must have one offset per normal (" + std::to_string(n.count) +
                                    "), got " + std::to_string(b.size()));
  }
  planning::Polytope p;
  for (py::ssize_t k = 0; k < n.count; ++k) {
    const double* r = n.row(k);
    p.faces.push_back({Eigen::Vector3d(r[0], r[1], r[2]), b[static_cast<std::size_t>(k)]});
  }
  return p;
}

// {index: value} or None; index in [0, count).
template <class F>
void per_waypoint(const py::object& values, std::size_t count, const std::string& field, F set) {
  if (values.is_none()) return;
  if (!py::isinstance<py::dict>(values))
    throw InputError(field, "must be a dict {waypoint index: value}");
  for (const auto& [key, value] : values.cast<py::dict>()) {
    const long j = py::cast<long>(key);
    if (j < 0 || static_cast<std::size_t>(j) >= count) {
      throw InputError(field, "waypoint index " + std::to_string(j) + " out of range (" +
                                  std::to_string(count) + " waypoints)");
    }
    set(static_cast<std::size_t>(j), value, field + "[" + std::to_string(j) + "]");
  }
}

planning::PlanningProblem make_planning_problem(
    const planning::World& world, const py::object& waypoints,
    const std::optional<planning::Window>& window, const std::optional<double>& clearance,
    const py::object& velocity, const py::object& thrust_direction, const py::object& thrust) {
  const Rows p = checked_rows(waypoints, 3, -1, "waypoints");
  planning::PlanningProblem problem{world, {}, window, clearance};
  for (py::ssize_t k = 0; k < p.count; ++k) {
    planning::PlanningWaypoint w;
    w.position = Eigen::Vector3d(p.row(k)[0], p.row(k)[1], p.row(k)[2]);
    problem.waypoints.push_back(w);
  }
  auto& ws = problem.waypoints;
  per_waypoint(velocity, ws.size(), "velocity",
               [&ws](std::size_t j, const py::handle& v, const std::string& f) {
                 ws[j].velocity = vector3(v, f);
               });
  per_waypoint(thrust_direction, ws.size(), "thrust_direction",
               [&ws](std::size_t j, const py::handle& v, const std::string& f) {
                 ws[j].thrust_direction = vector3(v, f);
               });
  per_waypoint(thrust, ws.size(), "thrust",
               [&ws](std::size_t j, const py::handle& v, const std::string& f) {
                 ws[j].thrust = finite_number(v, f);
               });
  if (clearance) finite_number(py::float_(*clearance), "clearance");
  return problem;
}

py::dict clearance_dict(const planning::ClearanceBound& c) {
  py::dict d;
  d["lower"] = c.lower;
  d["upper"] = c.upper;
  d["time"] = c.time;
  d["obstacle"] = c.obstacle;
  return d;
}

py::dict passage_dict(const planning::WindowPassage& w) {
  py::dict d;
  d["speed"] = w.speed;
  d["roll"] = w.roll;
  d["tilt"] = w.tilt;
  d["yaw"] = w.yaw;
  d["thrust"] = w.thrust;
  d["thrust_direction"] = vector_array(w.thrust_direction);
  d["acceleration"] = vector_array(w.acceleration);
  d["attitude"] = matrix_array(w.attitude);
  d["crossing"] = vector_array(w.crossing);
  d["entry_time"] = w.entry_time;
  d["exit_time"] = w.exit_time;
  d["short_clearance"] = w.short_clearance;
  d["long_clearance"] = w.long_clearance;
  d["predicted_clearance"] = w.predicted_clearance;
  return d;
}

py::dict statistics_dict(const planning::PlanStatistics& s) {
  py::dict d;
  d["rounds"] = s.rounds;
  d["pieces"] = s.pieces;
  d["stretches"] = s.stretches;
  d["window_attempts"] = s.window_attempts;
  d["window_rejections"] = s.window_rejections;
  d["seconds_path"] = s.seconds_path;
  d["seconds_trajectory"] = s.seconds_trajectory;
  d["seconds_feasibility"] = s.seconds_feasibility;
  d["seconds_clearance"] = s.seconds_clearance;
  d["seconds_total"] = s.seconds_total;
  return d;
}

void bind_obstacle_planner(py::module_& m) {
  py::class_<planning::AlignedBox> box(m, "AlignedBox", "An axis-aligned box, world frame, m");
  box.def(py::init([](const py::object& lo, const py::object& hi) {
            return planning::AlignedBox{vector3(lo, "min"), vector3(hi, "max")};
          }),
          py::arg("min"), py::arg("max"));
  array_member(box, "min", &planning::AlignedBox::min, "corner, m");
  array_member(box, "max", &planning::AlignedBox::max, "opposite corner, m");
  box.def("__repr__", [](const planning::AlignedBox& b) {
    return "<flatflight.AlignedBox " + repr_vector(b.min) + " .. " + repr_vector(b.max) + ">";
  });

  py::class_<planning::Polytope>(m, "Polytope",
                                 "{x : normals[i] . x <= offsets[i]} (normals need not be unit)")
      .def(py::init(&make_polytope), py::arg("normals"), py::arg("offsets"))
      .def_property_readonly("normals",
                             [](const planning::Polytope& p) {
                               Array out = new_array({static_cast<py::ssize_t>(p.faces.size()), 3});
                               for (std::size_t k = 0; k < p.faces.size(); ++k)
                                 for (int d = 0; d < 3; ++d)
                                   out.mutable_data()[3 * k + static_cast<std::size_t>(d)] =
                                       p.faces[k].normal[d];
                               return out;
                             })
      .def_property_readonly("offsets",
                             [](const planning::Polytope& p) {
                               std::vector<double> b;
                               for (const auto& f : p.faces) b.push_back(f.offset);
                               return to_array(b);
                             })
      .def("__repr__", [](const planning::Polytope& p) {
        return "<flatflight.Polytope " + std::to_string(p.faces.size()) + " faces>";
      });

  py::class_<planning::World>(m, "World", "Bounds and convex obstacles (AlignedBox, Polytope)")
      .def(py::init(&make_world), py::arg("bounds"), py::arg("obstacles") = py::none(),
           "Validated: ValueError names bounds or obstacles[i]")
      .def_readonly("bounds", &planning::World::bounds)
      .def_property_readonly("obstacles", &obstacles_list)
      .def("__repr__", [](const planning::World& w) {
        return "<flatflight.World " + std::to_string(w.obstacles.size()) + " obstacles>";
      });

  py::class_<planning::Window> window(
      m, "Window",
      "A narrow rectangular window: centre (m), normal (direction of passage), long_axis (in "
      "its plane), inner long_side and short_side (m), frame thickness and bar frame_width "
      "(m), passed between waypoints[after_waypoint] and the next");
  window.def(py::init([](const py::object& centre, const py::object& normal,
                         const py::object& long_axis, double long_side, double short_side,
                         double thickness, double frame_width, int after_waypoint) {
               return planning::Window{vector3(centre, "window.centre"),
                                       vector3(normal, "window.normal"),
                                       vector3(long_axis, "window.long_axis"),
                                       long_side,
                                       short_side,
                                       thickness,
                                       frame_width,
                                       after_waypoint};
             }),
             py::arg("centre"), py::arg("normal"), py::arg("long_axis"), py::kw_only(),
             py::arg("long_side"), py::arg("short_side"), py::arg("thickness") = 0.0,
             py::arg("frame_width") = planning::Window{}.frame_width,
             py::arg("after_waypoint") = 0);
  array_member(window, "centre", &planning::Window::centre, "m");
  array_member(window, "normal", &planning::Window::normal, "direction of passage");
  array_member(window, "long_axis", &planning::Window::long_axis, "long side's direction");
  window.def_readwrite("long_side", &planning::Window::long_side)
      .def_readwrite("short_side", &planning::Window::short_side)
      .def_readwrite("thickness", &planning::Window::thickness)
      .def_readwrite("frame_width", &planning::Window::frame_width)
      .def_readwrite("after_waypoint", &planning::Window::after_waypoint)
      .def("__repr__", [](const planning::Window& w) {
        return "<flatflight.Window at " + repr_vector(w.centre) + ", " + repr_number(w.short_side) +
               " x " + repr_number(w.long_side) + " m>";
      });

  py::class_<planning::PlanningProblem>(m, "PlanningProblem",
                                        "A world, waypoints (n, 3) m, an optional window and the "
                                        "clearance (m, default the vehicle's radius + 0.05)")
      .def(py::init(&make_planning_problem), py::arg("world"), py::arg("waypoints"), py::kw_only(),
           py::arg("window") = py::none(), py::arg("clearance") = py::none(),
           py::arg("velocity") = py::none(), py::arg("thrust_direction") = py::none(),
           py::arg("thrust") = py::none(),
           "velocity, thrust_direction: {waypoint index: (3,)} fixed there (m/s; a direction); "
           "thrust: {waypoint index: N} with a thrust_direction")
      .def_readonly("world", &planning::PlanningProblem::world)
      .def_readonly("window", &planning::PlanningProblem::window)
      .def_readonly("clearance", &planning::PlanningProblem::clearance)
      .def_property_readonly(
          "waypoints",
          [](const planning::PlanningProblem& p) {
            Array out = new_array({static_cast<py::ssize_t>(p.waypoints.size()), 3});
            for (std::size_t j = 0; j < p.waypoints.size(); ++j)
              for (int d = 0; d < 3; ++d)
                out.mutable_data()[3 * j + static_cast<std::size_t>(d)] =
                    p.waypoints[j].position[d];
            return out;
          })
      .def("__repr__", [](const planning::PlanningProblem& p) {
        return "<flatflight.PlanningProblem " + std::to_string(p.waypoints.size()) +
               " waypoints, " + std::to_string(p.world.obstacles.size()) + " obstacles" +
               (p.window ? ", a window>" : ">");
      });

  m.def("slot_window_problem", &planning::slot_window_problem, py::arg("short_side"),
        py::arg("long_side") = 0.8, py::arg("wall") = false,
        "The narrow-window example: a slot rolled 45 degrees about +x at (2, 0, 1.5), flown "
        "from (0, 0, 1) to (5, 0, 1)");

  py::class_<planning::Plan>(m, "Plan", "A certified collision-free minimum-snap trajectory")
      .def_readonly("trajectory", &planning::Plan::trajectory, "4 axes: x, y, z (m), yaw (rad)")
      .def_property_readonly(
          "waypoint_times", [](const planning::Plan& p) { return to_array(p.waypoint_times); },
          "s, when each waypoint is reached")
      .def_readonly("window_time", &planning::Plan::window_time, "s, the window's plane crossed")
      .def_readonly("clearance_required", &planning::Plan::clearance_required, "m")
      .def_property_readonly(
          "clearance", [](const planning::Plan& p) { return clearance_dict(p.clearance); },
          "The centre to the obstacles, certified: lower, upper (m), time (s), "
          "obstacle")
      .def_property_readonly(
          "window_clearance",
          [](const planning::Plan& p) -> py::object {
            if (!p.window) return py::none();
            return clearance_dict(p.window_clearance);
          },
          "The box to the window's frame, or None")
      .def_property_readonly(
          "window",
          [](const planning::Plan& p) -> py::object {
            if (!p.window) return py::none();
            return passage_dict(*p.window);
          },
          "The passage (speed m/s, roll, tilt, yaw rad, thrust N, attitude "
          "R_WB, ...) or None")
      .def_readonly("radius", &planning::Plan::radius, "the planning sphere, m")
      .def_readonly("feasible", &planning::Plan::feasible)
      .def_readonly("feasibility", &planning::Plan::feasibility)
      .def_property_readonly("statistics",
                             [](const planning::Plan& p) { return statistics_dict(p.statistics); })
      .def("__repr__", [](const planning::Plan& p) {
        return "<flatflight.Plan " + std::to_string(p.trajectory.piece_count()) + " pieces, " +
               repr_number(p.trajectory.total_duration()) +
               " s, clearance >= " + repr_number(p.clearance.lower) + " m" +
               (p.feasible ? "" : ", infeasible") + ">";
      });

  m.def(
      "plan_in_world",
      [](const planning::PlanningProblem& problem, const model::Vehicle& vehicle, double max_speed,
         double max_acceleration, bool check_feasibility, double yaw, int max_stretches) {
        planning::PlannerOptions o;
        o.trajectory.max_speed = finite_number(py::float_(max_speed), "max_speed");
        o.trajectory.max_acceleration =
            finite_number(py::float_(max_acceleration), "max_acceleration");
        o.check_feasibility = check_feasibility;
        o.yaw = finite_number(py::float_(yaw), "yaw");
        o.max_stretches = max_stretches;
        py::gil_scoped_release release;
        return planning::plan(problem, vehicle, o);
      },
      py::arg("problem"), py::arg("vehicle"), py::kw_only(),
      py::arg("max_speed") = planning::SafeTrajectoryOptions{}.max_speed,
      py::arg("max_acceleration") = planning::SafeTrajectoryOptions{}.max_acceleration,
      py::arg("check_feasibility") = true, py::arg("yaw") = 0.0,
      py::arg("max_stretches") = planning::PlannerOptions{}.max_stretches,
      "The obstacle planner (planning::plan): A* path, safe flight corridors, minimum snap "
      "split until certified inside them, the window's constant-attitude passage, "
      "feasibility stretches. max_speed (m/s), max_acceleration (m/s^2): the time "
      "allocation; yaw (rad) constant unless a window sets it. ValueError names the field "
      "(waypoints[i], obstacles[k], window.short_side, clearance, ...).");
}

}  // namespace

void bind_planning(py::module_& m) {
  bind_obstacle_planner(m);
  py::class_<io::WaypointFile>(
      m, "WaypointFile",
      "Waypoints to plan through, as a waypoint file holds them (docs/formats.md): positions, "
      "optional arrival times, fixed derivatives, yaw, order, boundaries, time-allocation "
      "limits. Read one with read_waypoints(path) or build one with waypoint_file(...).")
      .def_readonly("source", &io::WaypointFile::source)
      .def("__len__", [](const io::WaypointFile& f) { return f.waypoints.size(); })
      .def_property_readonly(
          "positions",
          [](const io::WaypointFile& f) {
            Array out = new_array({static_cast<py::ssize_t>(f.waypoints.size()), 3});
            for (std::size_t j = 0; j < f.waypoints.size(); ++j)
              for (int d = 0; d < 3; ++d)
                out.mutable_data()[3 * j + static_cast<std::size_t>(d)] =
                    f.waypoints[j].position[d];
            return out;
          },
          "(n, 3), m")
      .def_property_readonly(
          "times",
          [](const io::WaypointFile& f) -> py::object {
            if (!f.has_times()) return py::none();
            std::vector<double> t;
            for (const auto& w : f.waypoints) t.push_back(*w.time);
            return to_array(t);
          },
          "Arrival times (n,), s, or None")
      .def_property_readonly(
          "yaw",
          [](const io::WaypointFile& f) {
            std::vector<std::optional<double>> y;
            for (const auto& w : f.waypoints) y.push_back(w.yaw);
            return y;
          },
          "Per waypoint: yaw (rad) or None")
      .def("fixed", &fixed_derivatives, py::arg("derivative"),
           "The fixed derivative r (1 velocity, 2 acceleration, 3 jerk): {waypoint index: (x, y, "
           "z) with None for a free axis}")
      .def_readonly("order", &io::WaypointFile::order, "2, 3, 4 or None (minimum snap)")
      .def_property_readonly("start",
                             [](const io::WaypointFile& f) { return boundary_name(f.start.kind); })
      .def_property_readonly("end",
                             [](const io::WaypointFile& f) { return boundary_name(f.end.kind); })
      .def_readonly("max_speed", &io::WaypointFile::max_speed)
      .def_readonly("max_acceleration", &io::WaypointFile::max_acceleration)
      .def_property_readonly("yaw_mode",
                             [](const io::WaypointFile& f) { return yaw_mode_name(f.yaw_mode); })
      .def_readonly("yaw_order", &io::WaypointFile::yaw_order)
      .def_property_readonly("has_times", &io::WaypointFile::has_times)
      .def("__repr__", [](const io::WaypointFile& f) {
        return "<flatflight.WaypointFile " + std::to_string(f.waypoints.size()) + " waypoints" +
               (f.source.empty() ? "" : " from " + f.source) + ">";
      });

  m.def("waypoint_file", &make_waypoint_file, py::arg("positions"), py::kw_only(),
        py::arg("times") = py::none(), py::arg("velocity") = py::none(),
        py::arg("acceleration") = py::none(), py::arg("jerk") = py::none(),
        py::arg("yaw") = py::none(), py::arg("order") = py::none(), py::arg("start") = py::none(),
        py::arg("end") = py::none(), py::arg("max_speed") = py::none(),
        py::arg("max_acceleration") = py::none(), py::arg("yaw_mode") = py::none(),
        py::arg("yaw_order") = py::none(), py::arg("source") = "",
        "Waypoints from arrays, checked as a file would be: positions (n, 3) m; times (n,) s "
        "(arrival times; without them durations come from a trapezoidal speed profile within "
        "max_speed, max_acceleration); velocity, acceleration, jerk fixed at waypoints as (n, 3) "
        "arrays with NaN where not given or {index: (x, y, z)} with None; yaw (n,) rad or None "
        "per waypoint; order acc/jerk/snap; start, end 'rest' or 'free'; yaw_mode none, "
        "waypoints (the default when yaw is given) or face_travel; yaw_order acc or jerk.");

  py::class_<planning::WaypointProblem>(m, "WaypointProblem",
                                        "A waypoint file's minimum-derivative problem")
      .def_readonly("position", &planning::WaypointProblem::position,
                    "The 3-axis MinimumDerivativeProblem (e.g. for time allocation)")
      .def_property_readonly(
          "yaw_mode", [](const planning::WaypointProblem& p) { return yaw_mode_name(p.yaw_mode); })
      .def_readonly("yaw_order", &planning::WaypointProblem::yaw_order)
      .def_readonly("durations_allocated", &planning::WaypointProblem::durations_allocated);
  m.def(
      "make_waypoint_problem",
      [](const py::object& waypoints, const py::object& order) {
        const io::WaypointFile f = waypoint_file_of(waypoints);
        const int k = order.is_none() ? f.order.value_or(planning::kDefaultOrder)
                                      : order_argument(order, "order");
        return planning::make_waypoint_problem(f, k);
      },
      py::arg("waypoints"), py::arg("order") = py::none());

  py::class_<planning::PlannedTrajectory>(m, "PlannedTrajectory")
      .def_readonly("trajectory", &planning::PlannedTrajectory::trajectory,
                    "3-D (x, y, z), or 4-D with yaw")
      .def_readonly("cost", &planning::PlannedTrajectory::cost, "position cost J, all axes")
      .def_readonly("order", &planning::PlannedTrajectory::order)
      .def_readonly("durations_allocated", &planning::PlannedTrajectory::durations_allocated,
                    "True: trapezoidal profile, not the file's times")
      .def("__repr__", [](const planning::PlannedTrajectory& p) {
        return "<flatflight.PlannedTrajectory " + trajectory::order_words(p.order) + ", " +
               std::to_string(p.trajectory.piece_count()) + " pieces, " +
               repr_number(p.trajectory.total_duration()) + " s, cost " + repr_number(p.cost) + ">";
      });
  m.def(
      "plan_waypoints",
      [](const py::object& waypoints, const py::object& order) {
        const io::WaypointFile f = waypoint_file_of(waypoints);
        const int k = order.is_none() ? f.order.value_or(planning::kDefaultOrder)
                                      : order_argument(order, "order");
        py::gil_scoped_release release;
        return planning::plan_waypoints(f, k);
      },
      py::arg("waypoints"), py::arg("order") = py::none(),
      "Plan through a WaypointFile or a waypoint file (path, YAML or CSV) as `flatflight plan` "
      "does: order (acc, jerk, snap) overrides the file's");
  m.def(
      "plan",
      [](const py::object& waypoints, const py::object& durations, const py::object& order) {
        const trajectory::MinimumDerivativeProblem problem(order_argument(order, "order"),
                                                           columns_of_rows(waypoints, "waypoints"),
                                                           double_list(durations, "durations"));
        trajectory::MinimumDerivativeSolution s;
        {
          py::gil_scoped_release release;
          s = trajectory::solve_minimum_derivative(problem);
        }
        return py::make_tuple(s.trajectory, s.cost);
      },
      py::arg("waypoints"), py::arg("durations"), py::arg("order") = planning::kDefaultOrder,
      "Rest-to-rest minimum-derivative trajectory through waypoints (one per row, any "
      "dimension) with the given durations (s): (Trajectory, cost J)");
}

}  // namespace flatflight::python

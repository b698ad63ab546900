// io/: trajectory files (flatflight JSON, Crazyflie CSV, sampled CSV), waypoint files, log
// CSV and a flight's three files, through the library's own readers and writers, so that a
// file written from Python is byte for byte the file the CLI writes, and the reverse.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/flight_files.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/sim/flight.hpp"

namespace flatflight::python {

namespace {

using std::filesystem::path;
using trajectory::PiecewisePolynomial;

py::dict samples_dict(const io::SampledTrajectory& s) {
  py::dict out;
  for (std::size_t c = 0; c < s.columns.size(); ++c) {
    out[py::str(s.columns[c])] = readonly(vector_array(s.values.col(static_cast<Eigen::Index>(c))));
  }
  return out;
}

// The readers' warnings (a jump in jerk between pieces, ...) as Python UserWarnings.
void warn_all(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
}

// Runs read(&warnings) with the GIL released, then warns.
template <class Read>
PiecewisePolynomial reading(Read read) {
  std::vector<std::string> warnings;
  PiecewisePolynomial t;
  {
    py::gil_scoped_release release;
    t = read(&warnings);
  }
  warn_all(warnings);
  return t;
}

}  // namespace

void bind_io(py::module_& m) {
  // ---- trajectories ----------------------------------------------------------------------
  m.def(
      "read_trajectory",
      [](const path& p) {
        return reading([&p](std::vector<std::string>* w) { return io::read_trajectory(p, w); });
      },
      py::arg("path"),
      "A flatflight JSON trajectory (.json, or contents starting with '{') or a Crazyflie CSV "
      "(anything else), as `flatflight` reads --trajectory. ValueError names the file, line "
      "and field.");
  m.def(
      "write_trajectory",
      [](const path& p, const PiecewisePolynomial& t, const std::string& format,
         double sample_rate) {
        const io::TrajectoryFormat f = io::parse_trajectory_format(format);
        py::gil_scoped_release release;
        return io::write_trajectory(p, t, f, io::TrajectoryWriteOptions{sample_rate});
      },
      py::arg("path"), py::arg("trajectory"), py::kw_only(), py::arg("format") = "json",
      py::arg("sample_rate") = io::TrajectoryWriteOptions{}.sample_rate,
      "Write atomically as format 'json', 'crazyflie' or 'samples' (at sample_rate Hz); "
      "returns the warnings (e.g. more pieces than a Crazyflie holds).");

  m.def("format_trajectory_json", &io::format_trajectory_json, py::arg("trajectory"),
        "The flatflight JSON text: every double in its shortest round-trip form");
  m.def(
      "parse_trajectory_json",
      [](const std::string& text, const std::string& source) {
        return reading([&](std::vector<std::string>* w) {
          return io::parse_trajectory_json(text, source, w);
        });
      },
      py::arg("text"), py::arg("source") = "",
      "A trajectory from flatflight JSON text (source names it in errors)");
  m.def(
      "read_trajectory_json",
      [](const path& p) {
        return reading(
            [&p](std::vector<std::string>* w) { return io::read_trajectory_json(p, w); });
      },
      py::arg("path"));
  m.def("write_trajectory_json", &io::write_trajectory_json, py::arg("path"), py::arg("trajectory"),
        py::call_guard<py::gil_scoped_release>(), "Atomic");

  m.attr("CRAZYFLIE_MAX_PIECES") = io::kCrazyflieMaxPieces;
  m.def(
      "format_crazyflie_csv",
      [](const PiecewisePolynomial& t) { return io::format_crazyflie_csv(t); },
      py::arg("trajectory"),
      "Crazyswarm's piecewise-polynomial CSV (Duration, x^0..x^7, y^0.., z^0.., yaw^0..; "
      "m, rad, s): degree at most 7, dimension 3 or 4 (zero yaw for 3)");
  m.def(
      "parse_crazyflie_csv",
      [](const std::string& text, const std::string& source) {
        return reading(
            [&](std::vector<std::string>* w) { return io::parse_crazyflie_csv(text, source, w); });
      },
      py::arg("text"), py::arg("source") = "",
      "A 4-D (x, y, z, yaw) degree-7 trajectory from Crazyflie CSV text");
  m.def(
      "read_crazyflie_csv",
      [](const path& p) {
        return reading([&p](std::vector<std::string>* w) { return io::read_crazyflie_csv(p, w); });
      },
      py::arg("path"), "Warnings of the reader (a jump in jerk between pieces) are UserWarnings");
  m.def("write_crazyflie_csv", &io::write_crazyflie_csv, py::arg("path"), py::arg("trajectory"),
        py::call_guard<py::gil_scoped_release>(),
        "Atomic; returns the warnings (more pieces than CRAZYFLIE_MAX_PIECES)");

  m.def("samples_csv_columns", &io::samples_csv_columns, py::arg("dimension"));
  m.def("format_samples_csv", &io::format_samples_csv, py::arg("trajectory"), py::arg("rate"),
        py::call_guard<py::gil_scoped_release>(),
        "The trajectory sampled at rate (Hz): t, position .. snap[, yaw, rate, acceleration]");
  m.def(
      "read_samples_csv",
      [](const path& p) {
        io::SampledTrajectory s;
        {
          py::gil_scoped_release release;
          s = io::read_samples_csv(p);
        }
        return samples_dict(s);
      },
      py::arg("path"), "A sampled CSV as a dict of numpy columns (header names)");

  // ---- waypoints -------------------------------------------------------------------------
  m.def("read_waypoints", &io::read_waypoints, py::arg("path"),
        "A waypoint file (YAML or CSV, docs/formats.md) as a WaypointFile");
  m.def("parse_waypoints_yaml", &io::parse_waypoints_yaml, py::arg("text"), py::arg("source") = "");
  m.def("parse_waypoints_csv", &io::parse_waypoints_csv, py::arg("text"), py::arg("source") = "");

  // ---- logs and flights ------------------------------------------------------------------
  m.def("log_csv_header", &io::log_csv_header, py::arg("log"));
  m.def("write_log_csv", &io::write_log_csv, py::arg("path"), py::arg("log"),
        py::call_guard<py::gil_scoped_release>(),
        "log.csv as `flatflight fly` writes it: t, position, velocity, quaternion (w, x, y, z), "
        "body rates, thrust, moments, rotor speeds (actual, commanded), diagnostics; atomic");
  m.def("flight_summary_json", &io::flight_summary_json, py::arg("flight"), py::arg("source") = "",
        "summary.json's text for a FlightResult");
  m.def(
      "write_flight",
      [](const path& dir, const sim::FlightResult& flight, const std::string& source) {
        io::FlightFiles f;
        {
          py::gil_scoped_release release;
          f = io::write_flight(dir, flight, source);
        }
        py::dict out;
        out["trajectory"] = f.trajectory;
        out["log"] = f.log;
        out["summary"] = f.summary;
        return out;
      },
      py::arg("dir"), py::arg("flight"), py::arg("source") = "",
      "DIR/trajectory.json, DIR/log.csv, DIR/summary.json as `flatflight fly` writes them; "
      "returns their paths");
}

}  // namespace flatflight::python

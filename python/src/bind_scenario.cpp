// The scenario runner (sim/scenario.hpp) and its files (io/scenario_file.hpp,
// io/run_files.hpp): run_scenario reads a scenario from a file, YAML text or a dict, flies it
// with the GIL released and hands back a ScenarioRun: the summary as a dict (io's own JSON
// writer, the text of summary.json, read by Python's json), the per-vehicle logs as numpy,
// and, given `out`, the run folder `flatflight run` writes (less its report.html).
//
// Everything goes through the library's public functions, so a key the reader learns or a
// field the summary gains reaches Python with no change here.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/run_files.hpp"
#include "flatflight/io/scenario_file.hpp"
#include "flatflight/sim/scenario.hpp"

namespace flatflight::python {

namespace {

struct ScenarioRun {
  sim::Scenario scenario;
  sim::ScenarioResult result;
  py::object summary;  // dict, made once
};

// A path (os.PathLike, or a str of one line ending in .yaml / .yml), else YAML text; a dict
// is written as JSON text (a subset of YAML) for the same reader, so its messages name the
// same keys (line numbers are those of json.dumps(indent=2)).
sim::Scenario scenario_of(const py::object& scenario, const std::optional<std::string>& source,
                          const std::optional<std::filesystem::path>& base) {
  const auto os = py::module_::import("os");
  if (py::isinstance(scenario, os.attr("PathLike"))) {
    return io::read_scenario(scenario.cast<std::filesystem::path>());
  }
  std::string text;
  std::string name;
  if (py::isinstance<py::dict>(scenario)) {
    const auto json = py::module_::import("json");
    // Numpy numbers and arrays as plain numbers and lists.
    const py::object plain = py::cpp_function([](const py::object& o) -> py::object {
      if (py::hasattr(o, "tolist")) return o.attr("tolist")();
      throw py::type_error("not a number, string, list or dict: " +
                           std::string(py::str(py::type::of(o).attr("__name__"))));
    });
    try {
      text = json.attr("dumps")(scenario, py::arg("indent") = 2, py::arg("allow_nan") = false,
                                py::arg("default") = plain)
                 .cast<std::string>();
    } catch (py::error_already_set& e) {
      throw InputError(source.value_or("scenario"),
                       "cannot be written as a scenario file: " + std::string(py::str(e.value())));
    }
    name = source.value_or("<dict>");
  } else if (py::isinstance<py::str>(scenario)) {
    text = scenario.cast<std::string>();
    const bool one_line = text.find('\n') == std::string::npos;
    const auto ends_with = [&text](const std::string& e) {
      return text.size() >= e.size() && text.compare(text.size() - e.size(), e.size(), e) == 0;
    };
    if (one_line && (ends_with(".yaml") || ends_with(".yml"))) {
      return io::read_scenario(std::filesystem::path(text));
    }
    name = source.value_or("<text>");
  } else {
    throw InputError("scenario", "must be a path, YAML text or a dict, got " +
                                     std::string(py::str(py::type::of(scenario).attr("__name__"))));
  }
  return io::parse_scenario_yaml(text, name, base.value_or(std::filesystem::current_path()));
}

py::dict logs_of(const py::object& self, const char* method) {
  const auto& run = self.cast<const ScenarioRun&>();
  py::dict d;
  for (const sim::Log& log : run.result.simulation.logs) {
    const py::object l = py::cast(&log, py::return_value_policy::reference_internal, self);
    d[py::str(log.vehicle_name)] = l.attr(method)();
  }
  return d;
}

ScenarioRun run(const py::object& scenario, const py::object& out,
                const std::optional<std::string>& source,
                const std::optional<std::filesystem::path>& base) {
  ScenarioRun r;
  r.scenario = scenario_of(scenario, source, base);
  {
    py::gil_scoped_release release;
    r.result = sim::run_scenario(r.scenario);
  }
  const std::string text = io::run_summary_json(r.scenario, r.result);
  r.summary = py::module_::import("json").attr("loads")(text);
  if (!out.is_none()) {
    const auto dir = out.cast<std::filesystem::path>();
    py::gil_scoped_release release;
    io::write_run(dir, r.scenario, r.result);
  }
  return r;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<ScenarioRun>(m, "ScenarioRun",
                          "A scenario flown (sim::run_scenario): summary (the dict of "
                          "summary.json), passed, failure, the logs")
      .def_readonly("summary", &ScenarioRun::summary,
                    "Dict with the content of summary.json as `flatflight run` writes it: "
                    "criteria with their values, passed, per-vehicle metrics and phases")
      .def_property_readonly(
          "passed", [](const ScenarioRun& r) { return r.result.passed; },
          "Every criterion passed and nothing diverged")
      .def_property_readonly(
          "failure", [](const ScenarioRun& r) { return r.result.failure; },
          "The first failure, one line (empty when passed)")
      .def_property_readonly(
          "name", [](const ScenarioRun& r) { return r.scenario.name; }, "The scenario's name")
      .def_property_readonly(
          "vehicles",
          [](const ScenarioRun& r) {
            py::list names;
            for (const auto& v : r.result.vehicles) names.append(v.name);
            return names;
          },
          "The vehicles' names, in the file's order")
      .def_property_readonly(
          "logs", [](const py::object& self) { return logs_of(self, "to_numpy"); },
          "Dict of vehicle name -> structured array (n,) with log-<name>.csv's columns "
          "(Log.to_numpy: t, x, ..., then phase, x_ref, ..., attitude_margin)")
      .def_property_readonly(
          "columns", [](const py::object& self) { return logs_of(self, "to_dict"); },
          "Dict of vehicle name -> dict of arrays (Log.to_dict: t, position (n, 3), R_WB, "
          "..., phase, x_ref, ...)")
      .def_property_readonly(
          "simulation",
          [](const py::object& self) {
            return py::cast(&self.cast<const ScenarioRun&>().result.simulation,
                            py::return_value_policy::reference_internal, self);
          },
          "The SimulationResult (logs, contacts, divergence)")
      .def(
          "write",
          [](const ScenarioRun& r, const std::filesystem::path& dir) {
            py::gil_scoped_release release;
            io::write_run(dir, r.scenario, r.result);
          },
          py::arg("dir"),
          "Writes the run folder (log-<name>.csv per vehicle, summary.json, world.json) as "
          "one output set, as `flatflight run` does without its report.html")
      .def("__repr__", [](const ScenarioRun& r) {
        return "<flatflight.ScenarioRun '" + r.scenario.name + "', " +
               (r.result.passed ? std::string("passed") : "failed: " + r.result.failure) + ">";
      });

  m.def("run_scenario", &run, py::arg("scenario"), py::arg("out") = py::none(), py::kw_only(),
        py::arg("source") = py::none(), py::arg("base") = py::none(),
        "Reads and flies a scenario (docs/scenarios.md): a path (os.PathLike, or a str of one "
        "line ending in .yaml or .yml), YAML text, or a dict of the file's keys. out: a folder "
        "to write the run's files into (as `flatflight run`, without report.html). source: the "
        "name messages give text or a dict (default '<text>', '<dict>'); base: the folder "
        "their relative paths are read from (default the current one). Bad input raises "
        "ValueError naming the file, line and key; a failed criterion is a ScenarioRun with "
        "passed False and the reason in failure. The GIL is released while it flies.");
}

}  // namespace flatflight::python

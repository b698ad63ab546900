// Errors: flatflight::InputError -> flatflight.InputError (a ValueError carrying field,
// message, file and line), flatness::SingularityError -> flatflight.SingularityError (a
// RuntimeError carrying kind and time). Everything else pybind11 maps itself
// (std::invalid_argument -> ValueError, std::bad_alloc -> MemoryError, other std::exception
// -> RuntimeError), so no C++ error reaches the interpreter as an abort.
#include <Python.h>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/flat_output.hpp"

namespace flatflight::python {

namespace {
// Owned by the module for the interpreter's lifetime; never released (no destructor runs
// after the interpreter is gone).
PyObject* g_input_error = nullptr;
PyObject* g_singularity_error = nullptr;

const char* kind_name(flatness::Singularity kind) {
  switch (kind) {
    case flatness::Singularity::kNone:
      return "none";
    case flatness::Singularity::kFreeFall:
      return "free_fall";
    case flatness::Singularity::kThrustParallelToHeading:
      return "thrust_parallel_to_heading";
    case flatness::Singularity::kYawUnobservable:
      return "yaw_unobservable";
  }
  return "unknown";
}

void raise(PyObject* type, const char* what, const py::dict& attributes) {
  py::object exc = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", what));
  if (!exc) return;  // the call failed and set its own error
  for (const auto& [key, value] : attributes) exc.attr(key) = value;
  PyErr_SetObject(type, exc.ptr());
}
}  // namespace

void bind_errors(py::module_& m) {
  g_input_error = PyErr_NewExceptionWithDoc(
      "flatflight.InputError",
      "Bad input: the message names the field (and the file and line when it came from one). "
      "Attributes: field, message, file, line (0 when unknown).",
      PyExc_ValueError, nullptr);
  g_singularity_error = PyErr_NewExceptionWithDoc(
      "flatflight.SingularityError",
      "A singular point of the flatness map (free fall, thrust parallel to the heading, yaw "
      "unobservable). Attributes: kind (\"free_fall\", \"thrust_parallel_to_heading\" or "
      "\"yaw_unobservable\"), time (s), index (the sample of a batch, -1 for a single one).",
      PyExc_RuntimeError, nullptr);
  m.add_object("InputError", py::handle(g_input_error).inc_ref());
  m.add_object("SingularityError", py::handle(g_singularity_error).inc_ref());

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::dict a;
      a["field"] = e.field();
      a["message"] = e.message();
      a["file"] = e.file();
      a["line"] = e.line();
      raise(g_input_error, e.what(), a);
    } catch (const flatness::SingularityError& e) {
      py::dict a;
      a["kind"] = kind_name(e.kind());
      a["time"] = e.time();
      a["index"] = -1;
      raise(g_singularity_error, e.what(), a);
    }
  });
}

// For batch maps: the error of sample `index`.
void raise_singularity(flatness::Singularity kind, double time, py::ssize_t index) {
  const flatness::SingularityError e(kind, time);
  const std::string what =
      index < 0 ? e.what() : "sample " + std::to_string(index) + ": " + e.what();
  py::dict a;
  a["kind"] = kind_name(kind);
  a["time"] = time;
  a["index"] = index;
  raise(g_singularity_error, what.c_str(), a);
  throw py::error_already_set();
}

}  // namespace flatflight::python

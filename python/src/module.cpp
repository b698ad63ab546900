// The compiled half of the Python package `flatflight` (flatflight._core; the pure-Python
// half, python/flatflight/, re-exports it). Thin: every number comes from the C++ library.
// One bind_<module>() per library module, registered in the order of the data flow so
// that each module's types exist before a later one names them (a default argument, a
// return type).
#include "bindings.hpp"

#ifndef FLATFLIGHT_VERSION
#error "FLATFLIGHT_VERSION (the CMake project version) must be defined"
#endif

PYBIND11_MODULE(_core, m) {
  namespace ffp = flatflight::python;
  m.doc() = "flatflight's C++ library: plan and fly aggressive quadrotor trajectories";
  m.attr("__version__") = FLATFLIGHT_VERSION;
  ffp::bind_errors(m);
  ffp::bind_math(m);
  ffp::bind_model(m);
  ffp::bind_trajectory(m);
  ffp::bind_flatness(m);
  ffp::bind_control(m);
  ffp::bind_planning(m);
  ffp::bind_sim(m);
  ffp::bind_io(m);
  ffp::bind_scenario(m);
}

#include "bindings.hpp"
namespace flatflight::python {
void bind_planning(py::module_&) {}
}  // namespace flatflight::python

#include "bindings.hpp"
namespace flatflight::python {
void bind_control(py::module_&) {}
}  // namespace flatflight::python

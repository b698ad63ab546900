#include "bindings.hpp"
namespace flatflight::python {
void bind_io(py::module_&) {}
}  // namespace flatflight::python

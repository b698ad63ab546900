#include "bindings.hpp"
namespace flatflight::python {
void bind_sim(py::module_&) {}
}  // namespace flatflight::python

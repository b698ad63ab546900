#pragma once
// What every binding source shares: one bind_<module>() per library module (each in its own
// bind_<module>.cpp, called in dependency order by module.cpp), and the conversions between
// numpy arrays and the library's Eigen types.
//
// Every conversion from Python checks shape and values and throws flatflight::InputError
// naming the argument, which reaches Python as ValueError (bind_errors.cpp): a wrong shape
// must never reach a fixed-size Eigen type or a RotorVector (capacity 8), where it would be
// undefined behaviour rather than an exception. Arrays handed back are float64 and
// C-contiguous; a matrix (e.g. R_WB) is indexed [row, column] as in the library.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/model/state.hpp"
#include "flatflight/model/vehicle.hpp"

namespace flatflight::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using BoolArray = py::array_t<bool, py::array::c_style>;

void bind_errors(py::module_& m);
void bind_math(py::module_& m);
void bind_model(py::module_& m);
void bind_trajectory(py::module_& m);
void bind_flatness(py::module_& m);
void bind_control(py::module_& m);
void bind_planning(py::module_& m);
void bind_sim(py::module_& m);
void bind_io(py::module_& m);
void bind_scenario(py::module_& m);

// ---- from Python -------------------------------------------------------------------------

// `value` as a float64 array whose shape matches `shape` (-1: any extent), every entry
// finite; InputError(field) otherwise ("must have shape (n, 3), got (4, 2)").
Array checked_array(const py::handle& value, std::initializer_list<py::ssize_t> shape,
                    const std::string& field);
// The same, accepting any of several numbers of dimensions (e.g. a single (3,) or many (n, 3)).
Array float_array(const py::handle& value, const std::string& field);

double finite_number(const py::handle& value, const std::string& field);
Eigen::Vector2d vector2(const py::handle& value, const std::string& field);
Eigen::Vector3d vector3(const py::handle& value, const std::string& field);
Eigen::Vector4d vector4(const py::handle& value, const std::string& field);
Eigen::Matrix3d matrix3(const py::handle& value, const std::string& field);
Eigen::VectorXd vector_any(const py::handle& value, const std::string& field);
std::vector<double> double_list(const py::handle& value, const std::string& field);
// Per-rotor values: `count` of them (-1: any count from 1 to model::kMaxRotors).
model::RotorVector rotor_vector(const py::handle& value, int count, const std::string& field);

// Rows of an (n, width) array, or of a (width,) array as one row; n given by `rows` (-1: any).
struct Rows {
  Array array;
  py::ssize_t count = 0;
  bool single = false;  // the input was one row, (width,)
  const double* row(py::ssize_t k) const { return array.data() + k * width; }
  py::ssize_t width = 0;
};
Rows checked_rows(const py::handle& value, py::ssize_t width, py::ssize_t rows,
                  const std::string& field);

// The number of samples of a batch argument: a float or a 0-d array is one (single true).
struct Times {
  Array array;
  bool single = false;
  py::ssize_t size() const { return array.size(); }
  double operator[](py::ssize_t k) const { return array.data()[k]; }
};
Times checked_times(const py::handle& value, const std::string& field);

// InputError(field + ".rotor_speeds") unless the state / command has one speed per rotor of
// the vehicle (the library indexes rotors by the vehicle's count).
void check_state(const model::Vehicle& vehicle, const model::State& state,
                 const std::string& field);
void check_command(const model::Vehicle& vehicle, const model::Command& command,
                   const std::string& field);

// A derivative order given as 2, 3, 4 or "acc", "jerk", "snap"; InputError(field) otherwise.
int order_argument(const py::handle& order, const std::string& field);

// Points given one per row (n, dimension) as the library's one per column.
Eigen::MatrixXd columns_of_rows(const py::handle& rows, const std::string& field);

// ---- to Python ---------------------------------------------------------------------------

Array new_array(std::initializer_list<py::ssize_t> shape);
// Copies; a matrix comes back row-major ([row, column] as in Eigen).
Array vector_array(const Eigen::Ref<const Eigen::VectorXd>& v);
Array matrix_array(const Eigen::Ref<const Eigen::MatrixXd>& m);
Array to_array(const std::vector<double>& v);
Array readonly(Array a);

// A writable numpy view of a member of a bound object (`owner` keeps it alive): a Vector3d,
// Matrix3d (strided, [row, column]) or RotorVector. For def_property getters.
py::array view(Eigen::Vector3d& v, py::handle owner);
py::array view(Eigen::Vector4d& v, py::handle owner);
py::array view(Eigen::Matrix3d& m, py::handle owner);
py::array view(model::RotorVector& v, py::handle owner);

// Writes matrix m into out[0..8] row-major.
inline void put_matrix(const Eigen::Matrix3d& m, double* out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[3 * i + j] = m(i, j);
}
inline Eigen::Matrix3d get_matrix(const double* in) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = in[3 * i + j];
  return m;
}

// "(4, 2)" for error messages.
std::string shape_text(const py::array& a);
std::string repr_vector(const Eigen::Ref<const Eigen::VectorXd>& v);
std::string repr_number(double v);

}  // namespace flatflight::python

namespace flatflight::python {

inline void assign(Eigen::Vector3d& to, const py::handle& v, const std::string& f) {
  to = vector3(v, f);
}
inline void assign(Eigen::Vector4d& to, const py::handle& v, const std::string& f) {
  to = vector4(v, f);
}
inline void assign(Eigen::Matrix3d& to, const py::handle& v, const std::string& f) {
  to = matrix3(v, f);
}
inline void assign(model::RotorVector& to, const py::handle& v, const std::string& f) {
  to = rotor_vector(v, -1, f);
}

// A read-write array member of a bound value type: reading gives a writable view into the
// object (so `state.position[2] = 1.0` changes the state), assigning checks shape and values.
template <class T, class M, class... Extra>
void array_member(py::class_<T, Extra...>& c, const char* name, M T::*member, const char* doc) {
  c.def_property(
      name, [member](py::object self) { return view(self.cast<T&>().*member, self); },
      [member, name](T& t, const py::object& v) { assign(t.*member, v, name); }, doc);
}

}  // namespace flatflight::python

namespace flatflight::python {
// Raises flatflight.SingularityError for sample `index` of a batch (needs the GIL).
[[noreturn]] void raise_singularity(flatness::Singularity kind, double time, py::ssize_t index);
}  // namespace flatflight::python

namespace flatflight::python {

// Named output arrays of n samples, declared first, then made at once by allocate() and
// filled through raw pointers (with the GIL released), then handed back as a dict. For one
// sample (single) the leading axis is dropped: a column of numbers becomes a float, an (n, 3)
// column a (3,) array.
//
// Fresh columns are views into one block (not one allocation each): a batch of 10^5 samples
// writes tens of MB, and fresh pages cost a page fault each (4 KiB pages: about 9 us per
// fault in a VM, 8x the flatness map itself). A block of 2 MiB or more is mapped with
// transparent huge pages advised and, once freed, kept for the next call of a similar size;
// every column keeps the block alive. allocate(out) writes into the caller's arrays instead.
class Columns {
 public:
  Columns(py::ssize_t n, bool single) : n_(n), single_(single) {}
  py::ssize_t size() const { return n_; }
  bool single() const { return single_; }
  // A float64 column of shape (n, *item); `data` is set by allocate().
  void add(const std::string& name, double*& data, std::initializer_list<py::ssize_t> item = {});
  void add(const std::string& name, bool*& data);
  void add(const std::string& name, std::int32_t*& data);
  // Makes every declared column: fresh (out is None) or the arrays of the dict `out`, which
  // must hold exactly the declared names, each a writeable C-contiguous array of the
  // column's dtype and shape (InputError("out.<name>") otherwise; one sample refuses out).
  void allocate(const py::object& out = py::none());
  py::dict finish() const;

 private:
  struct Spec {
    std::string name;
    char kind;  // 'f' float64, 'b' bool, 'i' int32
    std::vector<py::ssize_t> shape;
    void** data;
  };
  void declare(const std::string& name, char kind, std::initializer_list<py::ssize_t> item,
               void** data);
  py::ssize_t n_;
  bool single_;
  std::vector<Spec> specs_;
  std::vector<std::pair<std::string, py::array>> columns_;
};

}  // namespace flatflight::python

#include <memory>
#include <optional>

#include "flatflight/control/controller.hpp"
#include "flatflight/control/sequencer.hpp"

namespace flatflight::python {

// A controller as Python holds it: the library's AnyController (what the simulator, the
// sequencer and Monte Carlo take) and the vehicle it was built for (whose flatness map turns a
// Trajectory into references). Each controller class is a subclass with its typed object.
struct ControllerHandle {
  ControllerHandle(control::AnyController c, model::Vehicle v, std::string kind)
      : controller(std::move(c)), vehicle(std::move(v)), name(std::move(kind)) {}
  virtual ~ControllerHandle() = default;
  control::AnyController controller;
  model::Vehicle vehicle;
  std::string name;
};

// A Python object kept alive by C++ (a callable in a std::function that the library may copy
// on any thread): copies share it; the last one releases it under the GIL.
struct PyObjectRef {
  explicit PyObjectRef(py::object o)
      : object(new py::object(std::move(o)), [](py::object* p) {
          py::gil_scoped_acquire gil;
          delete p;
        }) {}
  std::shared_ptr<py::object> object;
};

// What a vehicle (or a sequencer phase) tracks, from Python: None (empty), a Reference (held),
// a Trajectory (its flatness reference for `vehicle`, control::reference_at) or a callable
// t -> Reference (called under the GIL; t is phase-local in a sequencer phase).
control::ReferenceFunction reference_function(const py::object& reference,
                                              const model::Vehicle& vehicle,
                                              const std::string& field);

}  // namespace flatflight::python

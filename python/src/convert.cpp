// numpy <-> Eigen conversions with checked shapes and values (bindings.hpp).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bindings.hpp"
#include "flatflight/error.hpp"

namespace flatflight::python {

namespace {

// Anything numpy can read as float64, else InputError (a string, a ragged list, None).
Array as_float64(const py::handle& value, const std::string& field) {
  if (value.is_none()) throw InputError(field, "is required (got None)");
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value)) {
    throw InputError(field, "must be a number or an array of numbers, got a string");
  }
  // array_t::ensure clears the Python error it may raise (a ragged list, an object that is not
  // a number); the message below replaces it.
  if (Array a = Array::ensure(value)) return a;
  throw InputError(field, "must be a number or an array of numbers, got " +
                              std::string(py::str(py::type::of(value).attr("__name__"))));
}

void require_all_finite(const Array& a, const std::string& field) {
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(d[i])) {
      if (a.ndim() == 0) throw InputError(field, "must be a finite number");
      // The index of the first bad entry, in the array's own shape.
      std::string index;
      py::ssize_t rest = i;
      for (py::ssize_t k = a.ndim() - 1; k >= 0; --k) {
        index = std::to_string(rest % a.shape(k)) + (index.empty() ? "" : ", " + index);
        rest /= a.shape(k);
      }
      throw InputError(field + "[" + index + "]", "must be a finite number");
    }
  }
}

std::string wanted_shape(std::initializer_list<py::ssize_t> shape) {
  std::string s = "(";
  bool first = true;
  for (const py::ssize_t e : shape) {
    if (!first) s += ", ";
    s += e < 0 ? "n" : std::to_string(e);
    first = false;
  }
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    if (k) s += ", ";
    s += std::to_string(a.shape(k));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

Array float_array(const py::handle& value, const std::string& field) {
  Array a = as_float64(value, field);
  require_all_finite(a, field);
  return a;
}

Array checked_array(const py::handle& value, std::initializer_list<py::ssize_t> shape,
                    const std::string& field) {
  Array a = as_float64(value, field);
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  py::ssize_t k = 0;
  for (const py::ssize_t e : shape) {
    if (!ok) break;
    ok = e < 0 || a.shape(k) == e;
    ++k;
  }
  if (!ok) {
    throw InputError(field, "must have shape " + wanted_shape(shape) + ", got " + shape_text(a));
  }
  require_all_finite(a, field);
  return a;
}

double finite_number(const py::handle& value, const std::string& field) {
  return checked_array(value, {}, field).data()[0];
}

Eigen::Vector2d vector2(const py::handle& value, const std::string& field) {
  const Array a = checked_array(value, {2}, field);
  return {a.data()[0], a.data()[1]};
}

Eigen::Vector3d vector3(const py::handle& value, const std::string& field) {
  const Array a = checked_array(value, {3}, field);
  return {a.data()[0], a.data()[1], a.data()[2]};
}

Eigen::Vector4d vector4(const py::handle& value, const std::string& field) {
  const Array a = checked_array(value, {4}, field);
  return {a.data()[0], a.data()[1], a.data()[2], a.data()[3]};
}

Eigen::Matrix3d matrix3(const py::handle& value, const std::string& field) {
  return get_matrix(checked_array(value, {3, 3}, field).data());
}

Eigen::VectorXd vector_any(const py::handle& value, const std::string& field) {
  const Array a = checked_array(value, {-1}, field);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

std::vector<double> double_list(const py::handle& value, const std::string& field) {
  const Array a = checked_array(value, {-1}, field);
  return {a.data(), a.data() + a.size()};
}

model::RotorVector rotor_vector(const py::handle& value, int count, const std::string& field) {
  const Array a = checked_array(value, {-1}, field);
  if (count >= 0 && a.size() != count) {
    throw InputError(field, "needs one value per rotor: " + std::to_string(count) + ", got " +
                                std::to_string(a.size()));
  }
  if (a.size() < 1 || a.size() > model::kMaxRotors) {
    throw InputError(field, "needs 1 to " + std::to_string(model::kMaxRotors) +
                                " values (one per rotor), got " + std::to_string(a.size()));
  }
  model::RotorVector v(a.size());
  for (py::ssize_t i = 0; i < a.size(); ++i) v[i] = a.data()[i];
  return v;
}

Rows checked_rows(const py::handle& value, py::ssize_t width, py::ssize_t rows,
                  const std::string& field) {
  Rows r;
  r.array = as_float64(value, field);
  r.width = width;
  if (r.array.ndim() == 1 && r.array.shape(0) == width && rows < 0) {
    r.single = true;
    r.count = 1;
  } else if (r.array.ndim() == 2 && r.array.shape(1) == width &&
             (rows < 0 || r.array.shape(0) == rows)) {
    r.count = r.array.shape(0);
  } else {
    const std::string n = rows < 0 ? "n" : std::to_string(rows);
    throw InputError(field, "must have shape (" + n + ", " + std::to_string(width) + ")" +
                                (rows < 0 ? " or (" + std::to_string(width) + ",)" : "") +
                                ", got " + shape_text(r.array));
  }
  require_all_finite(r.array, field);
  return r;
}

Times checked_times(const py::handle& value, const std::string& field) {
  Times t;
  t.array = as_float64(value, field);
  if (t.array.ndim() > 1) {
    throw InputError(field,
                     "must be a number or a 1-D array of times, got shape " + shape_text(t.array));
  }
  t.single = t.array.ndim() == 0;
  require_all_finite(t.array, field);
  return t;
}

Array new_array(std::initializer_list<py::ssize_t> shape) {
  return Array(std::vector<py::ssize_t>(shape));
}

Array vector_array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Array out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

Array matrix_array(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  Array out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto o = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) o(i, j) = m(i, j);
  return out;
}

Array to_array(const std::vector<double>& v) {
  Array out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

Array readonly(Array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

namespace {
constexpr py::ssize_t kDouble = static_cast<py::ssize_t>(sizeof(double));
}

py::array view(Eigen::Vector3d& v, py::handle owner) {
  return py::array_t<double>({py::ssize_t{3}}, {kDouble}, v.data(), owner);
}

py::array view(Eigen::Vector4d& v, py::handle owner) {
  return py::array_t<double>({py::ssize_t{4}}, {kDouble}, v.data(), owner);
}

py::array view(Eigen::Matrix3d& m, py::handle owner) {
  // Eigen stores columns: element (i, j) is at i + 3 j.
  return py::array_t<double>({py::ssize_t{3}, py::ssize_t{3}}, {kDouble, 3 * kDouble}, m.data(),
                             owner);
}

py::array view(model::RotorVector& v, py::handle owner) {
  return py::array_t<double>({static_cast<py::ssize_t>(v.size())}, {kDouble}, v.data(), owner);
}

std::string repr_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string repr_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + repr_number(v[i]);
  return s + "]";
}

}  // namespace flatflight::python

namespace flatflight::python {

double* Columns::add(const std::string& name, std::initializer_list<py::ssize_t> item) {
  std::vector<py::ssize_t> shape{n_};
  shape.insert(shape.end(), item.begin(), item.end());
  Array a(shape);
  double* p = a.mutable_data();
  columns_.emplace_back(name, std::move(a));
  return p;
}

bool* Columns::add_bool(const std::string& name) {
  BoolArray a(n_);
  bool* p = a.mutable_data();
  columns_.emplace_back(name, std::move(a));
  return p;
}

std::int32_t* Columns::add_int(const std::string& name) {
  py::array_t<std::int32_t> a(n_);
  std::int32_t* p = a.mutable_data();
  columns_.emplace_back(name, std::move(a));
  return p;
}

py::dict Columns::finish() const {
  py::dict d;
  for (const auto& [name, a] : columns_) {
    if (!single_) {
      d[py::str(name)] = a;
    } else if (a.ndim() == 1) {
      d[py::str(name)] = a.attr("item")(0);  // a Python float, bool or int
    } else {
      d[py::str(name)] = a[py::int_(0)];
    }
  }
  return d;
}

}  // namespace flatflight::python

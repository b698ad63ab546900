// numpy <-> Eigen conversions with checked shapes and values (bindings.hpp).
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// True when every entry is finite, in one branch-free pass the compiler vectorizes: x * 0 is
// (+-)0 for a finite x and NaN for an infinite or NaN one; eight lanes of sums, since a
// single floating-point sum may not be reordered.
bool all_finite(const double* d, py::ssize_t n) {
  double lane[8] = {};
  py::ssize_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int j = 0; j < 8; ++j) lane[j] += d[i + j] * 0.0;
  }
  double sum = 0.0;
  for (; i < n; ++i) sum += d[i] * 0.0;
  for (const double l : lane) sum += l;
  return sum == 0.0;
}

void require_all_finite(const Array& a, const std::string& field) {
  const double* d = a.data();
  if (all_finite(d, a.size())) return;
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

namespace {

// Output blocks of kLargeBlock bytes or more: anonymous mappings with huge pages advised (a
// fresh 64 MiB block costs 32 faults instead of 16384), and one freed block kept for the next
// call that needs between half of it and all of it. Taken and given back under the GIL (the
// capsule's destructor runs under it), so the cache needs no lock.
constexpr std::size_t kLargeBlock = std::size_t{2} << 20;

struct Block {
  void* data = nullptr;
  std::size_t bytes = 0;
};
Block cached_block;

Block take_block(std::size_t bytes) {
  bytes = (bytes + kLargeBlock - 1) / kLargeBlock * kLargeBlock;
  if (cached_block.data) {
    Block b = cached_block;
    cached_block = {};
    if (b.bytes >= bytes && b.bytes / 2 <= bytes) return b;
    munmap(b.data, b.bytes);
  }
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  // Advice only: without transparent huge pages the block still works, with 4 KiB faults.
  (void)madvise(p, bytes, MADV_HUGEPAGE);
  return {p, bytes};
}

void give_block(Block b) {
  if (cached_block.data) munmap(cached_block.data, cached_block.bytes);
  cached_block = b;
}

std::size_t item_bytes(char kind) {
  return kind == 'f' ? sizeof(double) : kind == 'i' ? sizeof(std::int32_t) : sizeof(bool);
}

py::dtype dtype_of(char kind) {
  return kind == 'f'   ? py::dtype::of<double>()
         : kind == 'i' ? py::dtype::of<std::int32_t>()
                       : py::dtype::of<bool>();
}

std::string shape_of(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

void Columns::declare(const std::string& name, char kind, std::initializer_list<py::ssize_t> item,
                      void** data) {
  std::vector<py::ssize_t> shape{n_};
  shape.insert(shape.end(), item.begin(), item.end());
  specs_.push_back({name, kind, std::move(shape), data});
}

void Columns::add(const std::string& name, double*& data, std::initializer_list<py::ssize_t> item) {
  declare(name, 'f', item, reinterpret_cast<void**>(&data));
}

void Columns::add(const std::string& name, bool*& data) {
  declare(name, 'b', {}, reinterpret_cast<void**>(&data));
}

void Columns::add(const std::string& name, std::int32_t*& data) {
  declare(name, 'i', {}, reinterpret_cast<void**>(&data));
}

void Columns::allocate(const py::object& out) {
  columns_.clear();
  if (!out.is_none()) {
    if (single_) throw InputError("out", "applies to arrays of samples, not to one sample");
    if (!py::isinstance<py::dict>(out)) {
      throw InputError("out", "must be a dict of arrays (a previous result of the same call)");
    }
    const auto d = out.cast<py::dict>();
    std::string names;
    for (const Spec& s : specs_) names += (names.empty() ? "" : ", ") + s.name;
    for (const auto& [key, value] : d) {
      const std::string k = py::str(key);
      bool known = false;
      for (const Spec& s : specs_) known = known || s.name == k;
      if (!known) throw InputError("out." + k, "is not an output of this call (" + names + ")");
    }
    for (const Spec& s : specs_) {
      const std::string field = "out." + s.name;
      if (!d.contains(s.name)) throw InputError(field, "is required (outputs: " + names + ")");
      const py::object value = d[py::str(s.name)];
      if (!py::isinstance<py::array>(value)) throw InputError(field, "must be a numpy array");
      auto a = value.cast<py::array>();
      const bool shape_ok = a.ndim() == static_cast<py::ssize_t>(s.shape.size()) &&
                            std::equal(s.shape.begin(), s.shape.end(), a.shape());
      const bool dtype_ok = s.kind == 'f'   ? py::isinstance<py::array_t<double>>(a)
                            : s.kind == 'i' ? py::isinstance<py::array_t<std::int32_t>>(a)
                                            : py::isinstance<py::array_t<bool>>(a);
      if (!dtype_ok || !shape_ok) {
        throw InputError(field, "must be a " + std::string(py::str(dtype_of(s.kind))) +
                                    " array of shape " + shape_of(s.shape) + ", got " +
                                    std::string(py::str(a.dtype())) + " " + shape_text(a));
      }
      if (!(a.flags() & py::array::c_style) || !a.writeable()) {
        throw InputError(field, "must be writeable and C-contiguous");
      }
      *s.data = a.mutable_data();
      columns_.emplace_back(s.name, std::move(a));
    }
    return;
  }
  if (single_) {
    // One sample: small arrays of its own per column (no block to keep alive).
    for (const Spec& s : specs_) {
      py::array a(dtype_of(s.kind), s.shape);
      *s.data = a.mutable_data();
      columns_.emplace_back(s.name, std::move(a));
    }
    return;
  }
  // One block, each column at a 64-byte boundary (a cache line).
  std::vector<std::size_t> offsets;
  std::size_t bytes = 0;
  for (const Spec& s : specs_) {
    std::size_t size = item_bytes(s.kind);
    for (const py::ssize_t e : s.shape) size *= static_cast<std::size_t>(e);
    offsets.push_back(bytes);
    bytes += (size + 63) / 64 * 64;
  }
  py::object base;
  char* data = nullptr;
  if (bytes >= kLargeBlock) {
    const Block b = take_block(bytes);
    auto* owned = new Block(b);
    base = py::capsule(owned, [](void* p) {
      auto* block = static_cast<Block*>(p);
      give_block(*block);
      delete block;
    });
    data = static_cast<char*>(b.data);
  } else {
    // Small: numpy's own allocation (malloc reuses its memory); 64 spare bytes to align.
    py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(bytes + 64));
    const auto address = reinterpret_cast<std::uintptr_t>(a.mutable_data());
    data = reinterpret_cast<char*>(a.mutable_data()) + ((64 - address % 64) % 64);
    base = std::move(a);
  }
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const Spec& s = specs_[i];
    void* p = data + offsets[i];
    *s.data = p;
    columns_.emplace_back(s.name, py::array(dtype_of(s.kind), s.shape, p, base));
  }
}

py::dict Columns::finish() const {
  py::dict d;
  for (const auto& [name, a] : columns_) {
    if (!single_) {
      d[py::str(name)] = a;
    } else if (a.ndim() == 1) {
      // A Python float, bool or int.
      const void* p = a.data();
      if (py::isinstance<py::array_t<double>>(a)) {
        d[py::str(name)] = py::float_(*static_cast<const double*>(p));
      } else if (py::isinstance<py::array_t<bool>>(a)) {
        d[py::str(name)] = py::bool_(*static_cast<const bool*>(p));
      } else {
        d[py::str(name)] = py::int_(*static_cast<const std::int32_t*>(p));
      }
    } else {
      d[py::str(name)] = a[py::int_(0)];
    }
  }
  return d;
}

}  // namespace flatflight::python

// math/so3.hpp: hat/vee, exp/log on SO(3), Z-X-Y Euler angles, quaternions (w, x, y, z).
// Each conversion takes one value or an array of them along a leading axis: a rotation is
// (3, 3) or (n, 3, 3), a vector (3,) or (n, 3), a quaternion (4,) or (n, 4).
#include <random>
#include <stdexcept>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::python {

namespace {

// One item of shape `item` or many, (n, *item); returns the count and whether it was one.
struct Batch {
  Array array;
  py::ssize_t count = 1;
  bool single = true;
  py::ssize_t stride = 1;  // numbers per item
};

Batch checked_batch(const py::handle& value, std::initializer_list<py::ssize_t> item,
                    const std::string& field) {
  Batch b;
  b.array = float_array(value, field);
  const auto nd = static_cast<py::ssize_t>(item.size());
  const py::ssize_t extra = b.array.ndim() - nd;
  bool ok = extra == 0 || extra == 1;
  py::ssize_t k = 0;
  for (const py::ssize_t e : item) {
    if (!ok) break;
    ok = b.array.shape(extra + k) == e;
    b.stride *= e;
    ++k;
  }
  if (!ok) {
    std::string one = "(";
    std::string many = "(n";
    k = 0;
    for (const py::ssize_t e : item) {
      one += (k ? ", " : "") + std::to_string(e);
      many += ", " + std::to_string(e);
      ++k;
    }
    if (nd == 1) one += ",";
    throw InputError(field,
                     "must have shape " + one + ") or " + many + "), got " + shape_text(b.array));
  }
  b.single = extra == 0;
  b.count = b.single ? 1 : b.array.shape(0);
  return b;
}

Array output_like(const Batch& b, std::initializer_list<py::ssize_t> item) {
  std::vector<py::ssize_t> shape;
  if (!b.single) shape.push_back(b.count);
  shape.insert(shape.end(), item.begin(), item.end());
  return Array(shape);
}

// f(const double* in, double* out) for each item, with the GIL released for large batches.
template <class F>
Array map_batch(const py::handle& value, std::initializer_list<py::ssize_t> in_item,
                std::initializer_list<py::ssize_t> out_item, const std::string& field, F f) {
  const Batch b = checked_batch(value, in_item, field);
  Array out = output_like(b, out_item);
  py::ssize_t out_stride = 1;
  for (const py::ssize_t e : out_item) out_stride *= e;
  const double* in = b.array.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < b.count; ++k) f(in + k * b.stride, o + k * out_stride);
  }
  return out;
}

Eigen::Vector3d get3(const double* p) {
  return {p[0], p[1], p[2]};
}
void put3(const Eigen::Vector3d& v, double* o) {
  o[0] = v[0];
  o[1] = v[1];
  o[2] = v[2];
}

}  // namespace

void bind_math(py::module_& m) {
  m.def(
      "hat",
      [](const py::object& a) {
        return map_batch(a, {3}, {3, 3}, "a",
                         [](const double* in, double* o) { put_matrix(math::hat(get3(in)), o); });
      },
      py::arg("a"), "hat(a) b = a x b: the skew-symmetric (3, 3) matrix of a (3,) or (n, 3).");
  m.def(
      "vee",
      [](const py::object& M) {
        return map_batch(M, {3, 3}, {3}, "m",
                         [](const double* in, double* o) { put3(math::vee(get_matrix(in)), o); });
      },
      py::arg("m"), "The inverse of hat, of the skew-symmetric part of m: (3,) or (n, 3).");
  m.def(
      "exp_so3",
      [](const py::object& phi) {
        return map_batch(phi, {3}, {3, 3}, "phi", [](const double* in, double* o) {
          put_matrix(math::exp_so3(get3(in)), o);
        });
      },
      py::arg("phi"),
      "exp(hat(phi)), Rodrigues' formula: rotation matrices for rotation vectors (rad).");
  m.def(
      "log_so3",
      [](const py::object& R) {
        return map_batch(R, {3, 3}, {3}, "R", [](const double* in, double* o) {
          put3(math::log_so3(get_matrix(in)), o);
        });
      },
      py::arg("R"), "Principal logarithm: the rotation vector phi, |phi| in [0, pi] rad.");
  m.def(
      "rotation_angle",
      [](const py::object& R) -> py::object {
        Array a = map_batch(R, {3, 3}, {}, "R", [](const double* in, double* o) {
          o[0] = math::rotation_angle(get_matrix(in));
        });
        if (a.ndim() == 0) return py::float_(a.data()[0]);
        return a;
      },
      py::arg("R"),
      "Rotation angle in [0, pi] rad of R: a float for one (3, 3), (n,) for (n, 3, 3).");
  m.def(
      "project_to_so3",
      [](const py::object& M) {
        return map_batch(M, {3, 3}, {3, 3}, "m", [](const double* in, double* o) {
          put_matrix(math::project_to_so3(get_matrix(in)), o);
        });
      },
      py::arg("m"), "The nearest rotation matrix in the Frobenius norm (SVD, det +1).");
  m.def(
      "euler_zxy_from_rotation",
      [](const py::object& R) {
        return map_batch(R, {3, 3}, {3}, "R", [](const double* in, double* o) {
          const math::EulerZXY e = math::euler_zxy_from_rotation(get_matrix(in));
          o[0] = e.roll;
          o[1] = e.pitch;
          o[2] = e.yaw;
        });
      },
      py::arg("R"),
      "Z-X-Y Euler angles (roll, pitch, yaw) in rad of R = Rz(yaw) Rx(roll) Ry(pitch): (3,) "
      "or (n, 3). At roll = +-pi/2 pitch is 0 and yaw takes the whole rotation about z.");
  m.def(
      "rotation_from_euler_zxy",
      [](const py::object& angles) {
        return map_batch(angles, {3}, {3, 3}, "angles", [](const double* in, double* o) {
          put_matrix(math::rotation_from_euler_zxy({in[0], in[1], in[2]}), o);
        });
      },
      py::arg("angles"), "R = Rz(yaw) Rx(roll) Ry(pitch) from (roll, pitch, yaw) in rad.");
  m.def(
      "euler_zxy_rates_to_body_rates",
      [](const py::object& angles) {
        return map_batch(angles, {3}, {3, 3}, "angles", [](const double* in, double* o) {
          put_matrix(math::euler_zxy_rates_to_body_rates({in[0], in[1], in[2]}), o);
        });
      },
      py::arg("angles"),
      "W with omega_B = W [roll_rate, pitch_rate, yaw_rate], at (roll, pitch, yaw) in rad.");
  m.def(
      "quaternion_wxyz_from_rotation",
      [](const py::object& R) {
        return map_batch(R, {3, 3}, {4}, "R", [](const double* in, double* o) {
          const Eigen::Vector4d q = math::quaternion_wxyz_from_rotation(get_matrix(in));
          for (int i = 0; i < 4; ++i) o[i] = q[i];
        });
      },
      py::arg("R"), "Unit quaternions (w, x, y, z), w >= 0, of rotation matrices: (4,) or (n, 4).");
  m.def(
      "rotation_from_quaternion_wxyz",
      [](const py::object& q) {
        return map_batch(q, {4}, {3, 3}, "q_wxyz", [](const double* in, double* o) {
          const Eigen::Vector4d v(in[0], in[1], in[2], in[3]);
          // The library's std::invalid_argument for a zero quaternion, as bad input here.
          if (!(v.squaredNorm() > 0.0)) throw InputError("q_wxyz", "must not be zero");
          put_matrix(math::rotation_from_quaternion_wxyz(v), o);
        });
      },
      py::arg("q_wxyz"), "Rotation matrices of quaternions (w, x, y, z) (normalised first).");
  m.def(
      "random_rotations",
      [](long count, std::uint64_t seed) {
        if (count < 1 || count > 100'000'000) {
          throw InputError("count", "must be in [1, 1e8], got " + std::to_string(count));
        }
        Array out = new_array({count, 3, 3});
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          std::mt19937_64 gen(seed);
          for (long k = 0; k < count; ++k) put_matrix(math::random_rotation(gen), o + 9 * k);
        }
        return out;
      },
      py::arg("count"), py::arg("seed") = 1,
      "count rotations drawn uniformly on SO(3) (Haar measure) from std::mt19937_64(seed): "
      "(count, 3, 3).");
}

}  // namespace flatflight::python

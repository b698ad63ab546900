// flatness/: the flat outputs, the flatness map forward and inverse over arrays of samples
// in one call (3D and planar), feasibility, time scaling, the built-in references.
//
// Batch maps take their samples either as a Trajectory and an array of times, or as a dict
// of arrays named as FlatOutput's fields (position, velocity, ..., (n, 3); yaw, ..., (n,));
// missing fields are zero. They loop in C++ with the GIL released and return a dict of
// arrays with a leading axis of n samples (none for a single sample).
#include <pybind11/stl.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "bindings.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/planar.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/flatness/time_scaling.hpp"

namespace flatflight::python {

namespace {

using flatness::FlatOutput;
using flatness::Singularity;
using trajectory::PiecewisePolynomial;

constexpr std::array<const char*, 6> kVectorKeys = {"position", "velocity", "acceleration",
                                                    "jerk",     "snap",     "crackle"};
constexpr std::array<const char*, 4> kYawKeys = {"yaw", "yaw_rate", "yaw_acceleration", "yaw_jerk"};

Eigen::Vector3d FlatOutput::*const kVectorMembers[6] = {
    &FlatOutput::position, &FlatOutput::velocity, &FlatOutput::acceleration,
    &FlatOutput::jerk,     &FlatOutput::snap,     &FlatOutput::crackle};
double FlatOutput::*const kYawMembers[4] = {&FlatOutput::yaw, &FlatOutput::yaw_rate,
                                            &FlatOutput::yaw_acceleration, &FlatOutput::yaw_jerk};

// Reads keys of a dict of sample arrays: vectors (n, width) or (width,), numbers (n,) or a
// number; every key must agree on n. Unknown keys are refused unless listed in `ignored`.
class SampleDict {
 public:
  SampleDict(const py::dict& d, const std::string& name, std::vector<std::string> vectors,
             py::ssize_t width, std::vector<std::string> numbers, std::vector<std::string> ignored)
      : name_(name), width_(width) {
    if (d.empty()) throw InputError(name, "holds no samples (an empty dict)");
    for (const auto& [key, value] : d) {
      if (!py::isinstance<py::str>(key)) throw InputError(name, "keys must be strings");
      const std::string k = key.cast<std::string>();
      const std::string field = name + "." + k;
      if (contains(vectors, k)) {
        const Rows r = checked_rows(value, width, -1, field);
        agree(field, r.count, r.single);
        vectors_.emplace_back(k, r.array);
      } else if (contains(numbers, k)) {
        const Times t = checked_times(value, field);
        agree(field, t.size(), t.single);
        numbers_.emplace_back(k, t.array);
      } else if (!contains(ignored, k)) {
        std::string known;
        for (const auto& v : vectors) known += (known.empty() ? "" : ", ") + v;
        for (const auto& v : numbers) known += ", " + v;
        throw InputError(field, "unknown key (expected " + known + ")");
      }
    }
    if (n_ < 0) throw InputError(name, "holds none of the expected keys");
  }
  py::ssize_t size() const { return n_; }
  bool single() const { return single_; }
  // The key's data (row-major), or nullptr when it was not given.
  const double* vector(const std::string& key) const { return find(vectors_, key); }
  const double* number(const std::string& key) const { return find(numbers_, key); }
  const double* required_vector(const std::string& key) const {
    if (const double* p = vector(key)) return p;
    throw InputError(name_ + "." + key, "is required");
  }
  const double* required_number(const std::string& key) const {
    if (const double* p = number(key)) return p;
    throw InputError(name_ + "." + key, "is required");
  }

 private:
  static bool contains(const std::vector<std::string>& v, const std::string& k) {
    return std::find(v.begin(), v.end(), k) != v.end();
  }
  static const double* find(const std::vector<std::pair<std::string, Array>>& v,
                            const std::string& k) {
    for (const auto& [key, a] : v)
      if (key == k) return a.data();
    return nullptr;
  }
  void agree(const std::string& field, py::ssize_t n, bool single) {
    if (n_ < 0) {
      n_ = n;
      single_ = single;
    } else if (n != n_ || single != single_) {
      throw InputError(field,
                       "has " + std::to_string(n) + " samples, other keys " + std::to_string(n_));
    }
  }
  std::string name_;
  py::ssize_t width_;
  py::ssize_t n_ = -1;
  bool single_ = false;
  std::vector<std::pair<std::string, Array>> vectors_, numbers_;
};

// The samples of a batch call: a Trajectory at times t, a FlatOutput, or a dict of arrays.
class FlatSamples {
 public:
  FlatSamples(const py::object& flat, const py::object& t) {
    if (py::isinstance<PiecewisePolynomial>(flat)) {
      trajectory_ = &flat.cast<const PiecewisePolynomial&>();
      if (t.is_none()) throw InputError("t", "is required with a trajectory");
      times_ = checked_times(t, "t");
      n_ = times_.size();
      single_ = times_.single;
      // The sampler's own checks (dimension 3 or 4, not empty), before the loop.
      if (trajectory_->empty()) throw InputError("trajectory", "has no pieces");
      if (trajectory_->dimension() != 3 && trajectory_->dimension() != 4) {
        throw InputError("trajectory",
                         "must have 3 (x, y, z) or 4 (x, y, z, yaw) dimensions, has " +
                             std::to_string(trajectory_->dimension()));
      }
      return;
    }
    if (!t.is_none()) throw InputError("t", "applies to a trajectory only, not to given samples");
    if (py::isinstance<FlatOutput>(flat)) {
      one_ = flat.cast<FlatOutput>();
      n_ = 1;
      single_ = true;
      return;
    }
    if (!py::isinstance<py::dict>(flat)) {
      throw InputError("flat", "must be a Trajectory, a FlatOutput or a dict of sample arrays");
    }
    std::vector<std::string> vectors(kVectorKeys.begin(), kVectorKeys.end());
    std::vector<std::string> numbers(kYawKeys.begin(), kYawKeys.end());
    numbers.push_back("time");
    dict_.emplace(flat.cast<py::dict>(), "flat", vectors, 3, numbers, std::vector<std::string>{});
    n_ = dict_->size();
    single_ = dict_->single();
    for (std::size_t i = 0; i < 6; ++i) vec_[i] = dict_->vector(kVectorKeys[i]);
    for (std::size_t i = 0; i < 4; ++i) yaw_[i] = dict_->number(kYawKeys[i]);
    time_ = dict_->number("time");
  }
  py::ssize_t size() const { return n_; }
  bool single() const { return single_; }

  FlatOutput at(py::ssize_t k) const {
    if (trajectory_) return flatness::sample_flat_output(*trajectory_, times_[k]);
    if (!dict_) return one_;
    FlatOutput f;
    for (std::size_t i = 0; i < 6; ++i) {
      if (const double* p = vec_[i]) f.*kVectorMembers[i] = Eigen::Vector3d(p + 3 * k);
    }
    for (std::size_t i = 0; i < 4; ++i) {
      if (const double* p = yaw_[i]) f.*kYawMembers[i] = p[k];
    }
    if (time_) f.time = time_[k];
    return f;
  }

 private:
  const PiecewisePolynomial* trajectory_ = nullptr;
  Times times_;
  FlatOutput one_;
  std::optional<SampleDict> dict_;
  std::array<const double*, 6> vec_{};
  std::array<const double*, 4> yaw_{};
  const double* time_ = nullptr;
  py::ssize_t n_ = 0;
  bool single_ = false;
};

// Writes FlatOutputs into columns named as its fields. The column structs below hold the
// pointers Columns::allocate sets: never const (allocate writes them after construction).
struct FlatOutputColumns {
  explicit FlatOutputColumns(Columns& c) {
    c.add("time", time);
    for (std::size_t i = 0; i < 6; ++i) c.add(kVectorKeys[i], vec[i], {3});
    for (std::size_t i = 0; i < 4; ++i) c.add(kYawKeys[i], yaw[i]);
  }
  void put(py::ssize_t k, const FlatOutput& f) const {
    time[k] = f.time;
    for (std::size_t i = 0; i < 6; ++i) {
      const Eigen::Vector3d& v = f.*kVectorMembers[i];
      for (int j = 0; j < 3; ++j) vec[i][3 * k + j] = v[j];
    }
    for (std::size_t i = 0; i < 4; ++i) yaw[i][k] = f.*kYawMembers[i];
  }
  double* time = nullptr;
  std::array<double*, 6> vec{};
  std::array<double*, 4> yaw{};
};

void put3(const Eigen::Vector3d& v, double* o) {
  o[0] = v[0];
  o[1] = v[1];
  o[2] = v[2];
}

enum class OnSingular { kRaise, kFlag };
OnSingular on_singular_argument(const std::string& s) {
  if (s == "raise") return OnSingular::kRaise;
  if (s == "flag") return OnSingular::kFlag;
  throw InputError("on_singular", "expected 'raise' or 'flag', got '" + s + "'");
}

flatness::SingularityTolerance tolerance_of(double thrust, double heading) {
  if (!(thrust >= 0.0) || !(heading >= 0.0) || !std::isfinite(thrust) || !std::isfinite(heading)) {
    throw InputError("tolerance", "thrust_tolerance and heading_tolerance must be finite and >= 0");
  }
  return {thrust, heading};
}

// Makes the declared columns of `c` (with a 'singularity' column when flagging; into `out`
// when given), runs map(k, time) -> Singularity over the samples with the GIL released and
// returns the dict. At the first singular sample it either raises (after re-taking the GIL)
// or, flagging, zeroes that row through zero(k) and records the kind.
template <class Map, class Zero>
py::dict run_batch(Columns& c, OnSingular policy, const py::object& out, Map map, Zero zero) {
  std::int32_t* kinds = nullptr;
  if (policy == OnSingular::kFlag) c.add("singularity", kinds);
  c.allocate(out);
  py::ssize_t failed = -1;
  Singularity failed_kind = Singularity::kNone;
  double failed_time = 0.0;
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < c.size(); ++k) {
      double time = 0.0;
      const Singularity s = map(k, time);
      if (kinds) kinds[k] = static_cast<std::int32_t>(s);
      if (s == Singularity::kNone) continue;
      if (policy == OnSingular::kRaise) {
        failed = k;
        failed_kind = s;
        failed_time = time;
        break;
      }
      zero(k);
    }
  }
  if (failed >= 0) raise_singularity(failed_kind, failed_time, c.single() ? -1 : failed);
  return c.finish();
}

// The columns of the lean map, which the full map returns too (FlatInputs and FlatState name
// them alike): R_WB, omega_B, omega_dot_B, thrust and two derivatives, moment_B, rotor_forces.
struct InputColumns {
  InputColumns(Columns& c, py::ssize_t rotors) : nr(rotors) {
    c.add("R_WB", R, {3, 3});
    c.add("omega_B", w, {3});
    c.add("omega_dot_B", wd, {3});
    c.add("thrust", u1);
    c.add("thrust_rate", u1d);
    c.add("thrust_acceleration", u1dd);
    c.add("moment_B", u2, {3});
    c.add("rotor_forces", F, {nr});
  }
  template <class S>
  void put(py::ssize_t k, const S& s) const {
    put_matrix(s.R_WB, R + 9 * k);
    put3(s.omega_B, w + 3 * k);
    put3(s.omega_dot_B, wd + 3 * k);
    u1[k] = s.thrust;
    u1d[k] = s.thrust_rate;
    u1dd[k] = s.thrust_acceleration;
    put3(s.moment_B, u2 + 3 * k);
    for (py::ssize_t i = 0; i < nr; ++i) F[nr * k + i] = s.rotor_forces[i];
  }
  void zero(py::ssize_t k) const {
    std::fill(R + 9 * k, R + 9 * k + 9, 0.0);
    for (double* p : {w, wd, u2}) std::fill(p + 3 * k, p + 3 * k + 3, 0.0);
    for (double* p : {u1, u1d, u1dd}) p[k] = 0.0;
    std::fill(F + nr * k, F + nr * (k + 1), 0.0);
  }
  py::ssize_t nr;
  double *R = nullptr, *w = nullptr, *wd = nullptr, *u1 = nullptr, *u1d = nullptr, *u1dd = nullptr,
         *u2 = nullptr, *F = nullptr;
};

// What only the full map adds: Euler angles, quaternion, third derivatives, rotor rates and
// speeds.
struct FullStateColumns {
  FullStateColumns(Columns& c, py::ssize_t rotors) : nr(rotors) {
    c.add("euler_zxy", euler, {3});
    c.add("quaternion_wxyz", quat, {4});
    c.add("omega_ddot_B", wdd, {3});
    c.add("thrust_jerk", u1ddd);
    c.add("moment_rate_B", u2d, {3});
    c.add("rotor_force_rates", Fd, {nr});
    c.add("rotor_speeds", ws, {nr});
    c.add("rotor_speed_rates", wsd, {nr});
    c.add("negative_rotor_force", negative);
  }
  void put(py::ssize_t k, const flatness::FlatState& s) const {
    euler[3 * k] = s.euler.roll;
    euler[3 * k + 1] = s.euler.pitch;
    euler[3 * k + 2] = s.euler.yaw;
    for (int i = 0; i < 4; ++i) quat[4 * k + i] = s.quaternion_wxyz[i];
    put3(s.omega_ddot_B, wdd + 3 * k);
    u1ddd[k] = s.thrust_jerk;
    put3(s.moment_rate_B, u2d + 3 * k);
    for (py::ssize_t i = 0; i < nr; ++i) {
      Fd[nr * k + i] = s.rotor_force_rates[i];
      ws[nr * k + i] = s.rotor_speeds[i];
      wsd[nr * k + i] = s.rotor_speed_rates[i];
    }
    negative[k] = s.negative_rotor_force;
  }
  void zero(py::ssize_t k) const {
    std::fill(euler + 3 * k, euler + 3 * k + 3, 0.0);
    std::fill(quat + 4 * k, quat + 4 * k + 4, 0.0);
    for (double* p : {wdd, u2d}) std::fill(p + 3 * k, p + 3 * k + 3, 0.0);
    u1ddd[k] = 0.0;
    for (double* p : {Fd, ws, wsd}) std::fill(p + nr * k, p + nr * (k + 1), 0.0);
    negative[k] = false;
  }
  py::ssize_t nr;
  double *euler = nullptr, *quat = nullptr, *wdd = nullptr, *u1ddd = nullptr, *u2d = nullptr,
         *Fd = nullptr, *ws = nullptr, *wsd = nullptr;
  bool* negative = nullptr;
};

py::dict flat_state_batch(const model::Vehicle& vehicle, const py::object& flat,
                          const py::object& t, const std::string& on_singular,
                          double thrust_tolerance, double heading_tolerance,
                          const py::object& out) {
  const OnSingular policy = on_singular_argument(on_singular);
  const flatness::SingularityTolerance tol = tolerance_of(thrust_tolerance, heading_tolerance);
  const FlatSamples samples(flat, t);
  Columns c(samples.size(), samples.single());
  FlatOutputColumns flat_out(c);
  InputColumns inputs(c, vehicle.rotor_count());
  FullStateColumns full(c, vehicle.rotor_count());
  flatness::FlatState s;
  return run_batch(
      c, policy, out,
      [&](py::ssize_t k, double& time) {
        const FlatOutput f = samples.at(k);
        time = f.time;
        flat_out.put(k, f);
        const Singularity r = flatness::flat_state(f, vehicle, s, tol);
        if (r != Singularity::kNone) return r;
        inputs.put(k, s);
        full.put(k, s);
        return Singularity::kNone;
      },
      [&](py::ssize_t k) {
        inputs.zero(k);
        full.zero(k);
      });
}

py::dict flat_inputs_batch(const model::Vehicle& vehicle, const py::object& flat,
                           const py::object& t, const std::string& on_singular,
                           double thrust_tolerance, double heading_tolerance,
                           const py::object& out) {
  const OnSingular policy = on_singular_argument(on_singular);
  const flatness::SingularityTolerance tol = tolerance_of(thrust_tolerance, heading_tolerance);
  const FlatSamples samples(flat, t);
  Columns c(samples.size(), samples.single());
  InputColumns inputs(c, vehicle.rotor_count());
  flatness::FlatInputs s;
  return run_batch(
      c, policy, out,
      [&](py::ssize_t k, double& time) {
        const FlatOutput f = samples.at(k);
        time = f.time;
        const Singularity r = flatness::flat_inputs(f, vehicle, s, tol);
        if (r != Singularity::kNone) return r;
        inputs.put(k, s);
        return Singularity::kNone;
      },
      [&](py::ssize_t k) { inputs.zero(k); });
}

// The keys flat_state returns that the inverse map does not read (a round trip passes
// flat_state's whole dict back).
const std::vector<std::string> kFlatStateOnlyKeys = {"acceleration",
                                                     "jerk",
                                                     "snap",
                                                     "crackle",
                                                     "yaw",
                                                     "yaw_rate",
                                                     "yaw_acceleration",
                                                     "yaw_jerk",
                                                     "euler_zxy",
                                                     "quaternion_wxyz",
                                                     "omega_dot_B",
                                                     "omega_ddot_B",
                                                     "thrust_jerk",
                                                     "moment_rate_B",
                                                     "rotor_forces",
                                                     "rotor_force_rates",
                                                     "rotor_speeds",
                                                     "rotor_speed_rates",
                                                     "negative_rotor_force",
                                                     "singularity"};

py::dict flat_output_batch(const model::Vehicle& vehicle, const py::dict& state,
                           const std::string& on_singular, double heading_tolerance,
                           const py::object& out) {
  const OnSingular policy = on_singular_argument(on_singular);
  const flatness::SingularityTolerance tol = tolerance_of(1e-9, heading_tolerance);
  // R_WB is (3, 3) or (n, 3, 3); the other keys are rows or numbers.
  py::dict rest;
  py::object R_value;
  for (const auto& [key, value] : state) {
    if (py::isinstance<py::str>(key) && key.cast<std::string>() == "R_WB") {
      R_value = py::reinterpret_borrow<py::object>(value);
    } else {
      rest[key] = value;
    }
  }
  if (!R_value) throw InputError("state.R_WB", "is required");
  const Array R_array = float_array(R_value, "state.R_WB");
  const bool R_single = R_array.ndim() == 2;
  if (!((R_array.ndim() == 2 || R_array.ndim() == 3) && R_array.shape(R_array.ndim() - 1) == 3 &&
        R_array.shape(R_array.ndim() - 2) == 3)) {
    throw InputError("state.R_WB",
                     "must have shape (3, 3) or (n, 3, 3), got " + shape_text(R_array));
  }
  const SampleDict in(rest, "state", {"position", "velocity", "omega_B", "moment_B"}, 3,
                      {"time", "thrust", "thrust_rate", "thrust_acceleration"}, kFlatStateOnlyKeys);
  if (in.single() != R_single || (!R_single && R_array.shape(0) != in.size())) {
    throw InputError("state.R_WB", "has " + std::to_string(R_single ? 1 : R_array.shape(0)) +
                                       " samples, other keys " + std::to_string(in.size()));
  }
  const double* R = R_array.data();
  const double* w = in.required_vector("omega_B");
  const double* u1 = in.required_number("thrust");
  const double* u1d = in.required_number("thrust_rate");
  const double* u1dd = in.required_number("thrust_acceleration");
  const double* u2 = in.required_vector("moment_B");
  const double* p = in.vector("position");
  const double* v = in.vector("velocity");
  const double* time = in.number("time");
  const py::ssize_t n = in.size();
  Columns c(n, in.single());
  FlatOutputColumns flat_out(c);
  return run_batch(
      c, policy, out,
      [&](py::ssize_t k, double& t) {
        flatness::StateAndInputs s;
        s.time = time ? time[k] : 0.0;
        if (p) s.position = Eigen::Vector3d(p + 3 * k);
        if (v) s.velocity = Eigen::Vector3d(v + 3 * k);
        s.R_WB = get_matrix(R + 9 * k);
        s.omega_B = Eigen::Vector3d(w + 3 * k);
        s.thrust = u1[k];
        s.thrust_rate = u1d[k];
        s.thrust_acceleration = u1dd[k];
        s.moment_B = Eigen::Vector3d(u2 + 3 * k);
        t = s.time;
        FlatOutput f;
        const Singularity r = flatness::flat_output_from_state(s, vehicle, f, tol);
        if (r == Singularity::kNone) flat_out.put(k, f);
        return r;
      },
      [&](py::ssize_t k) { flat_out.put(k, FlatOutput{}); });
}

// Planar: flat outputs (y, z) through snap, from a 2-D trajectory or a dict of (n, 2) arrays.
py::dict planar_flat_state_batch(const model::PlanarParams& params, const py::object& flat,
                                 const py::object& t, const std::string& on_singular,
                                 const py::object& out) {
  const OnSingular policy = on_singular_argument(on_singular);
  std::vector<flatness::PlanarFlatOutput> in;
  bool single = false;
  if (py::isinstance<PiecewisePolynomial>(flat)) {
    const auto& traj = flat.cast<const PiecewisePolynomial&>();
    if (traj.empty() || traj.dimension() != 2) {
      throw InputError("trajectory",
                       "must have 2 dimensions (y, z), has " + std::to_string(traj.dimension()));
    }
    if (t.is_none()) throw InputError("t", "is required with a trajectory");
    const Times ts = checked_times(t, "t");
    single = ts.single;
    in.resize(static_cast<std::size_t>(ts.size()));
    py::gil_scoped_release release;
    std::array<double, 10> d{};
    for (py::ssize_t k = 0; k < ts.size(); ++k) {
      traj.evaluate_derivatives(ts[k], 4, d.data());
      flatness::PlanarFlatOutput& f = in[static_cast<std::size_t>(k)];
      f.time = ts[k];
      f.position = {d[0], d[1]};
      f.velocity = {d[2], d[3]};
      f.acceleration = {d[4], d[5]};
      f.jerk = {d[6], d[7]};
      f.snap = {d[8], d[9]};
    }
  } else {
    if (!t.is_none()) throw InputError("t", "applies to a trajectory only, not to given samples");
    if (!py::isinstance<py::dict>(flat)) {
      throw InputError("flat", "must be a 2-D Trajectory or a dict of (n, 2) sample arrays");
    }
    const SampleDict d(flat.cast<py::dict>(), "flat",
                       {"position", "velocity", "acceleration", "jerk", "snap"}, 2, {"time"}, {});
    single = d.single();
    in.resize(static_cast<std::size_t>(d.size()));
    const double* parts[5] = {d.vector("position"), d.vector("velocity"), d.vector("acceleration"),
                              d.vector("jerk"), d.vector("snap")};
    const double* time = d.number("time");
    for (py::ssize_t k = 0; k < d.size(); ++k) {
      flatness::PlanarFlatOutput& f = in[static_cast<std::size_t>(k)];
      Eigen::Vector2d* members[5] = {&f.position, &f.velocity, &f.acceleration, &f.jerk, &f.snap};
      for (int i = 0; i < 5; ++i)
        if (parts[i]) *members[i] = Eigen::Vector2d(parts[i] + 2 * k);
      if (time) f.time = time[k];
    }
  }
  const auto n = static_cast<py::ssize_t>(in.size());
  Columns c(n, single);
  const char* names[11] = {"y",        "z",  "phi",    "y_dot",   "z_dot", "phi_dot",
                           "phi_ddot", "u1", "u1_dot", "u1_ddot", "u2"};
  std::array<double*, 11> col{};
  for (std::size_t i = 0; i < 11; ++i) c.add(names[i], col[i]);
  return run_batch(
      c, policy, out,
      [&](py::ssize_t k, double& time) {
        const flatness::PlanarFlatOutput& f = in[static_cast<std::size_t>(k)];
        time = f.time;
        flatness::PlanarFlatState s;
        const Singularity r = flatness::planar_flat_state(f, params, s);
        if (r != Singularity::kNone) return r;
        const double v[11] = {s.state.y,     s.state.z,       s.state.phi, s.state.y_dot,
                              s.state.z_dot, s.state.phi_dot, s.phi_ddot,  s.u1,
                              s.u1_dot,      s.u1_ddot,       s.u2};
        for (std::size_t i = 0; i < 11; ++i) col[i][k] = v[i];
        return Singularity::kNone;
      },
      [&](py::ssize_t k) {
        for (double* p : col) p[k] = 0.0;
      });
}

py::dict planar_flat_output_batch(const model::PlanarParams& params, const py::dict& state,
                                  const py::object& out) {
  const SampleDict d(state, "state", {}, 1,
                     {"time", "y", "z", "phi", "y_dot", "z_dot", "phi_dot", "phi_ddot", "u1",
                      "u1_dot", "u1_ddot", "u2"},
                     {"singularity"});
  const char* required[11] = {"y",        "z",  "phi",    "y_dot",   "z_dot", "phi_dot",
                              "phi_ddot", "u1", "u1_dot", "u1_ddot", "u2"};
  std::array<const double*, 11> in{};
  for (std::size_t i = 0; i < 11; ++i) in[i] = d.required_number(required[i]);
  const double* time = d.number("time");
  const py::ssize_t n = d.size();
  Columns c(n, d.single());
  double* t_out = nullptr;
  c.add("time", t_out);
  const char* names[5] = {"position", "velocity", "acceleration", "jerk", "snap"};
  std::array<double*, 5> col{};
  for (std::size_t i = 0; i < 5; ++i) c.add(names[i], col[i], {2});
  c.allocate(out);
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      flatness::PlanarFlatState s;
      s.state = {in[0][k], in[1][k], in[2][k], in[3][k], in[4][k], in[5][k]};
      s.phi_ddot = in[6][k];
      s.u1 = in[7][k];
      s.u1_dot = in[8][k];
      s.u1_ddot = in[9][k];
      s.u2 = in[10][k];
      const flatness::PlanarFlatOutput f =
          flatness::planar_flat_output(s, params, time ? time[k] : 0.0);
      t_out[k] = f.time;
      const Eigen::Vector2d* parts[5] = {&f.position, &f.velocity, &f.acceleration, &f.jerk,
                                         &f.snap};
      for (std::size_t i = 0; i < 5; ++i) {
        col[i][2 * k] = (*parts[i])[0];
        col[i][2 * k + 1] = (*parts[i])[1];
      }
    }
  }
  return c.finish();
}

py::dict flat_outputs_of(const PiecewisePolynomial& trajectory, const py::object& t,
                         const py::object& out) {
  const FlatSamples samples(py::cast(trajectory, py::return_value_policy::reference), t);
  Columns c(samples.size(), samples.single());
  FlatOutputColumns flat_out(c);
  c.allocate(out);
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < samples.size(); ++k) flat_out.put(k, samples.at(k));
  }
  return c.finish();
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// For bench/python_bindings.py: the library's flat_state over the same samples as a batch
// call, looped in C++ (the inputs gathered into a std::vector first, one FlatState reused,
// as a C++ caller would), best CPU ns per sample of `repeat` loops: the batch call's own
// time set against it in one process, on one machine state.
double time_flat_state_loop(const model::Vehicle& vehicle, const py::object& flat, int repeat) {
  const FlatSamples samples(flat, py::none());
  std::vector<FlatOutput> in(static_cast<std::size_t>(samples.size()));
  for (py::ssize_t k = 0; k < samples.size(); ++k) in[static_cast<std::size_t>(k)] = samples.at(k);
  if (in.empty() || repeat < 1) throw InputError("flat", "needs samples and repeat >= 1");
  py::gil_scoped_release release;
  flatness::FlatState s;
  volatile double sink = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    const double start = cpu_seconds();
    for (const FlatOutput& f : in) {
      (void)flatness::flat_state(f, vehicle, s);
      sink = sink + s.rotor_forces[0];
    }
    best = std::min(best, cpu_seconds() - start);
  }
  return best / static_cast<double>(in.size()) * 1e9;
}

flatness::FeasibilityOptions feasibility_options(double time_resolution, double tolerance,
                                                 bool stop_at_first, long max_enclosures) {
  flatness::FeasibilityOptions o;
  o.time_resolution = time_resolution;
  o.tolerance = tolerance;
  o.stop_at_first = stop_at_first;
  o.max_enclosures = max_enclosures;
  if (!(time_resolution > 0.0) || !std::isfinite(time_resolution)) {
    throw InputError("time_resolution", "must be positive and finite");
  }
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    throw InputError("tolerance", "must be finite and >= 0");
  }
  if (max_enclosures < 1) throw InputError("max_enclosures", "must be at least 1");
  return o;
}

py::dict violation_dict(const flatness::Violation& v) {
  py::dict d;
  d["time"] = v.time;
  d["limit"] = std::string(flatness::to_string(v.limit));
  d["rotor"] = v.rotor;
  d["value"] = v.value;
  d["bound"] = v.bound;
  d["excess"] = v.excess;
  d["description"] = v.describe();
  return d;
}

}  // namespace

void bind_flatness(py::module_& m) {
  py::enum_<Singularity>(m, "Singularity",
                         "Singular points of the flatness map; codes in the 'singularity' column "
                         "of a batch map called with on_singular='flag'")
      .value("none", Singularity::kNone)
      .value("free_fall", Singularity::kFreeFall)
      .value("thrust_parallel_to_heading", Singularity::kThrustParallelToHeading)
      .value("yaw_unobservable", Singularity::kYawUnobservable);

  py::class_<FlatOutput> flat(
      m, "FlatOutput",
      "One sample of the flat outputs (x, y, z, psi) and their derivatives: world frame, m, "
      "m/s, ..., rad. Array attributes are writable views.");
  flat.def(py::init([](const py::kwargs& kw) {
             FlatOutput f;
             for (const auto& [key, value] : kw) {
               const std::string k = key.cast<std::string>();
               bool found = false;
               for (std::size_t i = 0; i < 6 && !found; ++i) {
                 if (k == kVectorKeys[i]) {
                   f.*kVectorMembers[i] = vector3(value, k);
                   found = true;
                 }
               }
               for (std::size_t i = 0; i < 4 && !found; ++i) {
                 if (k == kYawKeys[i]) {
                   f.*kYawMembers[i] = finite_number(value, k);
                   found = true;
                 }
               }
               if (k == "time") {
                 f.time = finite_number(value, k);
                 found = true;
               }
               if (!found) throw InputError(k, "is not a FlatOutput field");
             }
             return f;
           }),
           "FlatOutput(*, time=0, position=(0, 0, 0), velocity, acceleration, jerk, snap, "
           "crackle, yaw=0, yaw_rate, yaw_acceleration, yaw_jerk)")
      .def_readwrite("time", &FlatOutput::time, "s")
      .def_readwrite("yaw", &FlatOutput::yaw, "psi, rad")
      .def_readwrite("yaw_rate", &FlatOutput::yaw_rate, "rad/s")
      .def_readwrite("yaw_acceleration", &FlatOutput::yaw_acceleration, "rad/s^2")
      .def_readwrite("yaw_jerk", &FlatOutput::yaw_jerk, "rad/s^3")
      .def("__repr__", [](const FlatOutput& f) {
        return "FlatOutput(time=" + repr_number(f.time) + ", position=" + repr_vector(f.position) +
               ", velocity=" + repr_vector(f.velocity) +
               ", acceleration=" + repr_vector(f.acceleration) + ", yaw=" + repr_number(f.yaw) +
               ", ...)";
      });
  const char* units[6] = {"m", "m/s", "m/s^2", "m/s^3", "m/s^4", "m/s^5"};
  for (std::size_t i = 0; i < 6; ++i) {
    array_member(flat, kVectorKeys[i], kVectorMembers[i], units[i]);
  }

  m.def("sample_flat_output", &flatness::sample_flat_output, py::arg("trajectory"), py::arg("t"),
        "The flat outputs of a 3-D (yaw 0) or 4-D trajectory at time t");
  m.def("flat_outputs", &flat_outputs_of, py::arg("trajectory"), py::arg("t"), py::kw_only(),
        py::arg("out") = py::none(),
        "The flat outputs at an array of times: dict of time (n,), position ... crackle (n, 3), "
        "yaw ... yaw_jerk (n,)");
  // The same as a method of Trajectory.
  auto trajectory_class =
      py::reinterpret_borrow<py::class_<PiecewisePolynomial>>(m.attr("Trajectory"));
  trajectory_class.def("flat_outputs", &flat_outputs_of, py::arg("t"), py::kw_only(),
                       py::arg("out") = py::none(),
                       "The flat outputs at times t (see flatflight.flat_outputs)");

  const char* batch_doc_tail =
      " Samples: (trajectory, t) with t a number or an array of times, or a dict of sample "
      "arrays named as FlatOutput's fields (missing ones zero), or one FlatOutput. "
      "on_singular='raise' raises SingularityError naming the first singular sample; 'flag' "
      "zeroes its row and adds a 'singularity' column (Singularity codes). out: a previous "
      "result of the same call (a dict of arrays of the same shapes) to write into instead of "
      "fresh arrays; returned.";
  m.def("flat_state", &flat_state_batch, py::arg("vehicle"), py::arg("flat"),
        py::arg("t") = py::none(), py::kw_only(), py::arg("on_singular") = "raise",
        py::arg("thrust_tolerance") = 1e-9, py::arg("heading_tolerance") = 1e-9,
        py::arg("out") = py::none(),
        (std::string("The full forward flatness map [MK11]: the flat outputs and R_WB (n, 3, 3), "
                     "euler_zxy (roll, pitch, yaw), quaternion_wxyz, omega_B, omega_dot_B, "
                     "omega_ddot_B (body frame, rad/s...), thrust u1 and three derivatives (N, "
                     "N/s...), moment_B, moment_rate_B (N m), rotor_forces, rotor_force_rates, "
                     "rotor_speeds, rotor_speed_rates (n, rotors), negative_rotor_force.") +
         batch_doc_tail)
            .c_str());
  m.def("flat_inputs", &flat_inputs_batch, py::arg("vehicle"), py::arg("flat"),
        py::arg("t") = py::none(), py::kw_only(), py::arg("on_singular") = "raise",
        py::arg("thrust_tolerance") = 1e-9, py::arg("heading_tolerance") = 1e-9,
        py::arg("out") = py::none(),
        (std::string("The lean forward map (what a controller and the rotors need): R_WB, "
                     "omega_B, omega_dot_B, thrust, thrust_rate, thrust_acceleration, moment_B, "
                     "rotor_forces (unsaturated).") +
         batch_doc_tail)
            .c_str());
  m.def("flat_output_from_state", &flat_output_batch, py::arg("vehicle"), py::arg("state"),
        py::kw_only(), py::arg("on_singular") = "raise", py::arg("heading_tolerance") = 1e-9,
        py::arg("out") = py::none(),
        "The inverse flatness map: from a dict of R_WB (n, 3, 3), omega_B, moment_B (n, 3), "
        "thrust, thrust_rate, thrust_acceleration (n,) and optionally time, position, velocity, "
        "the flat outputs through snap and yaw through yaw_acceleration (yaw in (-pi, pi]). "
        "flat_state's whole dict is accepted. Singular where b3 is horizontal (yaw_unobservable).");
  m.def("_time_flat_state_loop", &time_flat_state_loop, py::arg("vehicle"), py::arg("flat"),
        py::arg("repeat") = 5,
        "Benchmark aid: best CPU ns per sample of flatness::flat_state looped in C++ over the "
        "samples of a dict (as flat_state takes), for bench/python_bindings.py");
  m.def("planar_flat_state", &planar_flat_state_batch, py::arg("params"), py::arg("flat"),
        py::arg("t") = py::none(), py::kw_only(), py::arg("on_singular") = "raise",
        py::arg("out") = py::none(),
        "The planar (y-z) flatness map: from a 2-D trajectory (y, z) at times t or a dict of "
        "position ... snap (n, 2), the state y, z, phi, rates, phi_ddot, u1 with two "
        "derivatives and u2 (dict of (n,) arrays). Singular in free fall.");
  m.def("planar_flat_output", &planar_flat_output_batch, py::arg("params"), py::arg("state"),
        py::kw_only(), py::arg("out") = py::none(),
        "The inverse planar map: from a dict of y, z, phi, y_dot, z_dot, phi_dot, phi_ddot, u1, "
        "u1_dot, u1_ddot, u2 (n,), the flat outputs position ... snap (n, 2)");

  // Feasibility.
  py::class_<flatness::Violation>(m, "Violation", "Where a trajectory leaves a limit")
      .def_readonly("time", &flatness::Violation::time, "s")
      .def_property_readonly(
          "limit",
          [](const flatness::Violation& v) { return std::string(flatness::to_string(v.limit)); },
          "rotor_force_max, rotor_force_min, body_rate, tilt, speed or singular")
      .def_readonly("rotor", &flatness::Violation::rotor, "0-based, -1 for other limits")
      .def_readonly("value", &flatness::Violation::value, "N, rad/s, rad or m/s")
      .def_readonly("bound", &flatness::Violation::bound)
      .def_readonly("excess", &flatness::Violation::excess)
      .def_readonly("singularity", &flatness::Violation::singularity)
      .def("describe", &flatness::Violation::describe)
      .def("to_dict", &violation_dict)
      .def("__repr__",
           [](const flatness::Violation& v) { return "<Violation " + v.describe() + ">"; });
  py::class_<flatness::FeasibilityReport>(
      m, "FeasibilityReport",
      "Certified feasibility against rotor force, body-rate, tilt and speed limits (interval "
      "enclosures of the flatness map, so nothing between samples is missed)")
      .def_readonly("feasible", &flatness::FeasibilityReport::feasible)
      .def_readonly("first", &flatness::FeasibilityReport::first, "The first violation, or None")
      .def_readonly("worst", &flatness::FeasibilityReport::worst,
                    "The largest relative excess (stop_at_first=False), or None")
      .def_readonly("unresolved_excess", &flatness::FeasibilityReport::unresolved_excess)
      .def_readonly("complete", &flatness::FeasibilityReport::complete)
      .def_readonly("enclosures", &flatness::FeasibilityReport::enclosures)
      .def_readonly("samples", &flatness::FeasibilityReport::samples)
      .def("describe", &flatness::FeasibilityReport::describe)
      .def("__repr__", [](const flatness::FeasibilityReport& r) {
        return "<FeasibilityReport " + r.describe() + ">";
      });
  m.def(
      "check_feasibility",
      [](const model::Vehicle& vehicle, const PiecewisePolynomial& trajectory, double time_scale,
         double time_resolution, double tolerance, bool stop_at_first, long max_enclosures) {
        const auto o =
            feasibility_options(time_resolution, tolerance, stop_at_first, max_enclosures);
        py::gil_scoped_release release;
        return flatness::check_feasibility(trajectory, vehicle, o, time_scale);
      },
      py::arg("vehicle"), py::arg("trajectory"), py::kw_only(), py::arg("time_scale") = 1.0,
      py::arg("time_resolution") = 1e-3, py::arg("tolerance") = 1e-9,
      py::arg("stop_at_first") = true, py::arg("max_enclosures") = 20'000'000,
      "Feasibility of a 3-D or 4-D trajectory flown time_scale times slower");

  py::class_<flatness::SinusoidalReference>(
      m, "SinusoidalReference",
      "A built-in reference (circle, figure8, lissajous) with analytic derivatives")
      .def_readonly("name", &flatness::SinusoidalReference::name)
      .def_readonly("period", &flatness::SinusoidalReference::period, "s")
      .def("at", &flatness::SinusoidalReference::at, py::arg("t"))
      .def(
          "flat_outputs",
          [](const flatness::SinusoidalReference& r, const py::object& t, const py::object& out) {
            const Times ts = checked_times(t, "t");
            Columns c(ts.size(), ts.single);
            FlatOutputColumns flat_out(c);
            c.allocate(out);
            {
              py::gil_scoped_release release;
              for (py::ssize_t k = 0; k < ts.size(); ++k) flat_out.put(k, r.at(ts[k]));
            }
            return c.finish();
          },
          py::arg("t"), py::kw_only(), py::arg("out") = py::none(),
          "The flat outputs at times t, as flatflight.flat_outputs")
      .def("__repr__", [](const flatness::SinusoidalReference& r) {
        return "<flatflight.SinusoidalReference '" + r.name + "', period " + repr_number(r.period) +
               " s>";
      });
  m.def("builtin_reference_names", &flatness::builtin_reference_names);
  m.def(
      "builtin_reference",
      [](const std::string& name) { return flatness::builtin_reference(name); }, py::arg("name"));
  m.def(
      "check_reference_feasibility",
      [](const model::Vehicle& vehicle, const flatness::SinusoidalReference& ref,
         std::optional<double> duration, double time_resolution, double tolerance,
         bool stop_at_first, long max_enclosures) {
        const auto o =
            feasibility_options(time_resolution, tolerance, stop_at_first, max_enclosures);
        const double T = duration.value_or(ref.period);
        if (!(T > 0.0) || !std::isfinite(T))
          throw InputError("duration", "must be positive and finite");
        const flatness::FlatTrajectory f = [&ref](double t) { return ref.at(t); };
        py::gil_scoped_release release;
        return flatness::check_feasibility(f, T, ref.bounds(), vehicle, o);
      },
      py::arg("vehicle"), py::arg("reference"), py::kw_only(), py::arg("duration") = py::none(),
      py::arg("time_resolution") = 1e-3, py::arg("tolerance") = 1e-9,
      py::arg("stop_at_first") = true, py::arg("max_enclosures") = 20'000'000,
      "Feasibility of a built-in reference over [0, duration] (default one period), certified "
      "through its derivative bounds");

  py::class_<flatness::TimeScaleResult>(m, "TimeScaleResult")
      .def_readonly("found", &flatness::TimeScaleResult::found)
      .def_readonly("alpha", &flatness::TimeScaleResult::alpha, "smallest feasible time scale")
      .def_readonly("speedup", &flatness::TimeScaleResult::speedup, "1 / alpha")
      .def_readonly("infeasible_alpha", &flatness::TimeScaleResult::infeasible_alpha)
      .def_readonly("iterations", &flatness::TimeScaleResult::iterations)
      .def_readonly("monotone", &flatness::TimeScaleResult::monotone)
      .def_readonly("at_alpha", &flatness::TimeScaleResult::at_alpha)
      .def_readonly("below", &flatness::TimeScaleResult::below)
      .def("__repr__", [](const flatness::TimeScaleResult& r) {
        return "<flatflight.TimeScaleResult " +
               (r.found ? "alpha " + repr_number(r.alpha) : std::string("not found")) + ">";
      });
  m.def(
      "smallest_feasible_time_scale",
      [](const model::Vehicle& vehicle, const PiecewisePolynomial& trajectory, double min_alpha,
         double max_alpha, double relative_precision, int monotonicity_samples) {
        flatness::TimeScaleOptions o;
        o.min_alpha = min_alpha;
        o.max_alpha = max_alpha;
        o.relative_precision = relative_precision;
        o.monotonicity_samples = monotonicity_samples;
        py::gil_scoped_release release;
        return flatness::smallest_feasible_time_scale(trajectory, vehicle, o);
      },
      py::arg("vehicle"), py::arg("trajectory"), py::kw_only(), py::arg("min_alpha") = 1e-3,
      py::arg("max_alpha") = 1e3, py::arg("relative_precision") = 1e-4,
      py::arg("monotonicity_samples") = 0,
      "The smallest uniform time scale alpha (durations x alpha) at which the trajectory is "
      "feasible (bisection in log alpha)");

  py::class_<flatness::FastestAllocationResult>(m, "FastestAllocationResult")
      .def_readonly("found", &flatness::FastestAllocationResult::found)
      .def_property_readonly(
          "durations",
          [](const flatness::FastestAllocationResult& r) { return to_array(r.durations); })
      .def_readonly("solution", &flatness::FastestAllocationResult::solution)
      .def_readonly("initial_total_time", &flatness::FastestAllocationResult::initial_total_time)
      .def_readonly("uniform_total_time", &flatness::FastestAllocationResult::uniform_total_time)
      .def_readonly("total_time", &flatness::FastestAllocationResult::total_time)
      .def_readonly("sweeps", &flatness::FastestAllocationResult::sweeps)
      .def_readonly("iterations", &flatness::FastestAllocationResult::iterations)
      .def_readonly("seconds", &flatness::FastestAllocationResult::seconds)
      .def_readonly("report", &flatness::FastestAllocationResult::report)
      .def("__repr__", [](const flatness::FastestAllocationResult& r) {
        return "<flatflight.FastestAllocationResult " +
               (r.found ? "total time " + repr_number(r.total_time) + " s"
                        : std::string("not found")) +
               ">";
      });
  m.def(
      "fastest_feasible_allocation",
      [](const model::Vehicle& vehicle, const trajectory::MinimumDerivativeProblem& problem,
         int max_sweeps, double sweep_tolerance, double relative_precision) {
        flatness::FastestAllocationOptions o;
        o.max_sweeps = max_sweeps;
        o.sweep_tolerance = sweep_tolerance;
        o.relative_precision = relative_precision;
        const trajectory::MinimumDerivativeProblem copy = problem;
        py::gil_scoped_release release;
        return flatness::fastest_feasible_allocation(copy, vehicle, o);
      },
      py::arg("vehicle"), py::arg("problem"), py::kw_only(), py::arg("max_sweeps") = 6,
      py::arg("sweep_tolerance") = 1e-3, py::arg("relative_precision") = 1e-3,
      "The fastest durations within the vehicle's limits (uniform scaling, then per-piece "
      "coordinate descent): a local optimum");
}

}  // namespace flatflight::python

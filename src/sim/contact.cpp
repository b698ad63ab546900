#include "flatflight/sim/contact.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "flatflight/error.hpp"
#include "flatflight/math/so3.hpp"

namespace flatflight::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;

// ---------------------------------------------------------------------------------------------
// Shapes

CollisionShape make_shape(std::vector<Capsule> capsules) {
  CollisionShape shape;
  for (const Capsule& c : capsules) {
    if (!c.p0.allFinite() || !c.p1.allFinite() || !std::isfinite(c.radius)) {
      throw InputError("shape", "a capsule has a non-finite end point or radius");
    }
    if (c.radius < 0.0) throw InputError("shape", "a capsule has a negative radius");
    shape.bounding_radius =
        std::max(shape.bounding_radius, std::max(c.p0.norm(), c.p1.norm()) + c.radius);
  }
  // Capsules that share an end (the arms at the hull, a ring's neighbours) give one sphere.
  const double same = 1e-12 * std::max(shape.bounding_radius, 1e-300);
  auto add_end = [&](const Vector3d& p, double radius) {
    for (Vector4d& e : shape.end_spheres) {
      if ((e.head<3>() - p).norm() <= same) {
        e[3] = std::max(e[3], radius);
        return;
      }
    }
    shape.end_spheres.emplace_back(p.x(), p.y(), p.z(), radius);
  };
  for (const Capsule& c : capsules) {
    add_end(c.p0, c.radius);
    add_end(c.p1, c.radius);
  }
  shape.capsules = std::move(capsules);
  return shape;
}

CollisionShape collision_shape(const model::VehicleParams& p, const ShapeOptions& o) {
  if (o.ring_segments < 3 || o.ring_segments > 64) {
    throw InputError("shape.ring_segments",
                     "must be between 3 and 64, got " + std::to_string(o.ring_segments));
  }
  require_finite(o.thickness, "shape.thickness");
  if (o.thickness < 0.0) throw InputError("shape.thickness", "must not be negative");
  const double height = o.thickness > 0.0 ? o.thickness : p.body_height;
  std::vector<Capsule> capsules;
  if (!(height > 0.0)) {
    capsules.push_back({Vector3d::Zero(), Vector3d::Zero(), p.radius});
    return make_shape(std::move(capsules));
  }
  const double r = 0.5 * height;
  capsules.push_back({Vector3d::Zero(), Vector3d::Zero(), r});  // hull
  const double ring = p.rotor_radius - r;
  for (const model::Rotor& rotor : p.rotors) {
    const Vector3d hub = rotor.position_B;
    capsules.push_back({Vector3d::Zero(), hub, r});  // arm
    if (!(ring > 0.0)) continue;
    auto vertex = [&](int k) {
      const double phi = 2.0 * std::numbers::pi * static_cast<double>(k) / o.ring_segments;
      return Vector3d(hub + ring * Vector3d(std::cos(phi), std::sin(phi), 0.0));
    };
    for (int k = 0; k < o.ring_segments; ++k) capsules.push_back({vertex(k), vertex(k + 1), r});
  }
  return make_shape(std::move(capsules));
}

double lowest_point(const CollisionShape& shape, const Vector3d& position, const Matrix3d& R_WB) {
  double lowest = position.z();
  bool any = false;
  for (const Vector4d& e : shape.end_spheres) {
    const double z = position.z() + R_WB.row(2).dot(e.head<3>()) - e[3];
    lowest = any ? std::min(lowest, z) : z;
    any = true;
  }
  return lowest;
}

// ---------------------------------------------------------------------------------------------
// Segment distance [Eri05, 5.1.9]

SegmentClosestPoints closest_points(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                                    const Vector3d& q1) {
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double tiny = 1e-30;
  SegmentClosestPoints out;
  double s = 0.0, t = 0.0;
  if (a <= tiny && e <= tiny) {
    // two points
  } else if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      if (denom > 1e-12 * a * e) {
        s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
      } else {
        // Parallel: the middle of the overlap of q's projection onto p (or the nearer end).
        const double u0 = -c / a, u1 = (b - c) / a;  // q0, q1 in p's parameter
        const double lo = std::max(0.0, std::min(u0, u1)), hi = std::min(1.0, std::max(u0, u1));
        s = lo <= hi ? 0.5 * (lo + hi) : (std::min(u0, u1) > 1.0 ? 1.0 : 0.0);
      }
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  out.s = s;
  out.t = t;
  out.on_p = p0 + s * d1;
  out.on_q = q0 + t * d2;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Validation

void validate(const ContactMaterial& m, const std::string& prefix) {
  require_finite(m.restitution, prefix + "restitution");
  require_finite(m.friction, prefix + "friction");
  if (m.restitution < 0.0 || m.restitution > 1.0) {
    throw InputError(
        prefix + "restitution",
        "must be between 0 and 1 (more would add energy), got " + std::to_string(m.restitution));
  }
  if (m.friction < 0.0) {
    throw InputError(prefix + "friction",
                     "must not be negative, got " + std::to_string(m.friction));
  }
}

void validate(const ContactSolverOptions& o) {
  require_finite(o.restitution_threshold, "contact.restitution_threshold");
  require_finite(o.slop, "contact.slop");
  require_finite(o.correction, "contact.correction");
  require_finite(o.tolerance, "contact.tolerance");
  if (o.restitution_threshold < 0.0) {
    throw InputError("contact.restitution_threshold", "must not be negative");
  }
  if (o.slop < 0.0) throw InputError("contact.slop", "must not be negative");
  if (o.correction < 0.0 || o.correction > 1.0) {
    throw InputError("contact.correction", "must be between 0 and 1");
  }
  if (o.tolerance < 0.0) throw InputError("contact.tolerance", "must not be negative");
  if (o.max_iterations < 1 || o.max_iterations > 100000) {
    throw InputError("contact.max_iterations", "must be between 1 and 100000");
  }
  if (o.max_points < 1 || o.max_points > 1000000) {
    throw InputError("contact.max_points", "must be between 1 and 1000000");
  }
  if (o.max_events < 0 || o.max_events > 100000000) {
    throw InputError("contact.max_events", "must be between 0 and 1e8");
  }
}

ContactBody contact_body(const model::Vehicle& vehicle, CollisionShape shape) {
  return ContactBody{vehicle.mass(), vehicle.inertia(), std::move(shape)};
}

// ---------------------------------------------------------------------------------------------
// The contact system

struct ContactSystem::Motion {
  Vector3d position = Vector3d::Zero();
  Vector3d v = Vector3d::Zero(), w = Vector3d::Zero();  // m/s, rad/s (world frame)
  Vector3d v_before = Vector3d::Zero(), w_before = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();
  Matrix3d inertia_inverse_W = Matrix3d::Zero();
  double inverse_mass = 0.0;
  Vector3d displacement = Vector3d::Zero();  // position correction, m
  bool involved = false;
};

struct ContactSystem::Row {
  int a = kGround, b = 0;
  Vector3d n = Vector3d::UnitZ(), r_a = Vector3d::Zero(), r_b = Vector3d::Zero();
  Matrix3d K = Matrix3d::Zero(), K_inverse = Matrix3d::Zero();
  double nKn = 0.0;
  Vector3d u_before = Vector3d::Zero();  // relative velocity before the step's impulses
  double u_n = 0.0;                      // its normal part
  double target = 0.0;                   // Newton's target for the normal velocity
  double restitution = 0.0, friction = 0.0;
  Vector3d lambda = Vector3d::Zero();  // N s on b
  double push = 0.0;                   // position correction along n (m, weighted)
  bool bouncing = false;               // restitution acted: the rebound clears the overlap
};

struct ContactSystem::PairSum {
  Vector3d impulse = Vector3d::Zero(), weighted_point = Vector3d::Zero();
  Vector3d weighted_normal = Vector3d::Zero();
  double weight = 0.0, approach = 0.0;
  int points = 0;
};

ContactSystem::ContactSystem(ContactSystem&&) noexcept = default;
ContactSystem& ContactSystem::operator=(ContactSystem&&) noexcept = default;
ContactSystem::~ContactSystem() = default;

ContactSystem::ContactSystem(std::vector<ContactBody> bodies, const ContactWorld& world, double dt,
                             double gravity, long max_steps)
    : world_(world) {
  validate(world.vehicles, "");
  validate(world.ground_material, "ground.");
  validate(world.solver);
  require_finite(world.ground_height, "ground.height");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("physics_dt", "must be positive");
  restitution_threshold_ =
      std::max(world.solver.restitution_threshold, 2.0 * std::abs(gravity) * dt);
  const std::size_t n = bodies.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ContactBody& cb = bodies[i];
    const std::string field = "bodies[" + std::to_string(i) + "]";
    if (!(cb.mass > 0.0) || !std::isfinite(cb.mass)) {
      throw InputError(field + ".mass", "must be positive");
    }
    Body b;
    b.mass = cb.mass;
    b.inverse_mass = 1.0 / cb.mass;
    b.inertia = cb.inertia;
    b.inertia_inverse = cb.inertia.inverse();
    if (!b.inertia_inverse.allFinite()) {
      throw InputError(field + ".inertia", "must be invertible");
    }
    b.shape = cb.shape;
    bodies_.push_back(std::move(b));
  }
  world_capsules_.resize(n);
  for (std::size_t i = 0; i < n; ++i) world_capsules_[i].resize(bodies_[i].shape.capsules.size());
  transformed_.assign(n, 0);
  const auto max_points = static_cast<std::size_t>(world.solver.max_points);
  points_.reserve(max_points);
  rows_.reserve(max_points);
  motion_.resize(n);
  involved_.reserve(n);
  const std::size_t pairs = n + n * (n - 1) / 2;
  open_event_.assign(pairs, -1);
  sums_.resize(pairs);
  touched_.reserve(std::min(pairs, max_points));
  open_pairs_.reserve(pairs);
  state_pointers_.resize(n);
  // An event takes at least one step and is followed by a step without impulse.
  const double bound =
      max_steps > 0 ? static_cast<double>(pairs) * (static_cast<double>(max_steps) / 2.0 + 1.0)
                    : static_cast<double>(world.solver.max_events);
  events_.reserve(
      static_cast<std::size_t>(std::min(static_cast<double>(world.solver.max_events), bound)));
  summary_.ground = world.ground;
}

std::size_t ContactSystem::pair_index(int a, int b) const {
  const auto n = bodies_.size();
  const auto ub = static_cast<std::size_t>(b);
  if (a == kGround) return ub;
  const auto ua = static_cast<std::size_t>(a);
  return n + ua * (2 * n - ua - 1) / 2 + (ub - ua - 1);
}

void ContactSystem::step(double t, std::span<model::State> states) {
  for (std::size_t i = 0; i < states.size(); ++i) state_pointers_[i] = &states[i];
  step(t, std::span<model::State* const>(state_pointers_.data(), states.size()));
}

void ContactSystem::step(double t, std::span<model::State* const> states) {
  if (states.size() != bodies_.size()) {
    throw InputError("states", "has " + std::to_string(states.size()) + " entries for " +
                                   std::to_string(bodies_.size()) + " bodies");
  }
  points_.clear();
  detect(states);
  summary_.most_points = std::max(summary_.most_points, static_cast<int>(points_.size()));
  if (!points_.empty()) {
    solve(states);
    correct(states);
  }
  log(t);
}

void ContactSystem::add_point(const ContactPoint& cp, std::size_t pair_start, double merge) {
  // Capsules that share an end report the same point, and neighbouring capsules (a ring's
  // segments) points a fraction of their radius apart with nearly the same normal: one
  // contact, the deepest of them. Near-duplicate constraints would also stall the sweeps.
  for (std::size_t k = pair_start; merge >= 0.0 && k < points_.size(); ++k) {
    ContactPoint& q = points_[k];
    if ((q.point_W - cp.point_W).norm() <= merge && q.normal_W.dot(cp.normal_W) > 0.9) {
      if (cp.depth > q.depth) q = cp;
      return;
    }
  }
  if (points_.size() < points_.capacity() &&
      points_.size() < static_cast<std::size_t>(world_.solver.max_points)) {
    points_.push_back(cp);
    return;
  }
  ++summary_.points_dropped;
  auto shallowest = std::min_element(
      points_.begin(), points_.end(),
      [](const ContactPoint& x, const ContactPoint& y) { return x.depth < y.depth; });
  if (shallowest != points_.end() && shallowest->depth < cp.depth) *shallowest = cp;
}

void ContactSystem::detect(std::span<model::State* const> states) {
  const int n = body_count();
  std::fill(transformed_.begin(), transformed_.end(), 0);
  if (world_.ground) {
    const double h = world_.ground_height;
    for (int i = 0; i < n; ++i) {
      const model::State& s = *states[static_cast<std::size_t>(i)];
      const Body& body = bodies_[static_cast<std::size_t>(i)];
      if (s.position.z() - body.shape.bounding_radius >= h) continue;
      const std::size_t start = points_.size();
      for (const Vector4d& e : body.shape.end_spheres) {
        const Vector3d c = s.position + s.R_WB * e.head<3>();
        const double depth = h - (c.z() - e[3]);
        if (!(depth > 0.0)) continue;
        ContactPoint cp;
        cp.a = kGround;
        cp.b = i;
        cp.point_W = Vector3d(c.x(), c.y(), h);
        cp.normal_W = Vector3d::UnitZ();
        cp.depth = depth;
        add_point(cp, start, -1.0);  // end spheres are distinct: nothing to merge
      }
      reduce(start);
    }
  }
  if (!world_.vehicle_contact) return;
  auto transform = [&](int i) {
    const auto ui = static_cast<std::size_t>(i);
    if (transformed_[ui]) return;
    const model::State& s = *states[ui];
    const std::vector<Capsule>& body = bodies_[ui].shape.capsules;
    for (std::size_t k = 0; k < body.size(); ++k) {
      world_capsules_[ui][k] = {s.position + s.R_WB * body[k].p0, s.position + s.R_WB * body[k].p1,
                                body[k].radius};
    }
    transformed_[ui] = 1;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const model::State& si = *states[static_cast<std::size_t>(i)];
      const model::State& sj = *states[static_cast<std::size_t>(j)];
      const double reach = bodies_[static_cast<std::size_t>(i)].shape.bounding_radius +
                           bodies_[static_cast<std::size_t>(j)].shape.bounding_radius;
      if ((sj.position - si.position).squaredNorm() >= reach * reach) continue;
      transform(i);
      transform(j);
      const std::size_t start = points_.size();
      for (const Capsule& ca : world_capsules_[static_cast<std::size_t>(i)]) {
        const Vector3d mid_a = 0.5 * (ca.p0 + ca.p1);
        const double reach_a = 0.5 * (ca.p1 - ca.p0).norm() + ca.radius;
        for (const Capsule& cb : world_capsules_[static_cast<std::size_t>(j)]) {
          const double both = reach_a + 0.5 * (cb.p1 - cb.p0).norm() + cb.radius;
          if ((0.5 * (cb.p0 + cb.p1) - mid_a).squaredNorm() >= both * both) continue;
          const SegmentClosestPoints c = closest_points(ca.p0, ca.p1, cb.p0, cb.p1);
          const Vector3d d = c.on_q - c.on_p;
          const double dist = d.norm(), radii = ca.radius + cb.radius;
          if (!(dist < radii)) continue;
          ContactPoint cp;
          cp.a = i;
          cp.b = j;
          if (dist > 1e-12 * radii) {
            cp.normal_W = d / dist;
          } else {
            // The centre lines cross: push along the line between the centres.
            const Vector3d centres = sj.position - si.position;
            cp.normal_W =
                centres.norm() > 0.0 ? Vector3d(centres.normalized()) : Vector3d(Vector3d::UnitZ());
          }
          cp.depth = radii - dist;
          cp.point_W =
              0.5 * ((c.on_p + ca.radius * cp.normal_W) + (c.on_q - cb.radius * cp.normal_W));
          add_point(cp, start, 0.5 * std::min(ca.radius, cb.radius));
        }
      }
      reduce(start);
    }
  }
}

// A pair touching at many points (a vehicle lying on the ground: every arm and ring end)
// keeps four that span the contact patch: the deepest (of equally deep ones, the farthest
// from the patch's middle), the farthest from it, the one making the largest triangle with
// those, and the one adding most area to it. Load then spreads to
// the patch's edges, as it does on a real frame, rather than onto whichever point the sweeps
// visit first: a point under the centre of mass would carry all of it and friction could
// not stop the vehicle spinning on it.
void ContactSystem::reduce(std::size_t start) {
  const std::size_t count = points_.size() - start;
  if (count <= 4) return;
  const ContactPoint* p = &points_[start];
  Vector3d n = Vector3d::Zero();
  for (std::size_t k = 0; k < count; ++k) n += p[k].normal_W;
  n.normalize();
  auto argmax = [&](auto&& score) {
    std::size_t best = 0;
    double best_score = -1e300;
    for (std::size_t k = 0; k < count; ++k) {
      const double v = score(p[k]);
      if (v > best_score) best_score = v, best = k;
    }
    return std::pair{best, best_score};
  };
  auto area = [&](const Vector3d& a, const Vector3d& b, const Vector3d& x) {
    return n.dot((b - a).cross(x - a));  // twice the signed area seen along n
  };
  std::size_t keep[4];
  std::size_t kept = 1;
  // Among equally deep points (a level frame) the one farthest from the patch's middle.
  Vector3d middle = Vector3d::Zero();
  for (std::size_t k = 0; k < count; ++k) middle += p[k].point_W / static_cast<double>(count);
  keep[0] = argmax([&](const ContactPoint& q) {
              return q.depth + 1e-9 * (q.point_W - middle).norm();  // 1 nm per metre
            }).first;
  const Vector3d x1 = p[keep[0]].point_W;
  const auto [k2, far] = argmax([&](const ContactPoint& q) {
    const Vector3d d = q.point_W - x1;
    return (d - n.dot(d) * n).squaredNorm();
  });
  const double scale = std::sqrt(std::max(far, 0.0));
  if (scale > 1e-9) {
    keep[kept++] = k2;
    const Vector3d x2 = p[k2].point_W;
    const auto [k3, a3] =
        argmax([&](const ContactPoint& q) { return std::abs(area(x1, x2, q.point_W)); });
    if (a3 > 1e-9 * scale * scale) {
      keep[kept++] = k3;
      const Vector3d x3 = p[k3].point_W;
      const double side = area(x1, x2, x3) > 0.0 ? 1.0 : -1.0;  // the triangle's orientation
      const auto [k4, a4] = argmax([&](const ContactPoint& q) {
        const Vector3d& x = q.point_W;
        return std::max(
            {-side * area(x1, x2, x), -side * area(x2, x3, x), -side * area(x3, x1, x)});
      });
      if (a4 > 1e-9 * scale * scale) keep[kept++] = k4;
    }
  }
  ContactPoint chosen[4];
  for (std::size_t k = 0; k < kept; ++k) chosen[k] = p[keep[k]];
  points_.resize(start + kept);
  for (std::size_t k = 0; k < kept; ++k) points_[start + k] = chosen[k];
}

namespace {

double kinetic_energy(double mass, const Matrix3d& inertia, const Matrix3d& R, const Vector3d& v,
                      const Vector3d& w) {
  const Vector3d w_B = R.transpose() * w;
  return 0.5 * mass * v.squaredNorm() + 0.5 * w_B.dot(inertia * w_B);
}

}  // namespace

void ContactSystem::solve(std::span<model::State* const> states) {
  involved_.clear();
  for (Motion& m : motion_) m.involved = false;
  auto involve = [&](int i) {
    if (i == kGround) return;
    Motion& m = motion_[static_cast<std::size_t>(i)];
    if (m.involved) return;
    const model::State& s = *states[static_cast<std::size_t>(i)];
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    m.involved = true;
    m.position = s.position;
    m.R = s.R_WB;
    m.v = m.v_before = s.velocity;
    m.w = m.w_before = s.R_WB * s.omega_B;
    m.inverse_mass = b.inverse_mass;
    m.inertia_inverse_W = s.R_WB * b.inertia_inverse * s.R_WB.transpose();
    m.displacement.setZero();
    involved_.push_back(i);
  };
  rows_.clear();
  for (const ContactPoint& cp : points_) {
    involve(cp.a);
    involve(cp.b);
    Row row;
    row.a = cp.a;
    row.b = cp.b;
    row.n = cp.normal_W;
    const Motion& mb = motion_[static_cast<std::size_t>(cp.b)];
    row.r_b = cp.point_W - mb.position;
    const Matrix3d hb = math::hat(row.r_b);
    // [Mir96] K = (1/m_a + 1/m_b) I - [r_a]x I_a^-1 [r_a]x - [r_b]x I_b^-1 [r_b]x
    row.K = mb.inverse_mass * Matrix3d::Identity() - hb * mb.inertia_inverse_W * hb;
    Vector3d u = mb.v + mb.w.cross(row.r_b);
    if (cp.a != kGround) {
      const Motion& ma = motion_[static_cast<std::size_t>(cp.a)];
      row.r_a = cp.point_W - ma.position;
      const Matrix3d ha = math::hat(row.r_a);
      row.K += ma.inverse_mass * Matrix3d::Identity() - ha * ma.inertia_inverse_W * ha;
      u -= ma.v + ma.w.cross(row.r_a);
      row.restitution = world_.vehicles.restitution;
      row.friction = world_.vehicles.friction;
    } else {
      row.restitution = world_.ground_material.restitution;
      row.friction = world_.ground_material.friction;
    }
    row.K_inverse = row.K.inverse();
    row.nKn = row.n.dot(row.K * row.n);
    row.u_before = u;
    row.u_n = u.dot(row.n);
    rows_.push_back(row);
  }
  for (std::size_t k = 0; k < rows_.size(); ++k) points_[k].approach_speed = -rows_[k].u_n;

  double energy_before = 0.0;
  for (int i : involved_) {
    const Motion& m = motion_[static_cast<std::size_t>(i)];
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    energy_before += kinetic_energy(b.mass, b.inertia, m.R, m.v_before, m.w_before);
  }
  auto energy_gained = [&]() {
    double after = 0.0;
    for (int i : involved_) {
      const Motion& m = motion_[static_cast<std::size_t>(i)];
      const Body& b = bodies_[static_cast<std::size_t>(i)];
      after += kinetic_energy(b.mass, b.inertia, m.R, m.v, m.w);
    }
    return after > energy_before * (1.0 + 1e-10) + 1e-300;
  };
  auto restart = [&]() {
    for (int i : involved_) {
      Motion& m = motion_[static_cast<std::size_t>(i)];
      m.v = m.v_before;
      m.w = m.w_before;
    }
    for (Row& row : rows_) row.lambda.setZero();
  };
  auto solve_with = [&](double friction_scale, bool elastic) {
    // Sweeps that converged stand; stalled or cut short ones are polished where they can be.
    const Sweeps sweeps = sweep(friction_scale, elastic);
    return sweeps == Sweeps::kConverged || polish(friction_scale) || sweeps == Sweeps::kStalled;
  };
  bool limit = !solve_with(1.0, true);
  if (energy_gained()) {
    ++summary_.friction_fallbacks;
    restart();
    limit = !solve_with(0.0, true);
    if (energy_gained()) {
      ++summary_.inelastic_fallbacks;
      restart();
      limit = !solve_with(0.0, false);
    }
  }
  if (limit) ++summary_.iteration_limits;
  for (int i : involved_) {
    const Motion& m = motion_[static_cast<std::size_t>(i)];
    model::State& s = *states[static_cast<std::size_t>(i)];
    s.velocity = m.v;
    s.omega_B = m.R.transpose() * m.w;
  }
  for (std::size_t k = 0; k < rows_.size(); ++k) points_[k].impulse_W = rows_[k].lambda;
}

// Projected block Gauss-Seidel [Cat05]; each block is the one-point solution (contact.hpp).
ContactSystem::Sweeps ContactSystem::sweep(double friction_scale, bool elastic) {
  const double threshold = restitution_threshold_;
  double previous_ratio = 1.0;
  int stalled = 0;
  for (int iteration = 0; iteration < world_.solver.max_iterations; ++iteration) {
    double largest_change = 0.0, largest = 0.0;
    for (Row& row : rows_) {
      Motion& mb = motion_[static_cast<std::size_t>(row.b)];
      Motion* ma = row.a == kGround ? nullptr : &motion_[static_cast<std::size_t>(row.a)];
      Vector3d u = mb.v + mb.w.cross(row.r_b);
      if (ma) u -= ma->v + ma->w.cross(row.r_a);
      const Vector3d u0 = u - row.K * row.lambda;  // what the other points leave
      const double u0_n = u0.dot(row.n);
      // Newton's target; a contact that was separating may close as fast as it separated
      // (so pushing it cannot add energy), one closing slowly is inelastic.
      const double target = row.u_n > 0.0                       ? -row.u_n
                            : (elastic && row.u_n < -threshold) ? -row.restitution * row.u_n
                                                                : 0.0;
      row.bouncing = target > 0.0;
      row.target = target;
      Vector3d lambda = Vector3d::Zero();
      if (u0_n < target) {
        const double mu = friction_scale * row.friction;
        const Vector3d stick = row.K_inverse * (target * row.n - u0);
        const double stick_n = stick.dot(row.n);
        const Vector3d stick_t = stick - stick_n * row.n;
        if (stick_n > 0.0 && stick_t.norm() <= mu * stick_n) {
          lambda = stick;
        } else {
          // Slide: mu lambda_n along the sticking impulse's tangential direction, which opposes
          // the slip where normal and tangential responses do not couple (a ball) and makes
          // the slide meet the stick continuously at the cone's edge.
          const double stick_t_norm = stick_t.norm();
          const Vector3d d =
              stick_t_norm > 0.0 ? Vector3d(stick_t / stick_t_norm) : Vector3d(Vector3d::Zero());
          const Vector3d direction = row.n + mu * d;
          const double den = row.n.dot(row.K * direction);
          // Where friction would make the normal response vanish (den <= 0), no impulse
          // along the cone can meet the target: that point is solved frictionless.
          lambda = den > 1e-3 * row.nKn ? Vector3d((target - u0_n) / den * direction)
                                        : Vector3d((target - u0_n) / row.nKn * row.n);
        }
      }
      const Vector3d change = lambda - row.lambda;
      if (!change.isZero()) {
        mb.v += mb.inverse_mass * change;
        mb.w += mb.inertia_inverse_W * row.r_b.cross(change);
        if (ma) {
          ma->v -= ma->inverse_mass * change;
          ma->w -= ma->inertia_inverse_W * row.r_a.cross(change);
        }
        row.lambda = lambda;
      }
      largest_change = std::max(largest_change, change.norm());
      largest = std::max(largest, lambda.norm());
    }
    if (largest_change <= world_.solver.tolerance * largest) return Sweeps::kConverged;
    // A point touching without closing while it slips has two solutions (no impulse, or a
    // sticking one), and the sweeps can cycle between them at a level far below any physical
    // effect; past 1e-6 a change that no longer shrinks ends them.
    const double ratio = largest_change / largest;
    stalled = ratio < 1e-6 && ratio > 0.98 * previous_ratio ? stalled + 1 : 0;
    if (stalled >= 4) return Sweeps::kStalled;
    previous_ratio = ratio;
  }
  return Sweeps::kCutShort;
}

// The sweeps converge linearly, slowly where two points constrain nearly the same motion.
// With few points their answer is made exact by an active-set solve that starts from the
// state the sweeps gave each point: free; sticking (u = target n); or sliding (lambda = j D,
// D = n + mu t for the tangential direction t of its impulse, normal velocity at target).
// Each round solves the linear system of those states directly and repairs the worst
// inconsistency (a pulling impulse frees its point, a sticking impulse outside its cone
// slides, a free point closing faster than its target takes part). The result is kept only
// when consistent; else the sweeps' answer stands.
bool ContactSystem::polish(double friction_scale) {
  constexpr int kMaxUnknowns = 3 * kPolishPoints;
  const int rows = static_cast<int>(rows_.size());
  if (rows > kPolishPoints) return false;
  enum State { kFree, kSliding, kSticking };
  State state[kPolishPoints];
  Vector3d direction[kPolishPoints];
  auto slide_along = [&](int k, const Vector3d& lambda) {
    const Row& row = rows_[static_cast<std::size_t>(k)];
    const double mu = friction_scale * row.friction;
    const Vector3d t = lambda - lambda.dot(row.n) * row.n;
    direction[k] = row.n + (t.norm() > 0.0 ? Vector3d(mu * t.normalized()) : Vector3d::Zero());
    state[k] = kSliding;
  };
  bool any = false;
  for (int k = 0; k < rows; ++k) {
    const Row& row = rows_[static_cast<std::size_t>(k)];
    const double lambda_n = row.lambda.dot(row.n);
    const double mu = friction_scale * row.friction;
    if (!(lambda_n > 0.0)) {
      state[k] = kFree;
    } else if ((row.lambda - lambda_n * row.n).norm() < mu * lambda_n * (1.0 - 1e-9)) {
      state[k] = kSticking;
    } else {
      slide_along(k, row.lambda);
    }
    any = any || state[k] != kFree;
  }
  if (!any) return false;
  // W: the change of row k's relative velocity per unit impulse of row j.
  auto coupling = [&](const Row& rk, const Row& rj) {
    Matrix3d W = Matrix3d::Zero();
    const int body_k[2] = {rk.a, rk.b}, body_j[2] = {rj.a, rj.b};
    const Vector3d* r_k[2] = {&rk.r_a, &rk.r_b};
    const Vector3d* r_j[2] = {&rj.r_a, &rj.r_b};
    for (int p = 0; p < 2; ++p) {
      for (int q = 0; q < 2; ++q) {
        if (body_k[p] == kGround || body_k[p] != body_j[q]) continue;
        const Motion& m = motion_[static_cast<std::size_t>(body_k[p])];
        const double sign = p == q ? 1.0 : -1.0;  // +1 on b, -1 on a, for each row
        W += sign * (m.inverse_mass * Matrix3d::Identity() -
                     math::hat(*r_k[p]) * m.inertia_inverse_W * math::hat(*r_j[q]));
      }
    }
    return W;
  };
  Matrix3d W[kPolishPoints][kPolishPoints];
  for (int k = 0; k < rows; ++k) {
    for (int j = 0; j < rows; ++j) {
      W[k][j] = coupling(rows_[static_cast<std::size_t>(k)], rows_[static_cast<std::size_t>(j)]);
    }
  }
  using Matrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;
  using Pick = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 3, 3>;
  Vector3d lambda[kPolishPoints];
  for (int round = 0; round < 3 * rows; ++round) {
    int offset[kPolishPoints] = {}, count[kPolishPoints] = {};
    int unknowns = 0;
    for (int k = 0; k < rows; ++k) {
      offset[k] = unknowns;
      count[k] = state[k] == kSticking ? 3 : state[k] == kSliding ? 1 : 0;
      unknowns += count[k];
    }
    Matrix A = Matrix::Zero(unknowns, unknowns);
    Vector b(unknowns);
    for (int k = 0; k < rows; ++k) {
      if (count[k] == 0) continue;
      const Row& rk = rows_[static_cast<std::size_t>(k)];
      // Sticking: u_k = target n (three equations); sliding: n . u_k = target (one).
      const Pick pick = count[k] == 3 ? Pick(Matrix3d::Identity()) : Pick(rk.n.transpose());
      b.segment(offset[k], count[k]) = pick * (rk.target * rk.n - rk.u_before);
      for (int j = 0; j < rows; ++j) {
        if (count[j] == 3) A.block(offset[k], offset[j], count[k], 3) = pick * W[k][j];
        if (count[j] == 1)
          A.block(offset[k], offset[j], count[k], 1) = pick * (W[k][j] * direction[j]);
      }
    }
    Vector x = Vector::Zero(unknowns);
    if (unknowns > 0) {
      const Eigen::CompleteOrthogonalDecomposition<Matrix> decomposition(A);
      x = decomposition.solve(b);
      if (!x.allFinite() || (A * x - b).norm() > 1e-9 * b.norm()) return false;
    }
    // The worst inconsistency, if any.
    int worst = -1;
    double worst_amount = 0.0;
    for (int k = 0; k < rows; ++k) {
      const Row& row = rows_[static_cast<std::size_t>(k)];
      lambda[k] = count[k] == 0   ? Vector3d(Vector3d::Zero())
                  : count[k] == 3 ? Vector3d(x.segment<3>(offset[k]))
                                  : Vector3d(x[offset[k]] * direction[k]);
      const double lambda_n = lambda[k].dot(row.n);
      const double scale = 1e-12 * lambda[k].norm();
      double amount = 0.0;
      if (count[k] > 0 && lambda_n < -scale) {
        amount = -lambda_n / row.nKn;  // in velocity units, like the others
      } else if (count[k] == 3) {
        const double excess =
            (lambda[k] - lambda_n * row.n).norm() - friction_scale * row.friction * lambda_n;
        if (excess > 1e-9 * lambda_n) amount = excess / row.nKn;
      }
      if (amount > worst_amount) worst_amount = amount, worst = k;
    }
    for (int k = 0; k < rows; ++k) {
      if (count[k] != 0) continue;
      const Row& rk = rows_[static_cast<std::size_t>(k)];
      Vector3d u = rk.u_before;
      for (int j = 0; j < rows; ++j) u += W[k][j] * lambda[j];
      const double closing = rk.target - u.dot(rk.n);
      if (closing > 1e-9 * rk.u_before.norm() && closing > worst_amount) {
        worst_amount = closing;
        worst = k;
      }
    }
    if (worst < 0) {
      for (int i : involved_) {
        Motion& m = motion_[static_cast<std::size_t>(i)];
        m.v = m.v_before;
        m.w = m.w_before;
      }
      for (int k = 0; k < rows; ++k) {
        Row& row = rows_[static_cast<std::size_t>(k)];
        row.lambda = lambda[k];
        Motion& mb = motion_[static_cast<std::size_t>(row.b)];
        mb.v += mb.inverse_mass * row.lambda;
        mb.w += mb.inertia_inverse_W * row.r_b.cross(row.lambda);
        if (row.a != kGround) {
          Motion& ma = motion_[static_cast<std::size_t>(row.a)];
          ma.v -= ma.inverse_mass * row.lambda;
          ma.w -= ma.inertia_inverse_W * row.r_a.cross(row.lambda);
        }
      }
      return true;
    }
    const Row& row = rows_[static_cast<std::size_t>(worst)];
    if (state[worst] == kFree) {
      state[worst] = friction_scale * row.friction > 0.0 ? kSticking : kSliding;
      direction[worst] = row.n;
    } else if (lambda[worst].dot(row.n) < 0.0) {
      state[worst] = kFree;
    } else {
      slide_along(worst, lambda[worst]);
    }
  }
  return false;
}

// Split-impulse position correction: translations only, weighted by inverse mass, so that
// the velocities and the centre of mass of a pair are untouched.
void ContactSystem::correct(std::span<model::State* const> states) {
  const double beta = world_.solver.correction, slop = world_.solver.slop;
  if (!(beta > 0.0)) return;
  bool any = false;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    rows_[k].push = 0.0;
    any = any || (points_[k].depth > slop && !rows_[k].bouncing);
  }
  if (!any) return;
  const int sweeps = std::min(world_.solver.max_iterations, 30);
  for (int iteration = 0; iteration < sweeps; ++iteration) {
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      Row& row = rows_[k];
      // Lifting a body out of the overlap of a bounce would add potential energy that its
      // rebound (at e times its closing speed) then keeps: an elastic ball would climb.
      if (row.bouncing) continue;
      const double goal = beta * std::max(0.0, points_[k].depth - slop);
      Motion& mb = motion_[static_cast<std::size_t>(row.b)];
      Motion* ma = row.a == kGround ? nullptr : &motion_[static_cast<std::size_t>(row.a)];
      double moved = mb.displacement.dot(row.n);
      double weight = mb.inverse_mass;
      if (ma) {
        moved -= ma->displacement.dot(row.n);
        weight += ma->inverse_mass;
      }
      const double push = std::max(0.0, row.push + (goal - moved) / weight);
      const double change = push - row.push;
      row.push = push;
      mb.displacement += mb.inverse_mass * change * row.n;
      if (ma) ma->displacement -= ma->inverse_mass * change * row.n;
    }
  }
  for (int i : involved_) {
    states[static_cast<std::size_t>(i)]->position +=
        motion_[static_cast<std::size_t>(i)].displacement;
  }
}

void ContactSystem::log(double t) {
  touched_.clear();
  for (const ContactPoint& cp : points_) {
    const double weight = cp.impulse_W.dot(cp.normal_W);
    if (!(weight > 0.0)) continue;
    const std::size_t p = pair_index(cp.a, cp.b);
    PairSum& sum = sums_[p];
    if (sum.points == 0) {
      sum = PairSum{};
      touched_.push_back(static_cast<int>(p));
    }
    sum.impulse += cp.impulse_W;
    sum.weighted_point += weight * cp.point_W;
    sum.weighted_normal += weight * cp.normal_W;
    sum.weight += weight;
    sum.approach = sum.points == 0 ? cp.approach_speed : std::max(sum.approach, cp.approach_speed);
    ++sum.points;
  }
  // Events of pairs without an impulse this step end.
  for (int p : open_pairs_) {
    if (sums_[static_cast<std::size_t>(p)].points == 0)
      open_event_[static_cast<std::size_t>(p)] = -1;
  }
  open_pairs_.clear();
  for (int p : touched_) {
    const auto up = static_cast<std::size_t>(p);
    PairSum& sum = sums_[up];
    int& open = open_event_[up];
    if (open == -1) {
      if (events_.size() < static_cast<std::size_t>(world_.solver.max_events) &&
          events_.size() < events_.capacity()) {
        Contact c;
        c.time = t;
        const ContactPoint* first = nullptr;
        for (const ContactPoint& cp : points_) {
          if (pair_index(cp.a, cp.b) == up) {
            first = &cp;
            break;
          }
        }
        c.a = first->a;
        c.b = first->b;
        c.point_W = sum.weighted_point / sum.weight;
        c.normal_W = sum.weighted_normal.normalized();
        c.relative_speed = sum.approach;
        c.points = sum.points;
        events_.push_back(c);
        open = static_cast<int>(events_.size() - 1);
      } else {
        ++summary_.events_dropped;
        open = -2;  // dropped, but still going on
      }
    }
    if (open >= 0) {
      Contact& c = events_[static_cast<std::size_t>(open)];
      c.impulse_W += sum.impulse;
      c.end_time = t;
      ++c.steps;
    }
    open_pairs_.push_back(p);
    sum.points = 0;
  }
}

}  // namespace flatflight::sim

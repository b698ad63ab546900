#pragma once
// Rigid-body contact: vehicles' collision shapes, impulses with restitution and Coulomb
// friction between two vehicles and between a vehicle and the ground, penetration
// correction, and the log of contact events. Equations and parameters: docs/simulation.md.
//
// Shapes are unions of capsules (segments swept by a sphere) in the body frame, so that the
// distance between two shapes is the closed-form distance of two segments [Eri05, 5.1.9]
// minus the radii, and the lowest point over a plane is at a capsule's end sphere.
//
// Impulses. A contact point x between bodies a and b has the normal n from a to b; the
// bodies' points there move with u = (v_b + w_b x r_b) - (v_a + w_a x r_a), r = x - centre,
// w in the world frame. An impulse lambda (world frame) on b and -lambda on a changes u by
// K lambda, K = (1/m_a + 1/m_b) I - [r_a]x I_a^-1 [r_a]x - [r_b]x I_b^-1 [r_b]x with
// I^-1 = R J^-1 R^T [Mir96]. At each point, given the velocity u0 the others leave it:
// Newton's restitution sets the normal velocity to target = -e u_n^- (u_n^- the normal
// velocity before the step's impulses, when closing faster than the restitution threshold;
// 0 when closing slower); Coulomb's friction sticks (u_t = 0) when the sticking impulse lies
// in the cone |lambda_t| <= mu lambda_n, else slides: lambda = j (n - mu t), t the direction of
// u0's tangential part, j meeting the normal target. One point is thus solved exactly; several
// (a vehicle lying on the ground, two vehicles touching at several arms) are solved by
// projected block Gauss-Seidel over all points [Cat05], each block the one-point solution.
// Each impulse acts at the same world point on both bodies, so linear momentum and angular
// momentum about any fixed point are conserved to rounding.
//
// Kinetic energy never increases. Frictionless, Newton's targets with e <= 1 cannot add
// energy (docs/simulation.md gives the argument); with Coulomb friction Newton's law can, in
// eccentric impacts where normal and tangential responses couple [Str00]. A step whose
// solution would gain energy is solved again frictionless, and should that gain too (sweeps
// cut short), inelastic and frictionless, which loses energy at every sweep; ContactSummary
// counts both.
//
// Penetration is corrected on positions only (a split impulse: translations by the inverse
// masses, never touching the velocities), so correcting it adds no kinetic energy.
#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "flatflight/model/state.hpp"
#include "flatflight/sim/environment.hpp"

namespace flatflight::sim {

struct Capsule {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  // m, segment end points (body frame)
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();  // a sphere has p1 == p0
  double radius = 0.0;                           // m
};

struct CollisionShape {
  std::vector<Capsule> capsules;  // body frame, about the centre of mass
  // The capsules' end spheres (x, y, z, radius), each position once with the largest radius
  // that ends there: a capsule's lowest point over the ground is on one of its end spheres.
  std::vector<Eigen::Vector4d> end_spheres;
  double bounding_radius = 0.0;  // m, the largest |end point| + radius
};

// A shape from capsules given in the body frame. Throws InputError("shape", ...) for a
// non-finite point or a negative radius.
CollisionShape make_shape(std::vector<Capsule> capsules);

// The vehicle's shape, built from its geometry with capsules of one radius r = thickness / 2:
// the hull a sphere at the centre, an arm from the centre to each rotor hub, and each rotor
// disc of radius rotor_radius as a ring of `ring_segments` capsules whose centre line is the
// regular polygon of circumradius rotor_radius - r about the hub, in the plane normal to b3
// (so the shape reaches the propeller tips and spans the thickness along b3). A rotor
// narrower than r is covered by its arm's end sphere. Without a body_height (0) the shape is
// the sphere of VehicleParams::radius.
struct ShapeOptions {
  int ring_segments = 8;   // 3..64
  double thickness = 0.0;  // m, capsule diameter; 0: VehicleParams::body_height
};
CollisionShape collision_shape(const model::VehicleParams& params,
                               const ShapeOptions& options = {});

// The lowest z of a shape at a pose (m), e.g. to stand a vehicle on the ground.
double lowest_point(const CollisionShape& shape, const Eigen::Vector3d& position,
                    const Eigen::Matrix3d& R_WB);

// Closest points of the segments [p0, p1] and [q0, q1] [Eri05, 5.1.9]: on_p = p0 + s (p1 - p0),
// on_q = q0 + t (q1 - q0), s, t in [0, 1]. For (near-)parallel segments the middle of their
// overlap is taken, so that a contact between parallel arms sits in its middle.
struct SegmentClosestPoints {
  double s = 0.0, t = 0.0;
  Eigen::Vector3d on_p = Eigen::Vector3d::Zero(), on_q = Eigen::Vector3d::Zero();
};
SegmentClosestPoints closest_points(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                    const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

struct ContactMaterial {
  double restitution = 0.5;  // Newton's coefficient e, 0..1
  double friction = 0.3;     // Coulomb's coefficient mu, >= 0
};

struct ContactSolverOptions {
  // Closing slower than this is inelastic (so a vehicle resting on the ground, closing at
  // g h per step, never bounces); the threshold used is at least 2 g h for the step h.
  double restitution_threshold = 0.02;  // m/s
  double slop = 1e-4;                   // m, penetration left uncorrected
  double correction = 0.2;              // fraction of (depth - slop) removed per step; 0: none
  int max_iterations = 100;             // Gauss-Seidel sweeps per step
  double tolerance = 1e-12;             // sweeps end when no impulse changes by more, relative
  int max_points = 1024;                // contact points per step (the shallowest beyond it are
                                        // ignored and counted)
  int max_events = 10000;               // Contact entries kept (later ones are counted)
};

// Throws InputError naming the field ("contact.slop", ...; `prefix` is prepended).
void validate(const ContactMaterial& material, const std::string& prefix);
void validate(const ContactSolverOptions& options);

inline constexpr int kGround = -1;  // the ground's index in ContactPoint and Contact

// One contact point of the last step.
struct ContactPoint {
  int a = kGround, b = 0;                               // a = kGround or a vehicle index < b
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    // m
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // from a to b
  double depth = 0.0;                                   // m, penetration when found
  double approach_speed = 0.0;  // m/s, -u_n before the step's impulses (positive: closing)
  Eigen::Vector3d impulse_W = Eigen::Vector3d::Zero();  // N s on b; a receives -impulse_W
};

// A contact event: two bodies exchanging impulses over consecutive physics steps (an impact
// lasts one step or a few; a vehicle resting on the ground is one long event).
struct Contact {
  double time = 0.0;      // s, first step with an impulse
  double end_time = 0.0;  // s, last step with an impulse
  int a = kGround, b = 0;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    // first step: the points' centroid,
                                                        // weighted by normal impulse
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // first step: from a to b
  Eigen::Vector3d impulse_W = Eigen::Vector3d::Zero();  // N s on b, summed over the event
  double relative_speed = 0.0;  // m/s, normal closing speed before the first impulse (the
                                // largest over the first step's points)
  int steps = 0;                // physics steps with an impulse
  int points = 0;               // contact points in the first step
};

struct ContactSummary {
  bool ground = false;           // whether the ground took part
  long events_dropped = 0;       // contact events beyond max_events, not kept
  long points_dropped = 0;       // contact points beyond max_points, ignored
  long friction_fallbacks = 0;   // steps solved frictionless: friction would have added energy
  long inelastic_fallbacks = 0;  // steps solved inelastic and frictionless, for the same reason
  long iteration_limits = 0;     // steps whose sweeps reached max_iterations
  int most_points = 0;           // most contact points in one step
};

// A body taking part in contact: its inertia and its shape.
struct ContactBody {
  double mass = 0.0;                                      // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // kg m^2, body frame
  CollisionShape shape;
};
ContactBody contact_body(const model::Vehicle& vehicle, CollisionShape shape);

struct ContactWorld {
  bool vehicle_contact = true;  // contact between vehicles
  ContactMaterial vehicles;     // between two vehicles
  bool ground = false;          // whether the ground plane takes part
  double ground_height = 0.0;   // m
  ContactMaterial ground_material{0.3, 0.5};
  ContactSolverOptions solver;
};

// Finds contacts, applies impulses and position corrections, and logs contact events, one
// physics step at a time. Everything a step needs is allocated at construction; a step
// allocates nothing. `gravity` (m/s^2, the largest of the bodies') and the step dt set the
// restitution threshold; `max_steps` (the run's physics steps, 0: unknown) bounds the events
// reserved, at most ContactSolverOptions::max_events.
class ContactSystem {
 public:
  ContactSystem(std::vector<ContactBody> bodies, const ContactWorld& world, double dt,
                double gravity, long max_steps = 0);
  ContactSystem(ContactSystem&&) noexcept;
  ContactSystem& operator=(ContactSystem&&) noexcept;
  ~ContactSystem();

  // One step at time t (s): states[i] is body i's state, changed in place.
  void step(double t, std::span<model::State* const> states);
  void step(double t, std::span<model::State> states);

  const std::vector<Contact>& events() const { return events_; }
  std::vector<Contact> take_events() { return std::move(events_); }
  // The last step's contact points with their impulses.
  std::span<const ContactPoint> points() const { return points_; }
  const ContactSummary& summary() const { return summary_; }
  int body_count() const { return static_cast<int>(bodies_.size()); }

 private:
  struct Body {
    double mass = 0.0, inverse_mass = 0.0;
    Eigen::Matrix3d inertia, inertia_inverse;
    CollisionShape shape;
  };
  struct Motion;  // a body's velocities during the solve
  struct Row;     // a contact point's solver data
  struct PairSum;

  void detect(std::span<model::State* const> states);
  void add_point(const ContactPoint& point, std::size_t pair_start, double merge);
  void reduce(std::size_t pair_start);
  void solve(std::span<model::State* const> states);
  enum class Sweeps { kConverged, kStalled, kCutShort };
  Sweeps sweep(double friction_scale, bool elastic);
  bool polish(double friction_scale);
  static constexpr int kPolishPoints = 8;
  void correct(std::span<model::State* const> states);
  void log(double t);
  std::size_t pair_index(int a, int b) const;

  std::vector<Body> bodies_;
  ContactWorld world_;
  double restitution_threshold_ = 0.0;
  std::vector<std::vector<Capsule>> world_capsules_;
  std::vector<char> transformed_;
  std::vector<ContactPoint> points_;
  std::vector<Row> rows_;
  std::vector<Motion> motion_;
  std::vector<int> involved_;
  std::vector<Contact> events_;
  std::vector<int> open_event_;  // per pair: the event it continues, or -1
  std::vector<PairSum> sums_;    // per pair, this step
  std::vector<int> touched_, open_pairs_;
  std::vector<model::State*> state_pointers_;
  ContactSummary summary_;
};

}  // namespace flatflight::sim

#pragma once
// Scenarios: one or more vehicles, each with its start state and either one controller on one
// reference or a list of sequenced phases (control/sequencer.hpp); a world (bounds, obstacles,
// windows, the ground); impulses; pass criteria. run_scenario flies it in the simulator and
// measures what the criteria ask, per vehicle: tracking errors, tilt, body rate, rotor
// saturation, the basin-guarantee margins of [Lee10] over time (control/basin.hpp), the
// clearance of the vehicle's oriented box to each window's frame and of its sphere to each
// obstacle (both checked at every physics step), phase switches and recovery.
//
// The file format (io/scenario_file.hpp) and docs/scenarios.md describe every field; this
// header holds the values, in SI units and radians.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/control/sequencer.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/model/state.hpp"
#include "flatflight/planning/planner.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"

namespace flatflight::sim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

enum class ScenarioControllerType { kGeometric, kHover, kAttitude };
// "geometric", "hover", "attitude".
const char* to_string(ScenarioControllerType type);

struct ControllerSpec {
  ScenarioControllerType type = ScenarioControllerType::kGeometric;
  control::GeometricGains gains;      // geometric and attitude controllers
  control::GeometricOptions options;  // attitude-error form, feed-forward, thrust shaping
  control::HoverGains hover_gains;    // hover controller
  bool motor_lag_compensation = false;
};

// What a controller tracks.
struct ReferenceSpec {
  enum class Kind {
    kHover,          // hold `position` at `yaw`
    kTrajectory,     // `trajectory` (x, y, z[, yaw]) through the flatness map, held at its end
    kAnalytic,       // `analytic` (flatness/references.hpp) through the flatness map
    kPlan,           // the vehicle's plan (VehicleSpec::plan)
    kAttitude,       // hold `attitude` with collective `thrust`
    kWindowPassage,  // the attitude and thrust of the plan's window passage
  };
  Kind kind = Kind::kHover;
  Vector3d position = Vector3d::Zero();  // m (kHover)
  double yaw = 0.0;                      // rad (kHover)
  trajectory::PiecewisePolynomial trajectory;
  flatness::SinusoidalReference analytic;
  double analytic_duration = 0.0;  // s: after it the analytic reference holds its last point
  Matrix3d attitude = Matrix3d::Identity();  // kAttitude
  std::optional<double> thrust;              // N (kAttitude); default m g
};

// When a phase ends (control::SwitchCondition, plus the window's plane).
struct UntilSpec {
  control::SwitchCondition condition;  // kNever, kDuration, kPositionReached, ...
  int window = -1;                     // >= 0: the plane of world.windows[window] ...
  double window_offset = 0.0;          // ... moved this far along its normal (m), crossed
};

struct PhaseSpec {
  std::string name;
  ControllerSpec controller;
  ReferenceSpec target;
  UntilSpec until;
};

// A vehicle's plan among the world's obstacles (planning::plan).
struct PlanSpec {
  std::vector<planning::PlanningWaypoint> waypoints;
  int window = -1;  // the world's window to pass, -1: none
  std::optional<double> clearance;
  planning::PlannerOptions options;
};

// A vehicle's dynamics: the 3D model, or the planar (y-z) one (model/planar.hpp) under the
// planar controllers (control/planar.hpp), derived from the preset (model::planar_vehicle).
enum class VehicleModel { k3d, kPlanar };

struct VehicleSpec {
  std::string name;
  VehicleModel model = VehicleModel::k3d;
  std::string preset;           // for the report's drawing; empty when given in full
  model::VehicleParams params;  // with overrides applied
  // Isotropic air drag (sim/environment.hpp) for this vehicle; none: the scenario's
  // wind.drag. It acts besides params.linear_drag and quadratic_drag (per body axis).
  std::optional<AirDrag> drag;
  model::State start;               // rotor speeds at hover unless given
  bool start_on_reference = false;  // start in the reference's state at t = 0 (flatness map)
  std::optional<PlanSpec> plan;
  // One controller on one reference, or (phases not empty) the sequenced phases.
  ControllerSpec controller;
  ReferenceSpec reference;
  std::vector<PhaseSpec> phases;
  double control_rate = kDefaultControlRate;  // Hz
  // recovered: from some time to the end, within these of the final reference.
  double recovery_position = 0.1;              // m
  double recovery_speed = 0.2;                 // m/s
  double recovery_tilt = 0.17453292519943295;  // rad (10 degrees)
};

struct ScenarioWindow {
  std::string name;
  planning::Window window;
};

struct ScenarioWorld {
  std::optional<planning::World> obstacles;  // bounds and obstacles, when given
  std::vector<ScenarioWindow> windows;
  // The plane z = ground_height with contact (sim/environment.hpp): on, it takes part when
  // every vehicle starts at or above it (GroundMode::kAuto); off, never.
  bool ground = true;
  double ground_height = 0.0;       // m
  double ground_restitution = 0.3;  // Newton's e against the ground, 0..1
  double ground_friction = 0.5;     // Coulomb's mu against the ground
};

enum class Metric {
  kRmsPositionError,         // m, over the reference's tracking span (see VehicleMetrics)
  kMaxPositionError,         // m, over the whole run
  kFinalPositionError,       // m, last sample
  kMaxTilt,                  // rad
  kMaxBodyRate,              // rad/s
  kMaxSpeed,                 // m/s
  kSaturationTime,           // s with a rotor set-point at its limit
  kRecovered,                // s: when the vehicle recovered (criterion max: by then)
  kMinWindowClearance,       // m, box to every window's frame, every physics step
  kMinObstacleClearance,     // m, sphere to every obstacle, every physics step
  kMinTrackingMargin,        // (rad/s)^2, the tracking basin inequality's margin
  kBasinGuaranteedFraction,  // fraction of samples inside the tracking guarantee
};
// "rms_position_error", ...; metric_from_name throws InputError(field) listing the names.
const char* to_string(Metric metric);
Metric metric_from_name(const std::string& name, const std::string& field);
// The unit the summary states the metric in ("m", "rad", "s", ...).
const char* metric_unit(Metric metric);
std::vector<std::string> metric_names();

struct Criterion {
  int vehicle = 0;
  Metric metric = Metric::kMaxPositionError;
  std::optional<double> max, min;  // at least one
  int ratio_to = -1;  // >= 0: the bound applies to value / (the same metric of that vehicle)
  std::string name;   // shown; default "<vehicle> <metric> <= max"
};

struct ScenarioSettings {
  double duration = 5.0;                  // s
  double physics_dt = kDefaultPhysicsDt;  // s
  double log_rate = kDefaultLogRate;      // Hz
  std::uint64_t seed = 0;                 // for what draws random numbers (nothing yet)
};

struct Scenario {
  std::string name, description, source;
  // The files the scenario read besides `source` (trajectory files), as given to the reader
  // (relative to the working folder): a run must not write over them.
  std::vector<std::string> inputs;
  ScenarioSettings settings;
  ScenarioWorld world;
  std::vector<Impulse> impulses;
  // Mean wind, gusts and the drag for vehicles without their own (VehicleSpec::drag, which
  // run_scenario puts in wind.vehicle_drag).
  Wind wind;
  double restitution = 0.5;  // vehicle on vehicle (Newton's e)
  double friction = 0.3;     // vehicle on vehicle (Coulomb's mu)
  std::vector<VehicleSpec> vehicles;
  std::vector<Criterion> criteria;
};

// Throws InputError naming the field ("vehicles[1].phases[0].until", "criteria[2].vehicle",
// "disturbances.wind.gusts[0].duration", "vehicles[1].drag.linear").
void validate(const Scenario& scenario);

// The air the run flies in: scenario.wind with each vehicle's own drag (VehicleSpec::drag)
// in vehicle_drag, the others' from wind.drag.
Wind scenario_wind(const Scenario& scenario);

// Per vehicle, from the log samples (log_rate) unless stated.
struct VehicleMetrics {
  double rms_position_error = 0.0;                  // m, over [tracking_start, tracking_end]
  double tracking_start = 0.0, tracking_end = 0.0;  // s
  double max_position_error = 0.0;                  // m, whole run
  double max_position_error_time = 0.0;
  double final_position_error = 0.0;
  double max_tilt = 0.0;         // rad
  double max_body_rate = 0.0;    // rad/s
  double max_speed = 0.0;        // m/s
  double saturation_time = 0.0;  // s: samples with a rotor at its limit x the log period
  bool recovered = false;
  double recovery_time = 0.0;  // s, when recovered
  // Box of the airframe to the windows' frames, sphere to the obstacles: every physics step.
  std::optional<double> min_window_clearance, min_obstacle_clearance;  // m
  double min_window_clearance_time = 0.0, min_obstacle_clearance_time = 0.0;
  // The tracking inequality of control/basin.hpp at the geometric law's R_des.
  double min_tracking_margin = 0.0;
  double basin_guaranteed_fraction = 0.0;
  double min_altitude = 0.0;  // m, lowest centre height minus the airframe's radius
};

struct PhaseRecord {
  std::string name;
  double start = 0.0, end = 0.0;  // s
  std::string reason;             // why it ended ("" for the last)
};

struct VehicleOutcome {
  std::string name;
  std::vector<PhaseRecord> phases;  // the phases flown, in order (one when none are given)
  VehicleMetrics metrics;
  std::optional<planning::Plan> plan;
};

// A scenario criterion (Criterion: any metric, bounds from the file) as measured; a flight's
// fixed criteria (sim::FlightCriteria) are sim::CriterionResult, flight.hpp.
struct CriterionOutcome {
  Criterion criterion;
  std::string name;
  double value = 0.0;   // measured (a ratio when ratio_to >= 0)
  bool defined = true;  // false: nothing measured (no window, never recovered): failed
  bool passed = false;
  std::string reason;  // one line, for a failure
};

struct ScenarioResult {
  Result simulation;  // logs: diagnostics phase, x_ref.. (docs/scenarios.md)
  std::vector<VehicleOutcome> vehicles;
  std::vector<CriterionOutcome> criteria;
  bool passed = false;  // every criterion passed and nothing diverged
  std::string failure;  // the first failure, one line
};

struct ScenarioRunOptions {
  // Called with the simulated time's fraction done (0..1), at most every 1% of the run.
  std::function<void(double fraction)> progress;
};

// Plans, simulates and measures. Throws InputError for an invalid scenario (or a plan that
// cannot be made); a diverged run is a result that failed.
ScenarioResult run_scenario(const Scenario& scenario, const ScenarioRunOptions& options = {});

}  // namespace flatflight::sim

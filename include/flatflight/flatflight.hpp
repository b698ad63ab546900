#pragma once
// The public API of flatflight in one include. The main job, plan -> check -> fly:
//
//   planning::plan_waypoints(io::WaypointFile)  or  planning::plan(MinimumDerivativeProblem)
//     -> planning::PlannedTrajectory (a trajectory::PiecewisePolynomial and its cost)
//   sim::fly(vehicle, trajectory, sim::FlightSettings)
//     -> sim::FlightResult: flatness::FeasibilityReport, the simulation log, FlightMetrics
//   io::write_flight(dir, result)  -> trajectory.json, log.csv, summary.json (atomically)
//
// README.md shows it in a dozen lines (examples/cpp/main_job.cpp); docs/architecture.md
// maps the modules.
#include "flatflight/control/attitude.hpp"
#include "flatflight/control/basin.hpp"
#include "flatflight/control/controller.hpp"
#include "flatflight/control/flat_reference.hpp"
#include "flatflight/control/geometric.hpp"
#include "flatflight/control/hover.hpp"
#include "flatflight/control/motor_lag.hpp"
#include "flatflight/control/reference.hpp"
#include "flatflight/control/sequencer.hpp"
#include "flatflight/error.hpp"
#include "flatflight/flatness/attitude.hpp"
#include "flatflight/flatness/feasibility.hpp"
#include "flatflight/flatness/flat_output.hpp"
#include "flatflight/flatness/flatness_map.hpp"
#include "flatflight/flatness/planar.hpp"
#include "flatflight/flatness/references.hpp"
#include "flatflight/flatness/time_scaling.hpp"
#include "flatflight/io/atomic_file.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/flight_files.hpp"
#include "flatflight/io/log_csv.hpp"
#include "flatflight/io/samples_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"
#include "flatflight/math/so3.hpp"
#include "flatflight/model/dynamics.hpp"
#include "flatflight/model/planar.hpp"
#include "flatflight/model/presets.hpp"
#include "flatflight/model/state.hpp"
#include "flatflight/model/vehicle.hpp"
#include "flatflight/planning/waypoint_problem.hpp"
#include "flatflight/sim/batch.hpp"
#include "flatflight/sim/batch_shard.hpp"
#include "flatflight/sim/flight.hpp"
#include "flatflight/sim/monte_carlo.hpp"
#include "flatflight/sim/simulator.hpp"
#include "flatflight/trajectory/derivative_order.hpp"
#include "flatflight/trajectory/min_derivative.hpp"
#include "flatflight/trajectory/piecewise_polynomial.hpp"
#include "flatflight/trajectory/refit.hpp"
#include "flatflight/trajectory/time_allocation.hpp"
#include "flatflight/trajectory/yaw.hpp"

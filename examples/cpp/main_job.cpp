// Plan a minimum-snap trajectory through three waypoints, check it against the Crazyflie's
// limits, fly it in closed loop and write trajectory.json, log.csv and summary.json.
#include <cstdio>
#include <flatflight/flatflight.hpp>

int main() {
  namespace ff = flatflight;
  const ff::model::Vehicle vehicle = ff::model::preset("crazyflie");
  const ff::io::WaypointFile waypoints = ff::io::parse_waypoints_yaml(
      "waypoints: [[0, 0, 1], [1, 0.5, 1.2], [2, 0, 1]]", "inline.yaml");
  const ff::planning::PlannedTrajectory plan = ff::planning::plan_waypoints(waypoints);
  const ff::sim::FlightResult flight = ff::sim::fly(vehicle, plan.trajectory, {});
  ff::io::write_flight("flight-out", flight, waypoints.source);
  std::printf("%s, final position error %.2e m\n", flight.feasibility.describe().c_str(),
              flight.metrics.final_position_error);
  return flight.feasibility.feasible && !flight.diverged() ? 0 : 1;
}

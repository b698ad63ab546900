#pragma once
// Planar vehicles in a scenario (VehicleModel::kPlanar): the checks on what they cannot use,
// and their flight with model::planar_vehicle_step under the planar controllers
// (control/planar.hpp), logged in the 3D log's columns (docs/scenarios.md, "Planar vehicles").
#include <functional>
#include <string>
#include <vector>

#include "flatflight/sim/scenario.hpp"

namespace flatflight::sim::detail {

// Throws InputError naming the field for a planar vehicle in a scenario that mixes it with 3D
// vehicles, gives it impulses, windows, obstacles or the ground, or any position off x = 0.
void validate_planar(const Scenario& scenario);

// Whether the scenario's vehicles are planar (validate_planar: all or none).
bool is_planar(const Scenario& scenario);

// Flies every vehicle of a planar scenario for settings.duration at settings.physics_dt,
// each controller at its vehicle's rate. plans[i]: vehicle i's plan or null. The logs carry
// `diagnostic_names` (scenario.cpp's columns); min_altitude[i] is the lowest centre height
// minus the airframe's radius, at every physics step.
Result fly_planar(const Scenario& scenario, const std::vector<const planning::Plan*>& plans,
                  const std::vector<std::string>& diagnostic_names,
                  const std::function<void(double fraction)>& progress,
                  std::vector<double>& min_altitude);

}  // namespace flatflight::sim::detail

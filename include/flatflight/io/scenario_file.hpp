#pragma once
// Scenario files (`format: flatflight-scenario`, version 1, YAML): vehicles with their start
// states, references, controllers or sequenced phases, the world, impulses and pass
// criteria, read into a sim::Scenario. Every key is checked; an unknown key, a wrong type, a
// non-finite number or a value out of range is an InputError naming the file, the line and
// the key (`aggressive.yaml:12: vehicles[0].controller.type: expected geometric, hover or
// attitude, got 'pid'`). Units are SI and radians, except keys ending in `_deg` (degrees).
// Every key, its unit and its default: docs/scenarios.md.
#include <filesystem>
#include <string>
#include <string_view>

#include "flatflight/sim/scenario.hpp"

namespace flatflight::io {

// `source` names the text in messages; `base` is the folder relative paths inside it
// (`reference: {trajectory: FILE}`) are read from.
sim::Scenario parse_scenario_yaml(std::string_view text, const std::string& source = {},
                                  const std::filesystem::path& base = {});
sim::Scenario read_scenario(const std::filesystem::path& path);

}  // namespace flatflight::io

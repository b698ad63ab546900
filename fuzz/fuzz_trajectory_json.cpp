// Trajectory JSON: parse; what parses must be a trajectory a flight can use
// (trajectory_checks.hpp) and write back and re-read bit-identically with the same warnings.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "flatflight/io/trajectory_json.hpp"
#include "fuzz_support.hpp"
#include "trajectory_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_input_error_only([&] {
    std::vector<std::string> warnings, again_warnings;
    const auto traj = io::parse_trajectory_json(text, "fuzz.json", &warnings);
    fuzz::check_trajectory(traj);
    const auto again =
        io::parse_trajectory_json(io::format_trajectory_json(traj), "again", &again_warnings);
    fuzz::require(again.durations() == traj.durations(), "durations do not round-trip");
    fuzz::require(std::equal(again.coefficients().begin(), again.coefficients().end(),
                             traj.coefficients().begin(), traj.coefficients().end()),
                  "coefficients do not round-trip");
    fuzz::require(again_warnings == warnings, "warnings change in the round trip");
  });
  return 0;
}

// Trajectory JSON: parse; what parses must write back and re-read bit-identically.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "flatflight/io/trajectory_json.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_input_error_only([&] {
    const auto traj = io::parse_trajectory_json(text, "fuzz.json");
    for (double c : traj.coefficients()) fuzz::require(std::isfinite(c), "non-finite coefficient");
    for (double d : traj.durations()) fuzz::require(d > 0.0 && std::isfinite(d), "bad duration");
    const auto again = io::parse_trajectory_json(io::format_trajectory_json(traj), "again");
    fuzz::require(again.durations() == traj.durations(), "durations do not round-trip");
    fuzz::require(std::equal(again.coefficients().begin(), again.coefficients().end(),
                             traj.coefficients().begin(), traj.coefficients().end()),
                  "coefficients do not round-trip");
  });
  return 0;
}

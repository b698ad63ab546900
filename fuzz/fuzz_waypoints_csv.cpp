// Waypoint CSV: parse, then build the planning problem for every order and solve it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "flatflight/io/waypoints.hpp"
#include "fuzz_support.hpp"
#include "waypoint_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  flatflight::fuzz::expect_input_error_only([&] {
    const auto file = flatflight::io::parse_waypoints_csv(text, "fuzz.csv");
    flatflight::fuzz::check_waypoint_file(file);
  });
  return 0;
}

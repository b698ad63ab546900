// Waypoint YAML: parse, then build the planning problem for every order and solve it.
// Bad input must be an InputError; a solved trajectory must pass through the waypoints; and a
// file that parses, followed by a second document, must be refused as such.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "flatflight/io/waypoints.hpp"
#include "fuzz_support.hpp"
#include "waypoint_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  flatflight::fuzz::expect_input_error_only([&] {
    const auto file = flatflight::io::parse_waypoints_yaml(text, "fuzz.yaml");
    flatflight::fuzz::check_waypoint_file(file);
    const std::string twice = std::string(text) + "\n---\n" + std::string(text);
    try {
      flatflight::io::parse_waypoints_yaml(twice, "twice.yaml");
      flatflight::fuzz::finding("a second YAML document was accepted");
    } catch (const flatflight::InputError& e) {
      flatflight::fuzz::require(e.field() == "document" || e.field() == "yaml",
                                std::string("a second document refused as ") + e.what());
    }
  });
  return 0;
}

// Sampled-trajectory CSV (read back by tools and tests): parse; values must be finite.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "flatflight/io/samples_csv.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_input_error_only([&] {
    const auto s = io::parse_samples_csv(text, "fuzz.csv");
    fuzz::require(s.values.cols() == static_cast<Eigen::Index>(s.columns.size()),
                  "column count disagrees with the header");
    fuzz::require(s.values.allFinite(), "non-finite value accepted");
  });
  return 0;
}

#pragma once
// Shared by the fuzz targets: what counts as a finding, and how bytes become numbers.
//
// A finding is a crash, a sanitizer report, an exception other than flatflight::InputError
// escaping a parser or solver, or a result that breaks a stated guarantee (a NaN, a violated
// constraint); the last two abort() with a message so libFuzzer saves the input.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// "%.17g": the exact double, for messages.
inline std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline void require(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

// Runs f; InputError is the expected answer to bad input, anything else is a finding.
template <class F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    finding(std::string("unexpected exception (not InputError): ") + e.what());
  }
}

// A double that is often special (NaN, +-inf, 0, -0, huge, tiny) and otherwise a signed
// decimal mantissa times 10^e, e in [-12, 12], so the interesting scales come up.
inline double consume_double(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 15)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 0.0;
    case 4:
      return -0.0;
    case 5:
      return in.ConsumeFloatingPoint<double>();  // anywhere in the finite range
    case 6:
      return std::numeric_limits<double>::denorm_min();
    default: {
      const double mantissa = in.ConsumeFloatingPointInRange<double>(-10.0, 10.0);
      const int e = in.ConsumeIntegralInRange<int>(-12, 12);
      return mantissa * std::pow(10.0, e);
    }
  }
}

// A finite double in [lo, hi].
inline double consume_in(FuzzedDataProvider& in, double lo, double hi) {
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

}  // namespace flatflight::fuzz

#pragma once
// The InputError a call throws, for tests of messages:
//   const InputError e = flatflight::testing::expect_input_error([&] { parse(...); });
// A call that throws none is a test failure (and returns an empty error).
#include <gtest/gtest.h>

#include "flatflight/error.hpp"

namespace flatflight::testing {

template <class F>
InputError expect_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "");
}

}  // namespace flatflight::testing

#pragma once
// What a call throws, as text, so a test can compare the exact message a user sees.
#include <exception>
#include <string>

#include "flatflight/error.hpp"

namespace flatflight::testing {

struct Thrown {
  std::string kind;  // "InputError", "other", or "nothing"
  std::string what;
  std::string field, file;
  int line = 0;
  std::string message;  // InputError::message(): what() without file, line and field
};

template <class F>
Thrown thrown_by(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {"InputError", e.what(), e.field(), e.file(), e.line(), e.message()};
  } catch (const std::exception& e) {
    return {"other", e.what(), {}, {}, 0, {}};
  }
  return {"nothing", {}, {}, {}, 0, {}};
}

// The InputError's what(), or a marker naming what happened instead (so a failure says it).
template <class F>
std::string input_error(F&& f) {
  const Thrown t = thrown_by(f);
  if (t.kind == "InputError") return t.what;
  return "<" + t.kind + (t.what.empty() ? "" : ": " + t.what) + ">";
}

}  // namespace flatflight::testing

#pragma once
// A progress bar on standard error for runs over a second: the fraction done and an estimate
// of the time left, redrawn in place. Quiet when standard error is not a terminal (logs, pipes,
// tests) and for runs that end within their first second.
#include <chrono>
#include <string>

#include "flatflight/sim/simulator.hpp"

namespace flatflight::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // clears the line if it was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(long done, long total);
  // A sim::ProgressFn bound to this bar (which must outlive the run).
  sim::ProgressFn callback();

 private:
  std::string label_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace flatflight::cli

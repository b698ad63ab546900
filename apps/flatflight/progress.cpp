#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "flatflight/error.hpp"

namespace flatflight::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

void ProgressBar::update(long done, long total) {
  if (!terminal_ || total <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Nothing in the first second; then at most ten redraws a second.
  if (elapsed < 1.0 || (drawn_ && now - last_draw_ < std::chrono::milliseconds(100))) return;
  last_draw_ = now;
  drawn_ = true;
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(kWidth - filled), '.');
  const std::string left =
      fraction > 0.0 ? format_number(elapsed * (1.0 - fraction) / fraction, 2) + " s left" : "";
  std::fprintf(stderr, "\r\033[K%s [%s] %3.0f%% %s", label_.c_str(), bar.c_str(), 100.0 * fraction,
               left.c_str());
  std::fflush(stderr);
}

sim::ProgressFn ProgressBar::callback() {
  return [this](long done, long total) { update(done, total); };
}

}  // namespace flatflight::cli

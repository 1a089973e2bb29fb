#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace apfc::cli {

Progress::Progress(bool quiet, double duration)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), duration_(duration) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string Progress::line(double f, double duration, double el) {
  f = std::clamp(f, 0.0, 1.0);
  char buf[160];
  if (f > 0.0) {
    std::snprintf(buf, sizeof buf,
                  "t = %.4g of %.4g s simulated (%3.0f%%), %.1f s wall, ~%.0f s left", f * duration,
                  duration, 100.0 * f, el, el * (1.0 - f) / f);
  } else {
    std::snprintf(buf, sizeof buf, "t = 0 of %.4g s simulated, %.1f s wall", duration, el);
  }
  return buf;
}

void Progress::operator()(double f) {
  if (quiet_) return;
  const double el = elapsed();
  if (el < 1.0) return;
  const double every = tty_ ? 0.2 : 2.0;
  if (last_ >= 0.0 && el - last_ < every) return;
  last_ = el;
  const std::string text = line(f, duration_, el);
  if (tty_) {
    std::fprintf(stderr, "\r  %-70s", text.c_str());
    shown_ = true;
  } else {
    std::fprintf(stderr, "  %s\n", text.c_str());
  }
  std::fflush(stderr);
}

void Progress::done() {
  if (shown_) std::fprintf(stderr, "\r  %-70s\n", line(1.0, duration_, elapsed()).c_str());
  shown_ = false;
}

}  // namespace apfc::cli

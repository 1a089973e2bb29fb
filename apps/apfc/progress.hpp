// The progress line of a long run on stderr, on simulated time: the time reached of the
// duration, the wall time so far and the time left (from the rate so far). Silent for the first
// second; then on a terminal redrawn in place (at most 5 times a second), otherwise one line at
// least every 2 s of wall time.
#pragma once

#include <chrono>
#include <string>

namespace apfc::cli {

class Progress {
 public:
  Progress(bool quiet, double duration);
  // fraction: of the simulated time done, in [0, 1].
  void operator()(double fraction);
  // Ends a line drawn in place.
  void done();
  double elapsed() const;
  // The text of one progress report (for the tests).
  static std::string line(double fraction, double duration, double elapsed);

 private:
  bool quiet_, tty_, shown_ = false;
  double duration_, last_ = -1.0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace apfc::cli

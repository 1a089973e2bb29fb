// The phase machine's blend (control/task_phases.cpp and task_phases_reference.cpp): private to
// the control sources.
#pragma once

#include <algorithm>
#include <cmath>

namespace apfc {

// (1 - cos(pi x)) / 2 on [0, 1], clamped: a smooth 0 -> 1
inline double smoothStep(double x) noexcept {
  x = std::min(1.0, std::max(0.0, x));
  return 0.5 * (1.0 - std::cos(M_PI * x));
}

}  // namespace apfc

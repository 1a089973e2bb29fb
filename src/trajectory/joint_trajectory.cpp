#include "apfc/trajectory/joint_trajectory.hpp"

#include <cmath>

namespace apfc {

void JointTrajectory::evaluate(double t, VectorRef x, VectorRef xd, VectorRef xdd) const noexcept {
  for (int i = 0; i < size(); ++i) {
    const SineLaw& s = laws_[i];
    const double arg = s.omega * t + s.phase;
    x[i] = s.offset + s.rate * t + s.amplitude * std::sin(arg);
    xd[i] = s.rate + s.amplitude * s.omega * std::cos(arg);
    xdd[i] = -s.amplitude * s.omega * s.omega * std::sin(arg);
  }
}

}  // namespace apfc

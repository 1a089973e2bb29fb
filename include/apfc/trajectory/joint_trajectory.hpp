// Time laws for a set of joint coordinates: position, velocity and acceleration at time t.
#pragma once

#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {

// One coordinate's time law: x(t) = offset + amplitude sin(omega t + phase) (+ rate t).
struct SineLaw {
  double amplitude = 1.0;  // [rad] or [m]
  double omega = 1.0;      // angular frequency [rad/s]
  double phase = 0.0;      // [rad]
  double offset = 0.0;     // [rad] or [m]
  double rate = 0.0;       // constant drift [rad/s] or [m/s]
};

class JointTrajectory {
 public:
  explicit JointTrajectory(std::vector<SineLaw> laws) : laws_(std::move(laws)) {}
  int size() const { return static_cast<int>(laws_.size()); }
  // x(t), xd(t), xdd(t), each of size(); real-time safe.
  void evaluate(double t, VectorRef x, VectorRef xd, VectorRef xdd) const noexcept;

 private:
  std::vector<SineLaw> laws_;
};

}  // namespace apfc

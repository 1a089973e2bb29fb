// A piecewise-constant desired force: lambda_d switches to new values at given instants, on top of
// any motion generator. Used to press, release and press again (a contact loss on a unilateral
// table when the new lambda_d pulls), or to step the set-point.
//
//   lambda_d(t) = lambda_d,k  for t_k <= t < t_k+1,   lambda_d(t) = lambda_d,0 (the scenario's
//                                                      force.lambda_d) before t_1
#pragma once

#include <memory>
#include <vector>

#include "apfc/trajectory/reference_generator.hpp"

namespace apfc {

struct ForceStep {
  double t = 0.0;   // switch time [s]
  Vector lambda_d;  // the desired multipliers from t on (r)
};

class ForceSchedule final : public ReferenceGenerator {
 public:
  // steps sorted by time (throws std::invalid_argument otherwise, or on a size other than r).
  ForceSchedule(std::unique_ptr<ReferenceGenerator> motion, Vector lambda_d0,
                std::vector<ForceStep> steps);

  // The motion of the wrapped generator, and lambda_d(t). Real-time safe.
  Status evaluate(double t, Reference& ref) noexcept override;

 private:
  std::unique_ptr<ReferenceGenerator> motion_;
  Vector lambda_d0_;
  std::vector<ForceStep> steps_;
};

}  // namespace apfc

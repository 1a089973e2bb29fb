#include "apfc/control/parameter_adaptation.hpp"

#include <Eigen/LU>

namespace apfc {

GradientAdaptation::GradientAdaptation(const Vector& theta_hat0, const Matrix& Gamma1)
    : theta_hat0_(theta_hat0),
      Gamma1_inv_(Gamma1.inverse()),
      ytx_(Vector::Zero(theta_hat0.size())) {}

void GradientAdaptation::initialState(double, const JointStart&, VectorRef x) { x = theta_hat0_; }

Status GradientAdaptation::rate(const AdaptationPoint& p, const VectorCRef&,
                                VectorRef xdot) noexcept {
  // theta_hat_dot = -Gamma1^-1 Y^T xb2 (eq. 31)
  gradientRate(Gamma1_inv_, p.Y, p.xb2, ytx_, xdot);
  return Status::Ok;
}

}  // namespace apfc

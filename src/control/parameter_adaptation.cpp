#include "apfc/control/parameter_adaptation.hpp"

#include <Eigen/LU>

#include "gemv_order.hpp"

namespace apfc {

GradientAdaptation::GradientAdaptation(const Vector& theta_hat0, const Matrix& Gamma1)
    : theta_hat0_(theta_hat0),
      Gamma1_inv_(Gamma1.inverse()),
      Gamma1_inv_diag_(Gamma1_inv_.diagonal()),
      diagonal_(Gamma1_inv_.isDiagonal(0.0)),
      ytx_(Vector::Zero(theta_hat0.size())) {}

void GradientAdaptation::initialState(double, const JointStart&, VectorRef x) { x = theta_hat0_; }

Status GradientAdaptation::rate(const AdaptationPoint& p, const VectorCRef&,
                                VectorRef xdot) noexcept {
  // theta_hat_dot = -Gamma1^-1 Y^T xb2 (eq. 31); Y^T xb2 at the iiwa's n = 7 by the product of
  // gemv_order.hpp (the gemv kernel's sums in its order: the same bits, no dispatch), Gamma1^-1
  // entry by entry when it is diagonal (the dense product's bits, gradientRateDiagonal); Y^T xb2
  // as the controller formed it when it did so without Y
  if (p.Ytxb2 != nullptr) {
    if (diagonal_)
      gradientRateDiagonal(Gamma1_inv_diag_, *p.Ytxb2, xdot);
    else
      xdot.noalias() = -Gamma1_inv_ * *p.Ytxb2;
    return Status::Ok;
  }
  if (p.Y.rows() == 7)
    detail::productTransposed<7>(static_cast<int>(p.Y.cols()), p.Y.data(), p.xb2.data(),
                                 ytx_.data());
  else
    ytx_.noalias() = p.Y.transpose() * p.xb2;
  if (diagonal_)
    gradientRateDiagonal(Gamma1_inv_diag_, ytx_, xdot);
  else
    xdot.noalias() = -Gamma1_inv_ * ytx_;
  return Status::Ok;
}

}  // namespace apfc

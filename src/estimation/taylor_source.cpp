#include "apfc/estimation/taylor_source.hpp"

#include <Eigen/LU>

namespace apfc {

TaylorSource::TaylorSource(int r, const TaylorParams& params, const Matrix& K_f,
                           const Matrix& Gamma3)
    : taylor_(r, params),
      K_f_(K_f),
      Gamma3_inv_(Gamma3.inverse()),
      lambda_(Vector::Zero(r)),
      Kfxb2_(Vector::Zero(K_f.rows())),
      s_(Vector::Zero(r)),
      wts_(Vector::Zero(r * params.p)) {}

void TaylorSource::initialState(double t0, const JointStart& /*start*/, VectorRef x) {
  taylor_.reset(t0, x);
  lambda_.setZero();
}

Status TaylorSource::estimate(double t, const VectorCRef& /*q*/, const VectorCRef& /*qd*/,
                              const VectorCRef& /*theta_hat*/, const VectorCRef& x, VectorRef a,
                              MatrixRef /*B_tau*/) noexcept {
  // lambda_hat = W_lambda psi_hat (eq. 10 without the remainder)
  taylor_.estimate(t, x, a);
  lambda_ = a;
  return Status::Ok;
}

Status TaylorSource::derivative(const LawPoint& p, const VectorCRef& /*x*/,
                                VectorRef xdot) noexcept {
  // psi_hat_dot = Gamma3^-1 W_lambda^T (J K_f xb2) (eq. 33)
  taylorRate(taylor_, p.t, K_f_, p.J, p.xb2, Kfxb2_, s_, wts_, Gamma3_inv_, xdot);
  return Status::Ok;
}

}  // namespace apfc

#include "apfc/control/inertia_floor.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace apfc {

namespace {

// restoring rate k_r of the inertia floor [1/s]; explicit Euler at 1 kHz needs k_r h < 1
constexpr double kInertiaFloorRate = 100.0;

}  // namespace

InertiaFloor::InertiaFloor(const RobotModel& model, double delta, const Matrix& Gamma1)
    : model_(model),
      n_(model.nq()),
      delta_(delta),
      Gamma1_inv_(Gamma1.inverse()),
      rdata_(model.createData()),
      Mhat_(Matrix::Zero(n_, n_)),
      Mshift_(Matrix::Zero(n_, n_)),
      Mv_(Matrix::Zero(n_, model.numParameters())),
      Yz_(Matrix::Zero(n_, model.numParameters())),
      vmin_(Vector::Zero(n_)),
      zero_n_(Vector::Zero(n_)),
      gmin_(Vector::Zero(model.numParameters())),
      Ginv_g_(Vector::Zero(model.numParameters())),
      Meig_(n_),
      Mshift_llt_(n_) {
  reset();
}

void InertiaFloor::reset() noexcept {
  vmin_.setOnes();
  vmin_.normalize();
  mhat_min_ = 0.0;
  min_stale_ = false;
}

void InertiaFloor::signals(VectorRef out) const noexcept {
  if (min_stale_) {
    Meig_.compute(Mhat_, Eigen::EigenvaluesOnly);
    mhat_min_ = Meig_.eigenvalues()[0];
    min_stale_ = false;
  }
  out[0] = mhat_min_;
}

void InertiaFloor::project(const VectorCRef& theta_hat, const VectorCRef& q,
                           VectorRef theta_hat_dot) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  model_.mass(theta_hat, q, *rdata_, Mhat_);
  // above the floor when M_hat - delta I has a Cholesky factor (n^3 / 6): the eigen-solve only
  // below it, and for the logged lambda_min when the signals are read
  Mshift_ = Mhat_;
  Mshift_.diagonal().array() -= delta_;
  Mshift_llt_.compute(Mshift_);
  if (Mshift_llt_.info() == Eigen::Success) {
    min_stale_ = true;
    return;
  }
  Meig_.compute(Mhat_, Eigen::EigenvaluesOnly);  // (eigenvectors would allocate: Householder Q)
  mhat_min_ = Meig_.eigenvalues()[0];
  min_stale_ = false;
  if (mhat_min_ > delta_) return;
  // v by inverse iteration on the SPD M_hat - mu I, mu just below lambda_min (ratio ~1e-6 per
  // step), from the last call's v
  const double mu = mhat_min_ - 1e-6 * std::max(Meig_.eigenvalues()[n_ - 1], 1e-12);
  Mshift_ = Mhat_;
  Mshift_.diagonal().array() -= mu;
  Mshift_llt_.compute(Mshift_);
  if (Mshift_llt_.info() != Eigen::Success) {
    reset();  // no eigenvector this call: restart the warm start, leave the rate
    mhat_min_ = Meig_.eigenvalues()[0];
    return;
  }
  for (int it = 0; it < 3; ++it) {
    Mshift_llt_.solveInPlace(vmin_);
    vmin_.normalize();
  }
  // g = (M(.) v)^T v, then raise the rate along Gamma1^-1 g up to k_r (delta - lambda_min)
  model_.regressor(q, zero_n_, zero_n_, vmin_, *rdata_, Mv_);
  model_.regressor(q, zero_n_, zero_n_, zero_n_, *rdata_, Yz_);
  Mv_ -= Yz_;
  gmin_.noalias() = Mv_.transpose() * vmin_;
  const double rate = gmin_.dot(theta_hat_dot);
  const double wanted = kInertiaFloorRate * (delta_ - mhat_min_);
  Ginv_g_.noalias() = Gamma1_inv_ * gmin_;
  const double gg = gmin_.dot(Ginv_g_);
  if (rate < wanted && gg > 0.0) theta_hat_dot += ((wanted - rate) / gg) * Ginv_g_;
}

}  // namespace apfc

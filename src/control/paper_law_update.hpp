// PaperLaw::update (paper_law.hpp, eq. 24-35) defined here, for the file that instantiates it
// (paper_law.cpp) and for the paper controller's fixed-size path (paper_controller.cpp), which
// inlines it into its own evaluate: one call less a sample, the law's inputs read where the
// caller has them. The same operations in either place, so the same bits.
#pragma once

#include <algorithm>
#include <cmath>

#include "apfc/control/paper_law.hpp"
#include "gemv_order.hpp"

namespace apfc {

namespace paper_law_detail {

// reciprocal condition below which the loop matrix I + B_tau Y2 counts as singular (from the LU
// diagonal: Eigen's rcond() allocates for r > 1)
inline constexpr double kMinLoopRcond = 1e-12;

// a Vector sized once (the workspace's outputs read through const Vector&) written at the
// workspace's compile-time size V: no resize check, the entries stored as the source's packets
template <class V, class Src>
inline void storeSized(Vector& dst, const Src& src) noexcept {
  Eigen::Map<V>(dst.data(), src.size()) = src;
}

}  // namespace paper_law_detail

template <class Work>
Status PaperLaw::update(const VectorCRef& q, const VectorCRef& qd, const Reference& ref,
                        const VectorCRef& theta_hat, double eps, bool torque_dependent, Work& d,
                        VectorRef tau) const noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  d.eps = eps;
  // tau is written once, at the end; each failure below zeroes it (a setZero() of the Ref here
  // would call memset every sample)

  // tracking errors (eq. 24) and the reference velocity/acceleration of eq. 26
  d.xb1 = q - ref.q;
  d.xb2 = qd - ref.qd;
  d.tmp_n = qd - ref.qd;
  d.qr_d = ref.qd;
  d.qr_dd = ref.qdd;
  if (diagonal_gains_) {
    d.xb2.array() += P_d_.array() * d.xb1.array();
    d.qr_d.array() -= P_d_.array() * d.xb1.array();
    d.qr_dd.array() -= P_d_.array() * d.tmp_n.array();
  } else {
    d.xb2.noalias() += prm_.P * d.xb1;
    d.qr_d.noalias() -= prm_.P * d.xb1;
    d.qr_dd.noalias() -= prm_.P * d.tmp_n;
  }
  d.xb2_norm = d.xb2.norm();  // |xb2| of eq. 32

  // the regressor Y(q, qd, qr_d, qr_dd) (eq. 26) and J: the fixed sizes in one call; with no part
  // reading Y, its products -Y1 theta_hat = Y theta_hat and Y^T xb2 (eq. 26, 31) without it
  if constexpr (Work::kDynamic) {
    if (d.products_only)
      model_.regressorProducts(q, qd, d.qr_d, d.qr_dd, theta_hat, d.xb2, *d.rdata, d.Y, d.tmp_n,
                               d.ytx);
    else
      model_.regressor(q, qd, d.qr_d, d.qr_dd, *d.rdata, d.Y);
    constraint_.jacobian(q, *d.cdata, d.J);
  } else {
    d.terms->evaluate(q, qd, d);
  }
  // -Y1 theta_hat = Y theta_hat (eq. 26); the dynamic sizes at the iiwa's n = 7 by the product of
  // gemv_order.hpp (the gemv kernel's sums in its order: the same bits, no dispatch)
  if constexpr (Work::kDynamic) {
    if (!d.products_only) {  // (else formed above)
      if (n_ == 7)
        detail::productPlain<7>(l_, d.Y.data(), theta_hat.data(), d.tmp_n.data());
      else
        d.tmp_n.noalias() = d.Y * theta_hat;
    }
  } else {
    d.tmp_n.noalias() = d.Y * theta_hat;
  }

  // Y2 = K_f J^T (eq. 27); -Y2 lambda_hat at the torque-free part a of the estimate (eq. 30)
  if (diagonal_gains_)
    d.Y2 = Kf_d_.asDiagonal() * d.J.transpose();
  else
    d.Y2.noalias() = prm_.K_f * d.J.transpose();
  d.tmp_n.noalias() -= d.Y2 * d.a;

  // desired force f_d (eq. 37): + (I + K_f) f_d; - K_v xb2 (eq. 30)
  if (const Status s = d.desired.evaluate(constraint_, *d.cdata, q, d.J, ref); s != Status::Ok) {
    tau.setZero();
    return s;
  }
  if (diagonal_gains_) {
    d.tmp_n.array() += IpKf_d_.array() * d.desired.fD().array();
    d.tmp_n.array() -= Kv_d_.array() * d.xb2.array();
  } else {
    d.tmp_n.noalias() += IpKf_ * d.desired.fD();
    d.tmp_n.noalias() -= prm_.K_v * d.xb2;
  }

  // robust term (eq. 32, 34): rho = rho_lambda |Y2| + rho_f + eta
  double y2norm;
  if (r_ == 1) {
    y2norm = d.Y2.norm();
  } else {
    d.Y2tY2.noalias() = d.Y2.transpose() * d.Y2;
    d.eig.compute(d.Y2tY2, Eigen::EigenvaluesOnly);
    y2norm = std::sqrt(std::max(0.0, d.eig.eigenvalues().maxCoeff()));
  }
  d.rho = prm_.rho_lambda * y2norm + prm_.rho_f + prm_.eta;
  const double denom = d.rho * d.xb2_norm + eps * eps;
  if (denom > 0.0)
    d.du = (-d.rho * d.rho / denom) * d.xb2;
  else
    d.du.setZero();
  d.tmp_n += d.du;

  // the algebraic loop of a torque-dependent estimate: with u the torque at lambda_hat = a,
  // (I + B_tau Y2) (lambda_hat - a) = B_tau u, tau = u - Y2 (lambda_hat - a)
  if (torque_dependent) {
    d.loop.setIdentity();
    d.loop.noalias() += d.B_tau * d.Y2;
    d.loop_lu.compute(d.loop);
    const auto piv = d.loop_lu.matrixLU().diagonal().cwiseAbs();
    if (!(piv.minCoeff() > paper_law_detail::kMinLoopRcond * piv.maxCoeff())) {
      tau.setZero();
      return Status::SingularConstraint;
    }
    d.dlambda.noalias() = d.B_tau * d.tmp_n;
    d.lambda_hat = d.loop_lu.solve(d.dlambda);  // lambda_hat - a
    d.tmp_n.noalias() -= d.Y2 * d.lambda_hat;
    d.lambda_hat += d.a;
  } else {
    paper_law_detail::storeSized<typename Work::VecR>(d.lambda_hat, d.a);
  }
  d.Jxb2.noalias() = d.J * d.xb2;

  // actuator torques Gamma = B^-1 tau (eq. 15)
  if (B_identity_)
    paper_law_detail::storeSized<typename Work::VecN>(d.Gamma, d.tmp_n);
  else
    d.Gamma = B_lu_.solve(d.tmp_n);
  if constexpr (Work::VecN::SizeAtCompileTime > 0)
    Eigen::Map<typename Work::VecN>(tau.data()) = d.tmp_n;  // n fixed: one store, no size check
  else
    tau = d.tmp_n;
  return Status::Ok;
}

}  // namespace apfc

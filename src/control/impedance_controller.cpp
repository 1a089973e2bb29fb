#include "apfc/control/impedance_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "matrix_checks.hpp"

namespace apfc {

using detail::requireSpd;

void ImpedanceParams::validate(int n, int l) const {
  requireSpd(K, n, "impedance.K");
  requireSpd(D, n, "impedance.D");
  if (!(k_env > 0.0) || !std::isfinite(k_env))
    throw std::invalid_argument("impedance.k_env: expected a finite number > 0");
  if (theta_hat0.size() != l || !theta_hat0.allFinite())
    throw std::invalid_argument("impedance.theta_hat0: expected " + std::to_string(l) +
                                " finite entries");
}

ImpedanceController::ImpedanceController(const RobotModel& model,
                                         const HolonomicConstraint& constraint,
                                         const ImpedanceParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()),
      desired_(model.nq(), constraint.dim(), constraint.sensorDim()),
      // sized in place: move-assigning a sized, never-computed factorisation reads its unset info
      JJt_llt_(constraint.dim()),
      JKJ_llt_(constraint.dim()) {
  if (constraint.nq() != n_)
    throw std::invalid_argument("constraint and model disagree on the number of joints");
  prm_.validate(n_, l_);
  rdata_ = model.createData();
  cdata_ = constraint.createData();
  Kinv_ = prm_.K.inverse();
  J_.setZero(r_, n_);
  Jd_.setZero(r_, n_);
  JJt_.setZero(r_, r_);
  KinvJt_.setZero(n_, r_);
  JKJ_.setZero(r_, r_);
  G_.setZero(n_);
  delta_.setZero(n_);
  qr_e_.setZero(n_);
  ed_.setZero(n_);
  lambda_spring_.setZero(r_);
  tmp_r_.setZero(r_);
  tau_.setZero(n_);
}

Status ImpedanceController::evaluate(double /*t*/, const VectorCRef& q, const VectorCRef& qd,
                                     const Reference& ref, const VectorCRef& /*z*/, VectorRef tau,
                                     VectorRef /*zdot*/) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // desired multipliers (eq. 37): given, or lambda_d = (J J^T)^-1 J J_s^T F_sd at q
  constraint_.jacobian(q, *cdata_, J_);
  if (const Status s = desired_.evaluate(constraint_, *cdata_, q, J_, ref); s != Status::Ok)
    return s;

  // offset into the surface along the normal at q_d: delta = J_d^T (J_d J_d^T)^-1 lambda_d / k_env
  constraint_.jacobian(ref.q, *cdata_, Jd_);
  JJt_.noalias() = Jd_ * Jd_.transpose();
  JJt_llt_.compute(JJt_);
  if (JJt_llt_.info() != Eigen::Success) return Status::SingularConstraint;
  tmp_r_ = desired_.lambdaD() / prm_.k_env;
  JJt_llt_.solveInPlace(tmp_r_);
  delta_.noalias() = Jd_.transpose() * tmp_r_;

  // tau = K (q_d + delta - q) + D (qd_d - qd) + G(q; theta_hat0)
  qr_e_ = ref.q + delta_ - q;
  model_.gravity(prm_.theta_hat0, q, *rdata_, G_);
  tau.noalias() = prm_.K * qr_e_;
  ed_ = ref.qd - qd;
  tau.noalias() += prm_.D * ed_;
  tau += G_;
  tau_ = tau;

  // logged estimate: the static spring force (J K^-1 J^T)^-1 J (q_r - q) at q
  KinvJt_.noalias() = Kinv_ * J_.transpose();
  JKJ_.noalias() = J_ * KinvJt_;
  JKJ_llt_.compute(JKJ_);
  if (JKJ_llt_.info() != Eigen::Success) return Status::SingularConstraint;
  lambda_spring_.noalias() = J_ * qr_e_;
  JKJ_llt_.solveInPlace(lambda_spring_);

  if (!tau.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

}  // namespace apfc

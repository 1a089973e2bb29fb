#include "apfc/control/reduced_state_controller.hpp"

#include <stdexcept>
#include <string>

#include "matrix_checks.hpp"

namespace apfc {

void ReducedStateParams::validate(int n, int r, int l) const {
  detail::requireSpd(K_p, n, "reduced_state.K_p");
  detail::requireSpd(K_d, n, "reduced_state.K_d");
  detail::requireSymmetric(K_F, r, r, "reduced_state.K_F");
  if (!(detail::minEigenvalue(K_F) >= 0.0))
    throw std::invalid_argument("reduced_state.K_F: expected a positive semidefinite matrix");
  if (theta.size() != l || !theta.allFinite())
    throw std::invalid_argument("reduced_state.theta: expected " + std::to_string(l) +
                                " finite entries");
}

ReducedStateController::ReducedStateController(const RobotModel& model,
                                               const HolonomicConstraint& constraint,
                                               const ReducedStateParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      l_(model.numParameters()),
      desired_(model.nq(), constraint.dim(), constraint.sensorDim()),
      // sized in place: move-assigning a sized, never-computed factorisation reads its unset info
      Mllt_(model.nq()),
      Sllt_(constraint.dim()) {
  if (constraint.nq() != n_)
    throw std::invalid_argument("constraint and model disagree on the number of joints");
  prm_.validate(n_, r_, l_);
  rdata_ = model.createData();
  cdata_ = constraint.createData();
  M_.setZero(n_, n_);
  J_.setZero(r_, n_);
  MinvJt_.setZero(n_, r_);
  S_.setZero(r_, r_);
  h_.setZero(n_);
  qdd_c_.setZero(n_);
  e_.setZero(n_);
  ed_.setZero(n_);
  b_.setZero(r_);
  jdqd_.setZero(r_);
  lambda_meas_.setZero(r_);
  lambda_c_.setZero(r_);
  tmp_r_.setZero(r_);
  tau_.setZero(n_);
}

void ReducedStateController::setForceMeasurement(const VectorCRef& lambda_meas) noexcept {
  if (lambda_meas.size() == r_) lambda_meas_ = lambda_meas;
}

Status ReducedStateController::evaluate(double /*t*/, const VectorCRef& q, const VectorCRef& qd,
                                        const Reference& ref, const VectorCRef& /*z*/,
                                        VectorRef tau, VectorRef /*zdot*/) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // commanded acceleration qdd_c = qdd_d - K_d ed - K_p e
  e_ = q - ref.q;
  ed_ = qd - ref.qd;
  qdd_c_ = ref.qdd;
  qdd_c_.noalias() -= prm_.K_d * ed_;
  qdd_c_.noalias() -= prm_.K_p * e_;

  // exact dynamics M, h = C qd + G; constraint J, Jdot qd; S = J M^-1 J^T
  model_.mass(prm_.theta, q, *rdata_, M_);
  model_.bias(prm_.theta, q, qd, *rdata_, h_);
  constraint_.jacobian(q, *cdata_, J_);
  constraint_.jdotQd(q, qd, *cdata_, jdqd_);
  Mllt_.compute(M_);
  if (Mllt_.info() != Eigen::Success) return Status::NonFinite;
  MinvJt_ = J_.transpose();
  Mllt_.solveInPlace(MinvJt_);
  S_.noalias() = J_ * MinvJt_;
  Sllt_.compute(S_);
  if (Sllt_.info() != Eigen::Success) return Status::SingularConstraint;

  // desired multipliers (eq. 37): given, or from F_sd by lambda_d = (J J^T)^-1 J J_s^T F_sd
  if (const Status s = desired_.evaluate(constraint_, *cdata_, q, J_, ref); s != Status::Ok)
    return s;
  // commanded multipliers lambda_c = lambda_d - K_F (lambda_meas - lambda_d)
  tmp_r_ = lambda_meas_ - desired_.lambdaD();
  lambda_c_ = desired_.lambdaD();
  lambda_c_.noalias() -= prm_.K_F * tmp_r_;

  // tau = M qdd_c + h - J^T S^-1 (J qdd_c + Jdot qd) + J^T lambda_c
  b_.noalias() = J_ * qdd_c_;
  b_ += jdqd_;
  Sllt_.solveInPlace(b_);
  tmp_r_ = lambda_c_ - b_;
  tau.noalias() = M_ * qdd_c_;
  tau += h_;
  tau.noalias() += J_.transpose() * tmp_r_;
  tau_ = tau;
  if (!tau.allFinite()) return Status::NonFinite;
  return Status::Ok;
}

std::vector<std::string> ReducedStateController::signalNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < r_; ++i) names.push_back("lambda_c_" + std::to_string(i + 1));
  return names;
}

void ReducedStateController::signals(VectorRef out) const noexcept {
  for (int i = 0; i < r_; ++i) out[i] = lambda_c_[i];
}

}  // namespace apfc

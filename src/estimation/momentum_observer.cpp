#include "apfc/estimation/momentum_observer.hpp"

#include "apfc/model/joint_friction_model.hpp"

namespace apfc {

MomentumObserver::MomentumObserver(const RobotModel& model, const HolonomicConstraint& constraint,
                                   const MomentumObserverParams& params)
    : model_(model),
      constraint_(constraint),
      prm_(params),
      n_(model.nq()),
      r_(constraint.dim()),
      rdata_(model.createData()),
      cdata_(constraint.createData()),
      M_(Matrix::Zero(n_, n_)),
      C_(Matrix::Zero(n_, n_)),
      J_(Matrix::Zero(r_, n_)),
      JJt_(Matrix::Zero(r_, r_)),
      G_(Vector::Zero(n_)),
      y_(Vector::Zero(r_)),
      JJt_llt_(r_) {
  friction_ = dynamic_cast<const JointFrictionModel*>(&model);
}

void MomentumObserver::initialState(const VectorCRef& theta, const VectorCRef& q0,
                                    const VectorCRef& qd0, VectorRef s) noexcept {
  // s0 = p_hat(0) = M_hat(q0) qd0
  model_.mass(theta, q0, *rdata_, M_);
  s.noalias() = M_ * qd0;
}

Status MomentumObserver::residual(const VectorCRef& theta, const VectorCRef& q,
                                  const VectorCRef& qd, const VectorCRef& s, VectorRef r_obs,
                                  VectorRef lambda_hat) noexcept {
  // real-time safe: preallocated workspace, no exceptions, no I/O
  // r_obs = K_O (p_hat - s), p_hat = M_hat qd
  model_.mass(theta, q, *rdata_, M_);
  r_obs.noalias() = M_ * qd;
  r_obs -= s;
  r_obs *= prm_.gain;
  // r_obs ~ -J^T lambda: lambda_hat = -(J J^T)^-1 J r_obs
  constraint_.jacobian(q, *cdata_, J_);
  JJt_.noalias() = J_ * J_.transpose();
  JJt_llt_.compute(JJt_);
  if (JJt_llt_.info() != Eigen::Success) return Status::SingularConstraint;
  y_.noalias() = J_ * r_obs;
  JJt_llt_.solveInPlace(y_);
  lambda_hat = -y_;
  return Status::Ok;
}

void MomentumObserver::stateDerivative(const VectorCRef& theta, const VectorCRef& theta_dot,
                                       const VectorCRef& q, const VectorCRef& qd,
                                       const VectorCRef& tau, const VectorCRef& r_obs,
                                       VectorRef sdot) noexcept {
  // sdot = tau + C_hat^T qd - G_hat + r_obs
  model_.coriolis(theta, q, qd, *rdata_, C_);
  model_.gravity(theta, q, *rdata_, G_);
  sdot = tau;
  sdot.noalias() += C_.transpose() * qd;
  sdot -= G_;
  // - tau_f_hat: the model's joint friction, if it has any (model/joint_friction_model.hpp)
  if (friction_) {
    friction_->frictionTorque(theta, qd, G_);
    sdot -= G_;
  }
  sdot += r_obs;
  // + d/dt p_hat through theta_hat alone: M(theta_dot, q) qd (M linear in theta)
  model_.mass(theta_dot, q, *rdata_, M_);
  sdot.noalias() += M_ * qd;
}

}  // namespace apfc

#include "apfc/estimation/observer_source.hpp"

namespace apfc {

ObserverSource::ObserverSource(const RobotModel& model, const HolonomicConstraint& constraint,
                               const MomentumObserverParams& params)
    : obs_(model, constraint, params),
      r_obs_(Vector::Zero(model.nq())),
      lambda_(Vector::Zero(constraint.dim())) {}

void ObserverSource::initialState(double, const JointStart& start, VectorRef x) {
  // s0 = M_hat(q0) qd0 makes r_obs(0) = 0; from rest s0 = 0
  if (start.known)
    obs_.initialState(start.theta_hat0, start.q0, start.qd0, x);
  else
    x.setZero();
  r_obs_.setZero();
  lambda_.setZero();
}

Status ObserverSource::estimate(double, const VectorCRef& q, const VectorCRef& qd,
                                const VectorCRef& theta_hat, const VectorCRef& x, VectorRef a,
                                MatrixRef) noexcept {
  const Status st = obs_.residual(theta_hat, q, qd, x, r_obs_, lambda_);
  if (st != Status::Ok) return st;
  a = lambda_;
  return Status::Ok;
}

Status ObserverSource::derivative(const LawPoint& p, const VectorCRef&, VectorRef xdot) noexcept {
  obs_.stateDerivative(p.theta_hat, p.theta_hat_dot, p.q, p.qd, p.tau, r_obs_, xdot);
  return Status::Ok;
}

std::vector<std::string> ObserverSource::signalNames() const {
  return multiplierSignalNames("lambda_obs_", static_cast<int>(lambda_.size()));
}

}  // namespace apfc

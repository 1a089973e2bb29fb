#include "apfc/estimation/model_multiplier_source.hpp"

namespace apfc {

std::vector<std::string> multiplierSignalNames(const char* prefix, int r) {
  std::vector<std::string> names;
  for (int i = 0; i < r; ++i) names.push_back(std::string(prefix) + std::to_string(i + 1));
  return names;
}

CurrentTorqueMultiplier::CurrentTorqueMultiplier(const RobotModel& model,
                                                 const HolonomicConstraint& constraint)
    : mm_(model, constraint),
      a_(Vector::Zero(constraint.dim())),
      L_(Matrix::Zero(constraint.dim(), model.nq())),
      lambda_(Vector::Zero(constraint.dim())) {}

void CurrentTorqueMultiplier::initialState(double, const JointStart&, VectorRef) {
  lambda_.setZero();
}

Status CurrentTorqueMultiplier::estimate(double, const VectorCRef& q, const VectorCRef& qd,
                                         const VectorCRef& theta_hat, const VectorCRef&,
                                         VectorRef a, MatrixRef B_tau) noexcept {
  // lambda_hat = a + L tau, L = S_hat^-1 J M_hat^-1
  const Status st = mm_.affine(theta_hat, q, qd, a_, L_);
  if (st != Status::Ok) return st;
  a = a_;
  B_tau = L_;
  return Status::Ok;
}

Status CurrentTorqueMultiplier::derivative(const LawPoint& p, const VectorCRef&,
                                           VectorRef) noexcept {
  lambda_ = a_;
  lambda_.noalias() += L_ * p.tau;
  return Status::Ok;
}

std::vector<std::string> CurrentTorqueMultiplier::signalNames() const {
  return multiplierSignalNames("lambda_obs_", static_cast<int>(a_.size()));
}

HeldTorqueMultiplier::HeldTorqueMultiplier(const RobotModel& model,
                                           const HolonomicConstraint& constraint)
    : n_(model.nq()),
      mm_(model, constraint),
      a_(Vector::Zero(constraint.dim())),
      lambda_(Vector::Zero(constraint.dim())),
      L_(Matrix::Zero(constraint.dim(), model.nq())),
      tau_(Vector::Zero(model.nq())) {}

void HeldTorqueMultiplier::initialState(double, const JointStart&, VectorRef x) {
  x.setZero();
  latched_ = false;
  lambda_.setZero();
  tau_.setZero();
}

Status HeldTorqueMultiplier::estimate(double, const VectorCRef& q, const VectorCRef& qd,
                                      const VectorCRef& theta_hat, const VectorCRef& x, VectorRef a,
                                      MatrixRef B_tau) noexcept {
  // the previous sample's torque, held since: no loop
  if (latched_) {
    const Status st = mm_.estimate(theta_hat, q, qd, x, a_);
    if (st != Status::Ok) return st;
    a = a_;
    return Status::Ok;
  }
  // no torque held yet: the current torque's estimate
  const Status st = mm_.affine(theta_hat, q, qd, a_, L_);
  if (st != Status::Ok) return st;
  a = a_;
  B_tau = L_;
  return Status::Ok;
}

Status HeldTorqueMultiplier::derivative(const LawPoint& p, const VectorCRef&,
                                        VectorRef xdot) noexcept {
  lambda_ = a_;
  if (!latched_) lambda_.noalias() += L_ * p.tau;
  tau_ = p.tau;  // latched by advance() as the next sample's held torque
  xdot.setZero();
  return Status::Ok;
}

void HeldTorqueMultiplier::advance(double, const VectorCRef&, VectorRef x) noexcept {
  x = tau_;
  latched_ = true;
}

std::vector<std::string> HeldTorqueMultiplier::signalNames() const {
  return multiplierSignalNames("lambda_obs_", static_cast<int>(a_.size()));
}

}  // namespace apfc

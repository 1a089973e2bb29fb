#include "apfc/estimation/free_momentum_observer.hpp"

#include <cmath>
#include <stdexcept>

#include "apfc/model/joint_friction_model.hpp"

namespace apfc {

FreeMomentumObserver::FreeMomentumObserver(const RobotModel& model, double gain)
    : model_(model),
      friction_(dynamic_cast<const JointFrictionModel*>(&model)),
      k_(gain),
      n_(model.nq()) {
  if (!std::isfinite(gain) || gain <= 0.0)
    throw std::invalid_argument("FreeMomentumObserver: gain: expected finite > 0");
  data_ = model_.createData();
  s_.setZero(n_);
  r_.setZero(n_);
  rest_.setZero(n_);
  p_.setZero(n_);
  G_.setZero(n_);
  theta_prev_.setZero(model_.numParameters());
  M_.setZero(n_, n_);
  C_.setZero(n_, n_);
}

void FreeMomentumObserver::reset(const VectorCRef& theta_hat, const VectorCRef& q,
                                 const VectorCRef& qd) noexcept {
  // real-time safe: s = p_hat(0), r = 0
  model_.mass(theta_hat, q, *data_, M_);
  s_.noalias() = M_ * qd;
  r_.setZero();
  // the terms of s_dot other than tau at the first instant
  restTerms(theta_hat, q, qd);
  theta_prev_ = theta_hat;
}

void FreeMomentumObserver::step(const VectorCRef& theta_hat, const VectorCRef& q,
                                const VectorCRef& qd, const VectorCRef& tau_prev,
                                double h) noexcept {
  // real-time safe: s over the last sample (torque held, the rest by the left rectangle)
  s_ += h * (tau_prev + rest_ + r_);
  // p_hat = M(theta_hat) qd now; the part of its change due to adaptation goes into s too
  // (M linear in theta: M(theta) - M(theta_prev) = M(theta - theta_prev))
  model_.mass(theta_hat, q, *data_, M_);
  p_.noalias() = M_ * qd;
  if (theta_hat != theta_prev_) {
    theta_prev_ = theta_hat - theta_prev_;
    model_.mass(theta_prev_, q, *data_, M_);
    s_.noalias() += M_ * qd;
    theta_prev_ = theta_hat;
  }
  r_ = k_ * (p_ - s_);
  // C_hat^T qd - G_hat - tau_f at this instant, for the next sample
  restTerms(theta_hat, q, qd);
}

void FreeMomentumObserver::restTerms(const VectorCRef& theta_hat, const VectorCRef& q,
                                     const VectorCRef& qd) noexcept {
  // C^T qd - G - tau_f, tau_f the model's joint friction if it has any
  // (model/joint_friction_model.hpp)
  model_.coriolis(theta_hat, q, qd, *data_, C_);
  model_.gravity(theta_hat, q, *data_, G_);
  rest_.noalias() = C_.transpose() * qd;
  rest_ -= G_;
  if (friction_) {
    friction_->frictionTorque(theta_hat, qd, G_);
    rest_ -= G_;
  }
}

}  // namespace apfc

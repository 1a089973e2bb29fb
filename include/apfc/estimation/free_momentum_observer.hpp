// Generalized-momentum observer of the external joint torque for a free (unconstrained) arm
// (De Luca and Mattone, ICRA 2005), in sampled form, for contact detection
// (estimation/contact_detector.hpp).
//
// With p = M qd and Mdot = C + C^T (Property 2), the arm obeys p_dot = tau + C^T qd - G + tau_ext,
// with tau_ext = -J^T lambda in the paper's convention (eq. 15, 19: the environment's torque on the
// arm). The observer keeps s (n) with the model at theta_hat,
//   r = K_O (p_hat - s),   s(0) = p_hat(0) = M_hat(q0) qd0,
//   s_dot = tau + C_hat^T qd - G_hat - tau_f_hat + r   (+ M(theta_hat_dot) qd: adaptation moves p_hat)
// (tau_f_hat: the model's joint friction, JointFrictionModel; zero for a rigid-body model)
// i.e. r = K_O (p_hat - p_hat(0) - integral(tau + C_hat^T qd - G_hat + r)), and with an exact model
// r_dot = K_O (tau_ext - r): r follows tau_ext with the lag 1 / K_O, from r(0) = 0. Nothing here
// depends on a constraint: r is defined in free space and in contact alike.
//
// Sampled at period h (step()): the torque applied over the last sample is integrated exactly as
// held, the other terms of s_dot by the left rectangle; stable for K_O h < 2, smooth for K_O h < 1.
// Construction sizes every buffer; reset() and step() are real-time safe.
#pragma once

#include <memory>

#include "apfc/model/robot_model.hpp"

namespace apfc {

class JointFrictionModel;

class FreeMomentumObserver {
 public:
  // model must outlive the observer. gain K_O [1/s] finite > 0 (throws std::invalid_argument).
  FreeMomentumObserver(const RobotModel& model, double gain);

  int nq() const { return n_; }
  double gain() const { return k_; }

  // s = M_hat(q0) qd0, r = 0. Real-time safe.
  void reset(const VectorCRef& theta_hat, const VectorCRef& q, const VectorCRef& qd) noexcept;
  // One sample: (q, qd) read now, tau_prev the torque held over the last h seconds, theta_hat the
  // estimate now. Updates r. Real-time safe.
  void step(const VectorCRef& theta_hat, const VectorCRef& q, const VectorCRef& qd,
            const VectorCRef& tau_prev, double h) noexcept;
  // The residual r (n), an estimate of tau_ext.
  const Vector& residual() const { return r_; }

 private:
  // rest_ = C_hat^T qd - G_hat - tau_f_hat (the model's friction, if any) at (q, qd)
  void restTerms(const VectorCRef& theta_hat, const VectorCRef& q, const VectorCRef& qd) noexcept;

  const RobotModel& model_;
  const JointFrictionModel* friction_;  // the model, if it carries joint friction
  double k_;
  int n_;
  std::unique_ptr<RobotData> data_;
  Vector s_, r_, rest_, p_, G_, theta_prev_;
  Matrix M_, C_;
};

}  // namespace apfc

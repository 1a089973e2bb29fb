// Generalized-momentum observer of the constraint force (De Luca and Mattone, ICRA 2005),
// projected onto the constraint directions.
//
// The plant is M qdd + C qd + G + T_d + J^T lambda = tau (eq. 15, 19), so the external joint
// torque is -J^T lambda. With p = M qd and Mdot = C + C^T (Property 2):
//   pdot = tau + C^T qd - G - T_d - J^T lambda.
// The observer, with the model at theta_hat, keeps the state s (n),
//   s(0) = M_hat(q0) qd0,   sdot = tau + C_hat^T qd - G_hat + r_obs + M_hat(theta_hat_dot) qd,
//   r_obs = K_O (M_hat qd - s),
// i.e. r_obs = K_O (p_hat - p0 - integral(tau + C_hat^T qd - G_hat + r_obs) dt). The last term of
// sdot removes the change of p_hat = M(theta_hat) qd caused by adaptation of theta_hat (M is linear
// in theta). With an exact model
//   r_obs_dot = K_O (-J^T lambda - r_obs),
// a first-order lag with time constant 1 / K_O, and r_obs(0) = 0: no start-up spike. The estimate
// keeps the component of r_obs along the constraint directions only,
//   lambda_hat = -(J J^T)^-1 J r_obs                     (r multipliers, not a 6-D wrench),
// which equals lambda once r_obs = -J^T lambda. Model errors enter r_obs as the torque
// (M_hat - M) qdd + (h_hat - h) - T_d; only its component along the rows of J reaches lambda_hat.
//
// n joints, r constraints; every call is real-time safe after construction. The state s lives in
// the caller (the controller's state z).
#pragma once

#include <Eigen/Cholesky>
#include <memory>

#include "apfc/constraint/constraint.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

class JointFrictionModel;

struct MomentumObserverParams {
  // Observer gain K_O [1/s], finite, > 0: lambda_hat follows lambda with time constant 1 / K_O.
  // In sampled mode (explicit Euler) keep K_O h < 1. Scenario key momentum_observer.gain.
  double gain = 50.0;
};

class MomentumObserver {
 public:
  // model and constraint must outlive the observer. Sizes every buffer (may allocate).
  MomentumObserver(const RobotModel& model, const HolonomicConstraint& constraint,
                   const MomentumObserverParams& params);

  int nq() const { return n_; }
  int dim() const { return r_; }
  const MomentumObserverParams& params() const { return prm_; }

  // s0 = M_hat(q0) qd0 (n), the initial state that makes r_obs(0) = 0.
  void initialState(const VectorCRef& theta, const VectorCRef& q0, const VectorCRef& qd0,
                    VectorRef s) noexcept;

  // r_obs = K_O (M_hat qd - s) (n) and lambda_hat = -(J J^T)^-1 J r_obs (r).
  // Ok, or SingularConstraint when J J^T is singular.
  Status residual(const VectorCRef& theta, const VectorCRef& q, const VectorCRef& qd,
                  const VectorCRef& s, VectorRef r_obs, VectorRef lambda_hat) noexcept;

  // sdot = tau + C_hat^T qd - G_hat + r_obs + M_hat(theta_dot) qd (n); theta_dot is the
  // parameter estimate's rate (zero for a fixed model).
  void stateDerivative(const VectorCRef& theta, const VectorCRef& theta_dot, const VectorCRef& q,
                       const VectorCRef& qd, const VectorCRef& tau, const VectorCRef& r_obs,
                       VectorRef sdot) noexcept;

 private:
  const RobotModel& model_;
  const HolonomicConstraint& constraint_;
  MomentumObserverParams prm_;
  int n_, r_;
  std::unique_ptr<RobotData> rdata_;
  std::unique_ptr<ConstraintData> cdata_;
  Matrix M_;    // M_hat (n x n), also M_hat(theta_dot)
  Matrix C_;    // C_hat (n x n)
  Matrix J_;    // constraint Jacobian (r x n)
  Matrix JJt_;  // J J^T (r x r)
  Vector G_;    // G_hat (n)
  Vector y_;    // J r_obs (r)
  Eigen::LLT<Matrix> JJt_llt_;
  const JointFrictionModel* friction_ = nullptr;  // the model, if it carries joint friction
};

}  // namespace apfc

// The projected generalized-momentum observer as a multiplier source (MomentumObserver):
//   lambda_hat = -(J J^T)^-1 J r_obs,   r_obs = K_O (M_hat qd - s)
//   sdot = tau + C_hat^T qd - G_hat + r_obs + M_hat(theta_hat_dot) qd,   s(0) = M_hat(q0) qd0
// Block x = s (n); advance by explicit Euler (keep K_O h < 1).
#pragma once

#include "apfc/estimation/momentum_observer.hpp"
#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class ObserverSource final : public MultiplierSource {
 public:
  // model and constraint must outlive the source.
  ObserverSource(const RobotModel& model, const HolonomicConstraint& constraint,
                 const MomentumObserverParams& params);

  int stateSize() const override { return obs_.nq(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  const Vector& value() const override { return lambda_; }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override { out = lambda_; }

 private:
  MomentumObserver obs_;
  Vector r_obs_;   // momentum residual (n)
  Vector lambda_;  // its projection on the constraint directions (r)
};

}  // namespace apfc

// The model multiplier as a multiplier source (ModelMultiplierEstimator, docs/sensorless.md):
//   lambda_hat = S_hat^-1 (J M_hat^-1 (tau - C_hat qd - G_hat) + Jdot qd),  S_hat = J M_hat^-1 J^T
//
//   CurrentTorqueMultiplier  tau = the torque of this evaluation: lambda_hat = a + L tau with
//                            L = S_hat^-1 J M_hat^-1 (r x n); the law solves the loop. No state.
//   HeldTorqueMultiplier     tau = the torque of the previous sample, held since (sampled mode):
//                            block x = tau_held (n), latched by advance(). Before the first
//                            latch (the first sample, and always in continuous mode, where
//                            advance() is never called) it is the current-torque estimate.
#pragma once

#include "apfc/estimation/model_multiplier.hpp"
#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class CurrentTorqueMultiplier final : public MultiplierSource {
 public:
  // model and constraint must outlive the source.
  CurrentTorqueMultiplier(const RobotModel& model, const HolonomicConstraint& constraint);

  int stateSize() const override { return 0; }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  bool dependsOnTorque() const override { return true; }
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  const Vector& value() const override { return lambda_; }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override { out = lambda_; }

 private:
  ModelMultiplierEstimator mm_;
  Vector a_;       // estimate at zero torque (r)
  Matrix L_;       // torque map (r x n)
  Vector lambda_;  // a + L tau at the applied torque (r)
};

class HeldTorqueMultiplier final : public MultiplierSource {
 public:
  // model and constraint must outlive the source.
  HeldTorqueMultiplier(const RobotModel& model, const HolonomicConstraint& constraint);

  int stateSize() const override { return n_; }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  // Before the first latch the estimate depends on the current torque.
  bool dependsOnTorque() const override { return !latched_; }
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  // x = the torque of the sample just computed (held over [t, t + h)).
  void advance(double h, const VectorCRef& xdot, VectorRef x) noexcept override;
  const Vector& value() const override { return lambda_; }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override { out = lambda_; }

 private:
  int n_;
  ModelMultiplierEstimator mm_;
  bool latched_ = false;  // a sample has been held (reset by initialState)
  Vector a_, lambda_;     // r
  Matrix L_;              // r x n
  Vector tau_;            // torque of the last evaluation (n)
};

}  // namespace apfc

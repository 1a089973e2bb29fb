// A blend of two sources (estimator blend): lambda_hat = (1 - w) lambda_first + w lambda_second,
// w in [0, 1]; in affine form a = (1 - w) a_1 + w a_2, B_tau = (1 - w) B_1 + w B_2. The paper's
// Taylor series is the first source, the observable estimate the second. Block x = [x_1; x_2].
#pragma once

#include <memory>

#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class BlendSource final : public MultiplierSource {
 public:
  // r multipliers, n joints, weight w of the second source; takes both sources.
  BlendSource(int r, int n, double weight, std::unique_ptr<MultiplierSource> first,
              std::unique_ptr<MultiplierSource> second);

  int stateSize() const override { return n1_ + second_->stateSize(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  bool dependsOnTorque() const override {
    return first_->dependsOnTorque() || second_->dependsOnTorque();
  }
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  void advance(double h, const VectorCRef& xdot, VectorRef x) noexcept override;
  const Vector& value() const override { return lambda_; }
  double nextEventTime() const override;
  void applyEvent(VectorRef x) noexcept override;
  bool usesForceMeasurement() const override {
    return first_->usesForceMeasurement() || second_->usesForceMeasurement();
  }
  bool setForceMeasurement(const VectorCRef& lambda_meas) noexcept override;
  // lambda_taylor_i (the first source's estimate), then the second source's columns.
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override;

 private:
  int n1_;  // size of the first block
  double w_;
  std::unique_ptr<MultiplierSource> first_, second_;
  Vector a2_, lambda_;  // r
  Matrix B2_;           // r x n
};

}  // namespace apfc

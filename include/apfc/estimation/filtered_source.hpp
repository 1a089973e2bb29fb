// A first-order filter on another source's estimate (the filtered model multiplier,
// model_multiplier.time_constant > 0):
//   lambda_f_dot = (lambda_raw - lambda_f) / T,   lambda_hat = lambda_f,
// lambda_raw the inner source's estimate at the applied torque. The estimate is a state, so there
// is no algebraic loop. Block x = [lambda_f (r); the inner source's block]; the filter advances
// exactly for an input held over the sample: lambda_f += T (1 - e^(-h/T)) lambda_f_dot.
#pragma once

#include <memory>

#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

class FilteredSource final : public MultiplierSource {
 public:
  // r multipliers, n joints, time constant T [s] > 0; takes the inner source.
  FilteredSource(int r, int n, double time_constant, std::unique_ptr<MultiplierSource> inner);

  int stateSize() const override { return r_ + inner_->stateSize(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  void advance(double h, const VectorCRef& xdot, VectorRef x) noexcept override;
  const Vector& value() const override { return lambda_; }
  double nextEventTime() const override { return inner_->nextEventTime(); }
  void applyEvent(VectorRef x) noexcept override {
    inner_->applyEvent(x.tail(inner_->stateSize()));
  }
  std::vector<std::string> signalNames() const override;
  void signals(VectorRef out) const noexcept override { out = lambda_; }

 private:
  int r_;
  double T_;
  std::unique_ptr<MultiplierSource> inner_;
  Vector lambda_, a_raw_;  // filtered estimate, inner estimate at zero torque (r)
  Matrix B_raw_;           // inner torque map (r x n)
};

}  // namespace apfc

// The paper's multiplier estimate (section II, eq. 10, 33): lambda_hat = W_lambda(t) psi_hat on
// the active Taylor interval, psi_hat adapted by
//   psi_hat_dot = Gamma3^-1 Y3^T xb2,   Y3^T xb2 = W_lambda^T (J K_f xb2)          (eq. 29, 33)
// and reset (or continued) at every interval boundary (an event). Block x = psi_hat (r p).
#pragma once

#include "apfc/estimation/multiplier_source.hpp"
#include "apfc/estimation/taylor_estimator.hpp"

namespace apfc {

// psi_hat_dot = Gamma3^-1 W_lambda(t)^T (J K_f xb2) (eq. 29, 33) for workspaces of any sizes (the
// dynamic TaylorSource and the paper controller's fixed-size path): Kfxb2 (n), s (r) and wts
// (r p) are scratch, xdot (r p) the rate; r and p fixed at compile time when s and wts have
// fixed sizes.
template <class MKf, class MJ, class VX, class VN, class VR, class VW, class MG, class Out>
void taylorRate(const TaylorSeriesEstimator& series, double t, const MKf& K_f, const MJ& J,
                const VX& xb2, VN& Kfxb2, VR& s, VW& wts, const MG& Gamma3_inv,
                Out&& xdot) noexcept {
  constexpr int R = VR::SizeAtCompileTime, RP = VW::SizeAtCompileTime;
  constexpr int P = R > 0 && RP > 0 ? RP / R : Eigen::Dynamic;
  Kfxb2.noalias() = K_f * xb2;
  s.noalias() = J * Kfxb2;
  series.regressorTransposeTimesOf<R, P>(t, s, wts);
  xdot.noalias() = Gamma3_inv * wts;
}

class TaylorSource final : public MultiplierSource {
 public:
  // r multipliers; K_f (n x n, diagonal) and Gamma3 (r p x r p, SPD) of eq. 33.
  TaylorSource(int r, const TaylorParams& params, const Matrix& K_f, const Matrix& Gamma3);

  int stateSize() const override { return taylor_.numCoefficients(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status estimate(double t, const VectorCRef& q, const VectorCRef& qd, const VectorCRef& theta_hat,
                  const VectorCRef& x, VectorRef a, MatrixRef B_tau) noexcept override;
  Status derivative(const LawPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  const Vector& value() const override { return lambda_; }
  double nextEventTime() const override { return taylor_.nextBoundary(); }
  void applyEvent(VectorRef x) noexcept override { taylor_.startNextInterval(x); }

  // estimate() into a of any Eigen type, r and p fixed at compile time when R, P > 0 (the paper
  // controller's exact-size path: no virtual call, no Ref); value() recorded as by estimate().
  template <int R, int P, class VX, class VA>
  void estimateOf(double t, const VX& x, VA& a) noexcept {
    taylor_.estimateOf<R, P>(t, x, a);
    for (int i = 0; i < (R > 0 ? R : taylor_.numMultipliers()); ++i) lambda_[i] = a[i];
  }

  const TaylorSeriesEstimator& series() const { return taylor_; }
  const Matrix& gainKf() const { return K_f_; }                // K_f (n x n)
  const Matrix& inverseGamma3() const { return Gamma3_inv_; }  // Gamma3^-1 (r p x r p)

 private:
  TaylorSeriesEstimator taylor_;
  Matrix K_f_, Gamma3_inv_;
  Vector lambda_;  // W_lambda psi_hat (r)
  Vector Kfxb2_;   // K_f xb2 (n)
  Vector s_;       // J K_f xb2 (r)
  Vector wts_;     // W_lambda^T s (r p)
};

}  // namespace apfc

// One interface for the parameter law of the paper's controller: the gradient law (eq. 31) and the
// composite law (adaptation.hpp); the physically consistent law on the pseudo-inertia cone plugs in
// here with a parameterisation of its own.
//
// A law owns a block x of the controller's state z that starts with theta_hat (l): x = [theta_hat;
// the law's own states]. It declares the block's size and initial value, its rate (continuous
// mode) and its exact advance over a sample with the rate held (sampled mode: an explicit Euler
// step, a filter's exponential, or a manifold's exponential map). The rate of theta_hat may then
// be modified by the projectors (parameter_projector.hpp) before it is used.
//
// Lifecycle: construct (may allocate and throw), then initialState(), rate(), advance() in the
// loop: real-time safe (no allocation, no exceptions, no I/O).
#pragma once

#include <string>
#include <vector>

#include "apfc/control/adaptation.hpp"
#include "apfc/estimation/multiplier_source.hpp"

namespace apfc {

// What a parameter law sees of the paper's law after the torque is formed (eq. 24, 26, 30).
struct AdaptationPoint {
  double t;
  const VectorCRef& q;    // joint positions (n)
  const VectorCRef& qd;   // joint velocities (n)
  const Matrix& Y;        // regressor Y = -Y1 (n x l, eq. 26)
  const Vector& xb2;      // velocity error (n, eq. 24)
  const VectorCRef& tau;  // the applied joint torque (n, eq. 30)
  // Y^T xb2 (l) when the controller formed it without Y (model/robot_model.hpp,
  // regressorProducts); Y is then not formed. Only for a law whose readsRegressor() is false.
  const Vector* Ytxb2 = nullptr;
};

class ParameterAdaptation {
 public:
  virtual ~ParameterAdaptation() = default;

  // l, the length of theta_hat.
  virtual int numParameters() const = 0;
  // Length of the law's block of z (>= l; theta_hat is its head).
  virtual int stateSize() const = 0;
  // The block at t0 (theta_hat = theta_hat0); also clears the law's records.
  virtual void initialState(double t0, const JointStart& start, VectorRef x) = 0;
  // The block's rate; xdot.head(l) = theta_hat_dot. Real-time safe.
  virtual Status rate(const AdaptationPoint& p, const VectorCRef& x, VectorRef xdot) noexcept = 0;
  // Advances x over a sample of length h with xdot held (sampled mode); default explicit Euler.
  virtual void advance(double h, const VectorCRef& xdot, VectorRef x) const noexcept {
    x.noalias() += h * xdot;
  }

  // Whether rate() reads the matrix AdaptationPoint::Y. A law that needs only Y^T xb2 says false:
  // with no other part reading Y, the controller then passes Y^T xb2 (AdaptationPoint::Ytxb2)
  // formed without the regressor.
  virtual bool readsRegressor() const { return true; }

  // Extra log columns and their values after rate().
  virtual std::vector<std::string> signalNames() const { return {}; }
  virtual void signals(VectorRef /*out*/) const noexcept {}
  // Identifiability of theta on the motion so far (laws that keep a record; else rank 0).
  // Allocates; not for the loop.
  virtual Identifiability identifiability() const { return Identifiability{}; }
};

// theta_hat_dot = -Gamma1^-1 Y^T xb2 (eq. 31) for workspaces of any sizes (GradientAdaptation and
// the paper controller's fixed-size path); ytx (l) is scratch.
template <class MG, class MY, class VX, class VL, class Out>
void gradientRate(const MG& Gamma1_inv, const MY& Y, const VX& xb2, VL& ytx, Out&& xdot) noexcept {
  ytx.noalias() = Y.transpose() * xb2;
  xdot.noalias() = -Gamma1_inv * ytx;
}

// The product of gradientRate with a diagonal Gamma1^-1 (d, its diagonal), entry by entry:
// xdot_i = 0 - d_i ytx_i. Eigen's column-major gemv for -Gamma1^-1 ytx sums each row from +0 in
// column order (the off-diagonal products are signed zeros, which leave a nonzero d_i ytx_i as it
// is and turn a zero one into +0), scales the sum by -1 and adds it to the zeroed destination:
// -p + 0, which is 0 - p for every finite p, signed zeros included. So the same bits for finite
// inputs (a NaN or infinite ytx_j reaches every row of the dense product, row j only here).
template <class VD, class VL, class Out>
void gradientRateDiagonal(const VD& d, const VL& ytx, Out&& xdot) noexcept {
  xdot.array() = 0.0 - d.array() * ytx.array();
}

// The paper's gradient law: theta_hat_dot = Gamma1^-1 Y1^T xb2 = -Gamma1^-1 Y^T xb2 (eq. 31; the
// paper prints theta_hat without the dot). Block x = theta_hat (l).
class GradientAdaptation final : public ParameterAdaptation {
 public:
  GradientAdaptation(const Vector& theta_hat0, const Matrix& Gamma1);

  int numParameters() const override { return static_cast<int>(theta_hat0_.size()); }
  int stateSize() const override { return numParameters(); }
  void initialState(double t0, const JointStart& start, VectorRef x) override;
  Status rate(const AdaptationPoint& p, const VectorCRef& x, VectorRef xdot) noexcept override;
  // eq. 31 reads Y only through Y^T xb2
  bool readsRegressor() const override { return false; }
  const Matrix& inverseGamma1() const { return Gamma1_inv_; }  // Gamma1^-1 (l x l)
  // whether Gamma1^-1 is diagonal (every off-diagonal entry exactly zero, as the inverse of a
  // scalar or diagonal Gamma1 is): rate() then multiplies entry by entry (gradientRateDiagonal)
  bool diagonalGain() const { return diagonal_; }

 private:
  Vector theta_hat0_;
  Matrix Gamma1_inv_;
  Vector Gamma1_inv_diag_;  // its diagonal (l), the one read when diagonal_
  bool diagonal_;
  Vector ytx_;  // Y^T xb2 (l)
};

}  // namespace apfc

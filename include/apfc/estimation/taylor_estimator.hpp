// Piecewise Taylor-series representation of the multipliers lambda(t) (paper section II).
//
// Time is cut into intervals [t_j, t_j + T). On the active interval, each multiplier is
//   lambda_hat_i(t) = sum_{k=0}^{p-1} a_ik (t - t_j)^k / k!                  (eq. 4-6, 10)
// i.e. lambda_hat = W_lambda psi_hat with W_lambda = blockdiag(g^T, ..., g^T) (r x r p) and
// g = [1, (t - t_j), ..., (t - t_j)^(p-1) / (p-1)!] (eq. 4). psi_hat = [a_1; ...; a_r] (eq. 11).
// Eq. 2 prints (t - t_1) inside B_j; eq. 4 uses (t - t_j), which is what the lemma needs: apfc
// uses (t - t_j).
//
// Only the active interval's p r coefficients exist here: the ever-growing W_lambda of eq. 11 is
// never built (past intervals' coefficients are zero in it). A new interval starts with zero
// coefficients (the paper) or, with `continuity`, from the previous polynomial re-expanded at t_j.
// Every call is O(p r) and real-time safe.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

struct TaylorParams {
  int p = 2;                // number of Taylor terms per multiplier, >= 1
  double T = 0.4;           // interval length [s], > 0
  bool continuity = false;  // new interval starts from the previous polynomial (false: from 0)
};

class TaylorSeriesEstimator {
 public:
  TaylorSeriesEstimator(int r, const TaylorParams& params);

  int numMultipliers() const { return r_; }
  int numCoefficients() const { return r_ * prm_.p; }
  const TaylorParams& params() const { return prm_; }

  // Starts interval 0 at t0 with zero coefficients.
  void reset(double t0, VectorRef psi) noexcept;
  // Index j and start t_j of the active interval; the next boundary t_j + T.
  long interval() const { return j_; }
  double intervalStart() const { return t0_ + static_cast<double>(j_) * prm_.T; }
  double nextBoundary() const { return t0_ + static_cast<double>(j_ + 1) * prm_.T; }
  // Makes interval j + 1 active and sets its coefficients (zero, or the continued polynomial).
  void startNextInterval(VectorRef psi) noexcept;

  // Basis g(t) of eq. 4 on the active interval (size p).
  void basis(double t, VectorRef g) const noexcept;
  // lambda_hat(t) = W_lambda psi (eq. 10 without the remainder e_lambda), size r.
  void estimate(double t, const VectorCRef& psi, VectorRef lambda_hat) const noexcept;
  // out = W_lambda(t)^T s (size r p) for s of size r: with s = J K_f xb2 this is Y3^T xb2 (eq. 33).
  void regressorTransposeTimes(double t, const VectorCRef& s, VectorRef out) const noexcept;
  // The dense W_lambda(t) (r x r p) for tests and logs.
  void regressor(double t, MatrixRef W) const noexcept;

  // estimate() and regressorTransposeTimes() on vectors of any Eigen type, with r and p fixed at
  // compile time when R, P > 0 (the paper controller's exact-size path: no Ref, and the divisions
  // by the constants k + 1 folded where exact, i.e. by 1 and 2) or read here (Eigen::Dynamic).
  // The out-of-line calls above run these; the same operations either way.
  template <int R = Eigen::Dynamic, int P = Eigen::Dynamic, class VPsi, class VOut>
  void estimateOf(double t, const VPsi& psi, VOut& lambda_hat) const noexcept {
    const int r = R > 0 ? R : r_, p = P > 0 ? P : prm_.p;
    const double s = t - intervalStart();
    for (int i = 0; i < r; ++i) {
      double acc = 0.0, w = 1.0;
      for (int k = 0; k < p; ++k) {
        acc += psi[i * p + k] * w;
        w *= s / static_cast<double>(k + 1);
      }
      lambda_hat[i] = acc;
    }
  }
  template <int R = Eigen::Dynamic, int P = Eigen::Dynamic, class VS, class VOut>
  void regressorTransposeTimesOf(double t, const VS& s_in, VOut& out) const noexcept {
    const int r = R > 0 ? R : r_, p = P > 0 ? P : prm_.p;
    const double s = t - intervalStart();
    for (int i = 0; i < r; ++i) {
      double w = 1.0;
      for (int k = 0; k < p; ++k) {
        out[i * p + k] = w * s_in[i];
        w *= s / static_cast<double>(k + 1);
      }
    }
  }

 private:
  int r_;
  TaylorParams prm_;
  double t0_ = 0.0;
  long j_ = 0;
};

}  // namespace apfc

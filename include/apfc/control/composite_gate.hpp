// The least-squares composite term held off during the start's tracking transient (docs/tuning.md,
// "Tenth round: the composite term held off during the start's transient"). Two forms, each off
// at 0:
//
// (c1) a smooth weight of the tracking error on the record's increment and on the term,
//   g = 1 / (1 + (|x_b2| / s_0)^2),      x_b2 the velocity error (eq. 24) [rad/s],
// R_dot = ... + g Y_f^T Y_f and theta_hat_dot = ... - g omega_a P Y_f^T e (composite_metric.hpp):
// the data-weighted least-squares estimator (Ioannou and Sun, "Robust Adaptive Control", 1996,
// ch. 4, the least-squares algorithm with a time-varying data weight; the weight here is the
// tracking error's, so a sample of the start's transient, whose regressor is large along
// directions the motion will not repeat, neither enters the record nor moves the estimate through
// the prediction error). g is in (0, 1]: the term's rate and the record's increment only shrink,
// so the metric's bound rho D_e <= P^-1 <= (lambda_max(D_e^-1 G_bar) + rho) D_e holds as before.
// s_0 is a velocity error; a position error e at the loop's pace p = P_ii gives x_b2 ~ p e.
//
// (c2) the start term w_0 D_e of P^-1 forgotten over a settle time T instead of 1 / omega_a:
//   w_0 = (1 / omega_a + T) e^(-(t - t0) / T)      (T = 0: w_0 = e^(-omega_a (t - t0)) / omega_a),
// so that over the first T the metric stays near the plain law's, D_e (bounded-gain least squares
// started from a large initial covariance held over the transient; Ioannou and Sun 1996, ch. 4,
// "covariance resetting"; Slotine and Li, "Applied Nonlinear Control", 1991, sec. 8.7). This form
// lives in CompositeMetric (its settle_time argument); this class holds c1.
//
// Real-time safe: weight() is a norm and a division.
#pragma once

#include "apfc/core/types.hpp"

namespace apfc {

class CompositeGate {
 public:
  // s_0 > 0 [rad/s].
  explicit CompositeGate(double scale) : inv_s2_(1.0 / (scale * scale)) {}

  // g = 1 / (1 + |x_b2|^2 / s_0^2), kept for last().
  double weight(const VectorCRef& xb2) noexcept {
    g_ = 1.0 / (1.0 + xb2.squaredNorm() * inv_s2_);
    return g_;
  }
  // g of the last weight() (1 before the first).
  double last() const { return g_; }

 private:
  double inv_s2_;
  double g_ = 1.0;
};

}  // namespace apfc

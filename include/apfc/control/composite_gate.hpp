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
// (d) the gate confined to the start (docs/tuning.md, "Eleventh round"): with a window time
// T_w > 0 the weight is
//   g(t) = 1 - (1 - g_e) w(t - t0),    g_e the error weight of c1,
//   w(tau) = 1 for tau <= T_w,  (1 + cos(pi (tau - T_w) / T_w)) / 2 for T_w < tau < 2 T_w,
//   w(tau) = 0 for tau >= 2 T_w,
// so the start's samples are weighted as in c1 and every sample after 2 T_w has g = 1 exactly
// (the ungated least-squares term's bits): start-up data rejection in weighted least squares
// (Ioannou and Sun 1996, ch. 4, a data weight that is a design choice of the user; here it
// rejects only the start's transient, whose regressor excites directions the motion does not
// repeat, and leaves the slow directions and the late run to the plain least-squares estimator).
// The window's raised cosine keeps g continuous in t. T_w = 0: c1 over the whole run.
//
// Real-time safe: weight() is a norm, a division and at most one cosine.
#pragma once

#include <cmath>

#include "apfc/core/types.hpp"

namespace apfc {

class CompositeGate {
 public:
  // s_0 > 0 [rad/s]; window time T_w [s] >= 0 (0: the whole run).
  explicit CompositeGate(double scale, double window = 0.0)
      : inv_s2_(1.0 / (scale * scale)), window_(window) {}

  // The window's start t0 [s] (the law's initial time).
  void reset(double t0) noexcept {
    t0_ = t0;
    g_ = 1.0;
  }
  // c1's error weight g = 1 / (1 + |x_b2|^2 / s_0^2), kept for last().
  double weight(const VectorCRef& xb2) noexcept {
    g_ = 1.0 / (1.0 + xb2.squaredNorm() * inv_s2_);
    return g_;
  }
  // The weight at time t: c1's within the window, 1 - (1 - g_e) w(t - t0) in its taper, exactly
  // 1 after it (no norm taken); kept for last().
  double weight(const VectorCRef& xb2, double t) noexcept {
    if (!(window_ > 0.0)) return weight(xb2);
    const double w = window(t - t0_);
    if (w == 0.0) {
      g_ = 1.0;
      return g_;
    }
    const double ge = 1.0 / (1.0 + xb2.squaredNorm() * inv_s2_);
    g_ = w == 1.0 ? ge : 1.0 - (1.0 - ge) * w;
    return g_;
  }
  // The window w(tau) in [0, 1] (1 for T_w = 0).
  double window(double tau) const noexcept {
    if (!(window_ > 0.0) || tau <= window_) return 1.0;
    if (tau >= 2.0 * window_) return 0.0;
    return 0.5 * (1.0 + std::cos(kPi * (tau - window_) / window_));
  }
  // g of the last weight() (1 before the first).
  double last() const { return g_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  double inv_s2_, window_;
  double t0_ = 0.0;
  double g_ = 1.0;
};

}  // namespace apfc

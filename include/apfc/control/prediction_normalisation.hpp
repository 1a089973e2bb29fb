// The least-squares composite term's prediction error normalised (composite_metric.hpp;
// docs/tuning-history.md, "The normalised prediction error"): the normalised least-squares estimator
// (Ioannou and Sun, "Robust Adaptive Control", 1996, ch. 4: theta_dot = P phi eps,
// eps = (z - theta^T phi) / m^2, m^2 = 1 + n_s^2 with n_s^2 = alpha phi^T P phi; Slotine and Li,
// "Applied Nonlinear Control", 1991, sec. 8.7 on the estimators' normalisation, used here in the
// composite adaptation of sec. 8.8), with the filtered tangent-space regressor W = Y_f (n x l):
//   e_n = e / m^2,   m^2 = 1 + gamma_n tr(Y_f P Y_f^T),
// P the metric's gain (its inverse has the units of Y_f^T Y_f, so tr(Y_f P Y_f^T) and gamma_n are
// dimensionless). The term's rate omega_a P Y_f^T e_n, for a prediction error e = Y_f theta_tilde,
// is theta_tilde's rate omega_a P Y_f^T Y_f / m^2, whose eigenvalues are at most
//   omega_a tr(Y_f P Y_f^T) / (1 + gamma_n tr(Y_f P Y_f^T)) < omega_a / gamma_n
// for any Y_f: a sample whose regressor is large along directions the record has not seen (P up
// to D_e^-1 / rho there, the start's tracking transient) gets a step 1 / m^2 smaller, while one
// at the reference (tr about the number of directions above the cutoff) keeps nearly omega_a.
// With normalise_record the record takes Y_f^T Y_f / m^2 as well (Ioannou and Sun's
// P_dot = -P phi phi^T P / m^2). gamma_n = 0: the part is not built and the term is main's.
// Cost: n forward solves with the metric's factor, O(n l^2 / 2) a sample. Real-time safe after
// construction.
#pragma once

#include "apfc/control/composite_metric.hpp"
#include "apfc/core/types.hpp"

namespace apfc {

class PredictionNormalisation {
 public:
  // n rows and l columns of Y_f; gain gamma_n > 0; whether the record is normalised too.
  PredictionNormalisation(int n, int l, double gain, bool normalise_record);

  double gain() const { return gamma_; }
  bool normalisesRecord() const { return record_; }
  // m^2 = 1 + gamma_n tr(Y_f P Y_f^T) with the metric's current P (1 before its first refresh),
  // kept for squared().
  double update(const CompositeMetric& metric, const MatrixCRef& Yf) noexcept;
  // m^2 of the last update() (1 before the first).
  double squared() const { return m2_; }

 private:
  double gamma_;
  bool record_;
  double m2_ = 1.0;
  Matrix work_;  // Y_f^T (l x n), then L^-1 Y_f^T
};

}  // namespace apfc
